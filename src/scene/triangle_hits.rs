//! Camera hits on plain meshes reconstructed together: each hit's triangle is gathered lane by
//! lane, then positions, error bounds, shading normals and frames are computed as vectors over
//! `pulp::Simd`, each lane with the operations `Scene::surface` does in its order, so that
//! every lane gives the same bits as that scalar path at every instruction-set level.

use glam::Vec3;
use pulp::Simd;

use super::{MeshShape, Scene, Shape, SurfacePoint};
use crate::math::float_error::{gamma, TILT_ROUNDING};
use crate::math::frame::Frame;
use crate::math::ray::Hit;
use crate::simd::lanes::{greater, load, negated, one_signed_as, store, V3};

/// Lanes are padded to a multiple of this: the widest vector (AVX-512) holds 16 floats.
const PAD: usize = 16;

/// The most hits gathered at once, a multiple of `PAD`: a whole wave's lanes.
pub const CAPACITY: usize = 256;

/// Three coordinates, one fixed array each: stores by index, not pushes (a push per
/// coordinate cost more than the reconstruction).
struct Coordinates([[f32; CAPACITY]; 3]);

impl Default for Coordinates {
    fn default() -> Self {
        Coordinates([[0.0; CAPACITY]; 3])
    }
}

impl Coordinates {
    #[inline(always)]
    fn set(&mut self, index: usize, v: Vec3) {
        self.0[0][index] = v.x;
        self.0[1][index] = v.y;
        self.0[2][index] = v.z;
    }

    #[inline(always)]
    fn at(&self, index: usize) -> Vec3 {
        Vec3::new(self.0[0][index], self.0[1][index], self.0[2][index])
    }
}

/// The gathered hits and what they reconstruct to, field by field. Past `count()` the arrays hold
/// stale values, which the vectors compute on and nobody reads.
pub struct TriangleHits {
    /// Each hit's wave lane, its hit, and its shape's material.
    pub lanes: Vec<u32>,
    pub hits: Vec<Hit>,
    pub materials: Vec<usize>,
    vertices: [Coordinates; 3],
    /// The vertex normals, where `has_normals` is 1 (else unread).
    normals: [Coordinates; 3],
    has_normals: [f32; CAPACITY],
    geometric: Coordinates,
    u: [f32; CAPACITY],
    v: [f32; CAPACITY],
    positions: Coordinates,
    errors: [f32; CAPACITY],
    shading_normals: Coordinates,
    tangents: Coordinates,
    bitangents: Coordinates,
}

impl Default for TriangleHits {
    fn default() -> Self {
        TriangleHits {
            lanes: Vec::with_capacity(CAPACITY),
            hits: Vec::with_capacity(CAPACITY),
            materials: Vec::with_capacity(CAPACITY),
            vertices: Default::default(),
            normals: Default::default(),
            has_normals: [0.0; CAPACITY],
            geometric: Coordinates::default(),
            u: [0.0; CAPACITY],
            v: [0.0; CAPACITY],
            positions: Coordinates::default(),
            errors: [0.0; CAPACITY],
            shading_normals: Coordinates::default(),
            tangents: Coordinates::default(),
            bitangents: Coordinates::default(),
        }
    }
}

impl Scene {
    /// The mesh of a hit that `TriangleHits` reconstructs: a plain mesh (no instance) with a
    /// material, no emitter, and no cut-out to test.
    #[inline(always)]
    pub fn plain_mesh(&self, hit: &Hit) -> Option<&MeshShape> {
        if hit.instance.is_some() {
            return None;
        }
        let Some(Shape::Mesh(shape)) = self.shapes.get(hit.geometry.0 as usize) else { return None };
        let masked = self.masked && self.materials[shape.material].opacity.is_some();
        (shape.first_emitter.is_none() && !masked).then_some(shape)
    }
}

impl TriangleHits {
    pub fn clear(&mut self) {
        self.lanes.clear();
        self.hits.clear();
        self.materials.clear();
    }

    /// How many hits are gathered.
    #[inline(always)]
    pub fn count(&self) -> usize {
        self.lanes.len()
    }

    /// Whether `CAPACITY` hits are gathered: they must be reconstructed before the next.
    #[inline(always)]
    pub fn is_full(&self) -> bool {
        self.lanes.len() == CAPACITY
    }

    /// Gathers wave lane `lane`'s hit on `shape`'s triangle; panics when full.
    #[inline(always)]
    pub fn push(&mut self, lane: usize, shape: &MeshShape, hit: Hit) {
        let index = self.lanes.len();
        assert!(index < CAPACITY, "reconstruct a full batch before gathering more");
        let triangle = hit.primitive as usize;
        let vertices = shape.mesh.triangle(triangle);
        let indices = shape.mesh.triangles[triangle];
        // Plain loops: `for_each` and `map` take closures, which are compiled apart.
        for corner in 0..3 {
            self.vertices[corner].set(index, vertices[corner]);
            if let Some(normals) = &shape.mesh.normals {
                self.normals[corner].set(index, normals[indices[corner] as usize]);
            }
        }
        self.has_normals[index] = shape.mesh.normals.is_some() as u32 as f32;
        self.geometric.set(index, hit.geometric_normal);
        self.u[index] = hit.u;
        self.v[index] = hit.v;
        self.lanes.push(lane as u32);
        self.hits.push(hit);
        self.materials.push(shape.material);
    }

    /// The surface point of gathered hit `index`, after `reconstruct`.
    #[inline(always)]
    pub fn point(&self, index: usize) -> SurfacePoint {
        SurfacePoint {
            position: self.positions.at(index),
            geometric_normal: self.geometric.at(index),
            error: Vec3::splat(self.errors[index]),
            shading: Frame {
                tangent: self.tangents.at(index),
                bitangent: self.bitangents.at(index),
                normal: self.shading_normals.at(index),
            },
            material: Some(self.materials[index]),
            emitter: None,
        }
    }

    /// Every gathered hit's position, error bound and shading frame, `S::F32_LANES` at a time.
    #[inline(always)]
    pub fn reconstruct<S: Simd>(&mut self, simd: S) {
        let padded = self.count().div_ceil(PAD) * PAD;
        for start in (0..padded).step_by(S::F32_LANES) {
            self.reconstruct_lanes(simd, start);
        }
    }

    /// Lanes `start..start + S::F32_LANES`. No closures: each would be compiled apart, for the
    /// baseline level, and take its vectors through memory.
    #[inline(always)]
    fn reconstruct_lanes<S: Simd>(&mut self, simd: S, start: usize) {
        let vertices = &self.vertices;
        let p0 = load3(simd, &vertices[0], start);
        let p1 = load3(simd, &vertices[1], start);
        let p2 = load3(simd, &vertices[2], start);
        let (u, v) = (load(simd, &self.u, start), load(simd, &self.v, start));
        let b0 = simd.sub_f32s(simd.sub_f32s(simd.splat_f32s(1.0), u), v);
        let weighted = [p0.scale(simd, b0), p1.scale(simd, u), p2.scale(simd, v)];
        let position = weighted[0].add(simd, weighted[1]).add(simd, weighted[2]);
        let error = point_error(simd, [p0, p1, p2], weighted);
        let normal = shading_normal(simd, self, start, [b0, u, v]);
        let [tangent, bitangent] = frame(simd, normal);
        store3(simd, &mut self.positions, start, position);
        store(simd, &mut self.errors, start, error);
        store3(simd, &mut self.shading_normals, start, normal);
        store3(simd, &mut self.tangents, start, tangent);
        store3(simd, &mut self.bitangents, start, bitangent);
    }
}

#[inline(always)]
fn load3<S: Simd>(simd: S, coordinates: &Coordinates, start: usize) -> V3<S::f32s> {
    let [x, y, z] = &coordinates.0;
    V3 { x: load(simd, x, start), y: load(simd, y, start), z: load(simd, z, start) }
}

#[inline(always)]
fn store3<S: Simd>(simd: S, coordinates: &mut Coordinates, start: usize, values: V3<S::f32s>) {
    let [x, y, z] = &mut coordinates.0;
    store(simd, x, start, values.x);
    store(simd, y, start, values.y);
    store(simd, z, start, values.z);
}

/// `triangle_point_error`, lane by lane: `weighted` are the vertices times their barycentrics.
#[inline(always)]
fn point_error<S: Simd>(simd: S, [p0, p1, p2]: [V3<S::f32s>; 3], weighted: [V3<S::f32s>; 3]) -> S::f32s {
    let sum = weighted[0].abs(simd).add(simd, weighted[1].abs(simd)).add(simd, weighted[2].abs(simd));
    let (edge_a, edge_b, edge_c) = (p1.sub(simd, p0), p2.sub(simd, p0), p2.sub(simd, p1));
    // f32::max of squares, never NaN here: the second where it is larger, else the first.
    let (a, b, c) = (edge_a.dot(simd, edge_a), edge_b.dot(simd, edge_b), edge_c.dot(simd, edge_c));
    let ab = simd.select_f32s(simd.greater_than_f32s(b, a), b, a);
    let longest = simd.select_f32s(simd.greater_than_f32s(c, ab), c, ab);
    let area = edge_a.cross(simd, edge_b);
    let twice_area_squared = area.dot(simd, area);
    let cubed = simd.mul_f32s(simd.mul_f32s(longest, longest), longest);
    let rounding = simd.splat_f32s(TILT_ROUNDING * TILT_ROUNDING);
    let tilt = simd.div_f32s(simd.mul_f32s(rounding, cubed), twice_area_squared);
    // `min` keeps its second operand where the first is NaN (a zero area), as f32::min does.
    let tilt = simd.min_f32s(tilt, simd.mul_f32s(simd.splat_f32s(1e-6), longest));
    let largest = greater(simd, greater(simd, sum.x, sum.y), sum.z);
    simd.add_f32s(simd.mul_f32s(simd.splat_f32s(gamma(7)), largest), simd.sqrt_f32s(tilt))
}

/// The interpolated vertex normal, normalized and turned to the geometric normal's side, or the
/// geometric normal where the mesh has none or it does not normalize (`mesh_surface`).
#[inline(always)]
fn shading_normal<S: Simd>(
    simd: S,
    hits: &TriangleHits,
    start: usize,
    [b0, u, v]: [S::f32s; 3],
) -> V3<S::f32s> {
    let normals = &hits.normals;
    let n0 = load3(simd, &normals[0], start);
    let n1 = load3(simd, &normals[1], start);
    let n2 = load3(simd, &normals[2], start);
    let geometric = load3(simd, &hits.geometric, start);
    let interpolated = n0.scale(simd, b0).add(simd, n1.scale(simd, u)).add(simd, n2.scale(simd, v));
    let length = simd.sqrt_f32s(interpolated.dot(simd, interpolated));
    let reciprocal = simd.div_f32s(simd.splat_f32s(1.0), length);
    let normalizes = simd.and_m32s(
        simd.less_than_f32s(reciprocal, simd.splat_f32s(f32::INFINITY)),
        simd.greater_than_f32s(reciprocal, simd.splat_f32s(0.0)),
    );
    let normalized = interpolated.scale(simd, reciprocal);
    let turned = normalized.scale(simd, one_signed_as(simd, normalized.dot(simd, geometric)));
    let has_normals = simd.greater_than_f32s(load(simd, &hits.has_normals, start), simd.splat_f32s(0.0));
    V3::select(simd, simd.and_m32s(has_normals, normalizes), turned, geometric)
}

/// `Frame::from_normal`'s tangent and bitangent, lane by lane.
#[inline(always)]
fn frame<S: Simd>(simd: S, n: V3<S::f32s>) -> [V3<S::f32s>; 2] {
    let sign = one_signed_as(simd, n.z);
    let a = simd.div_f32s(simd.splat_f32s(-1.0), simd.add_f32s(sign, n.z));
    let b = simd.mul_f32s(simd.mul_f32s(n.x, n.y), a);
    let sign_x = simd.mul_f32s(sign, n.x);
    let tangent = V3 {
        x: simd.add_f32s(simd.splat_f32s(1.0), simd.mul_f32s(simd.mul_f32s(sign_x, n.x), a)),
        y: simd.mul_f32s(sign, b),
        z: simd.mul_f32s(negated(simd, sign), n.x),
    };
    let bitangent =
        V3 { x: b, y: simd.add_f32s(sign, simd.mul_f32s(simd.mul_f32s(n.y, n.y), a)), z: negated(simd, n.y) };
    [tangent, bitangent]
}
