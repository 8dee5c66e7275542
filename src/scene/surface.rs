//! What a ray hit: position, normals and shading frame, material, emitter.

use glam::Vec3;

use super::{InstanceShape, MeshShape, Scene, Shape, SphereShape};
use crate::math::float_error::{gamma, offset_origin, sphere_point_error, triangle_point_error};
use crate::math::frame::Frame;
use crate::math::ray::{Hit, Ray};

/// A point on a surface with everything shading needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    pub position: Vec3,
    /// Unit geometric normal (front side for emitters, as wound).
    pub geometric_normal: Vec3,
    /// Bound on the rounding error of `position`, per coordinate.
    pub error: Vec3,
    /// Shading frame; its normal is on the same side as the geometric normal.
    pub shading: Frame,
    pub material: Option<usize>,
    pub emitter: Option<usize>,
}

/// An emitter a ray reached, where, and how far along the ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmitterHit {
    pub emitter: usize,
    pub position: Vec3,
    pub distance: f32,
}

impl Scene {
    /// The emitter of a hit from `Tracer::intersect_emitters` (which ignores all else): the
    /// light-sampling pdf needs no shading frame. Whether the rest of the scene hides it is the
    /// caller's to test.
    #[inline(always)]
    pub fn first_emitter(&self, ray: &Ray, hit: Option<Hit>) -> Option<EmitterHit> {
        let hit = hit?;
        let primitive = hit.primitive as usize;
        let (emitter, position) = match self.shapes.get(hit.geometry.0 as usize)? {
            Shape::Mesh(mesh) => (mesh.first_emitter? + primitive, triangle_position(mesh, &hit).0),
            Shape::Spheres(spheres) => {
                (spheres.first_emitter? + primitive, sphere_position(spheres, ray, &hit).0)
            }
            Shape::Instance(_) => return None,
        };
        Some(EmitterHit { emitter, position, distance: hit.t })
    }

    #[inline(always)]
    pub fn surface(&self, ray: &Ray, hit: &Hit) -> SurfacePoint {
        if let Some(Shape::Instance(instance)) = hit.instance.map(|id| &self.shapes[id.0 as usize]) {
            let shape = &self.prototypes[instance.prototype].shapes[hit.geometry.0 as usize];
            return instance.to_world(&mesh_surface(shape, hit));
        }
        match &self.shapes[hit.geometry.0 as usize] {
            Shape::Mesh(shape) => mesh_surface(shape, hit),
            Shape::Spheres(shape) => {
                let (position, error) = sphere_position(shape, ray, hit);
                let normal = (position - shape.spheres[hit.primitive as usize].center).normalize();
                SurfacePoint {
                    position,
                    geometric_normal: normal,
                    error,
                    shading: Frame::from_normal(normal),
                    material: shape.materials.get(hit.primitive as usize).copied(),
                    emitter: shape.first_emitter.map(|first| first + hit.primitive as usize),
                }
            }
            Shape::Instance(_) => unreachable!("Embree names the instance of every hit inside one"),
        }
    }

    /// The texture coordinates of a hit: the mesh's, interpolated, or else the barycentric
    /// (u, v), as Mitsuba gives a mesh without them.
    #[inline(always)]
    pub fn texture_coordinates(&self, hit: &Hit) -> glam::Vec2 {
        let shape = match hit.instance.map(|id| &self.shapes[id.0 as usize]) {
            Some(Shape::Instance(instance)) => {
                Some(&self.prototypes[instance.prototype].shapes[hit.geometry.0 as usize])
            }
            _ => match &self.shapes[hit.geometry.0 as usize] {
                Shape::Mesh(shape) => Some(shape),
                _ => None,
            },
        };
        let barycentric = glam::Vec2::new(hit.u, hit.v);
        let Some(uvs) = shape.and_then(|s| s.mesh.uvs.as_ref().map(|uvs| (s, uvs))) else {
            return barycentric;
        };
        let (shape, uvs) = uvs;
        let [a, b, c] = shape.mesh.triangles[hit.primitive as usize].map(|i| uvs[i as usize]);
        (1.0 - hit.u - hit.v) * a + hit.u * b + hit.v * c
    }

    /// A ray origin just off `point` on the side `direction` points to.
    #[inline(always)]
    pub fn spawn_origin(&self, point: &SurfacePoint, direction: Vec3) -> Vec3 {
        offset_origin(point.position, point.error, point.geometric_normal, direction)
    }

    /// A shadow ray from `origin` along `direction`, ending short of the light at `distance`
    /// by its point's error bound (`target_error`) and a 10⁻⁴ share of the distance (an
    /// infinite distance reaches the environment).
    #[inline(always)]
    pub fn shadow_ray(&self, origin: Vec3, direction: Vec3, distance: f32, target_error: f32) -> Ray {
        if distance.is_infinite() {
            return Ray::new(origin, direction);
        }
        let short_of_target = 2.0 * target_error + 1e-4 * distance;
        Ray::segment(origin, direction, 0.0, distance - short_of_target)
    }

    /// Whether a sampled direction can reach an emitter: a shape that emits, or the
    /// environment. With point lights alone it cannot, and BSDF samples add nothing.
    pub fn directions_can_reach_emitters(&self) -> bool {
        self.tracer.has_emitters() || self.environment.is_some()
    }

    /// Radiance from the environment seen along `direction` (zero without one).
    #[inline(always)]
    pub fn environment_radiance(&self, direction: Vec3) -> crate::math::color::Rgb {
        self.environment.map_or(crate::math::color::Rgb::ZERO, |env| {
            self.emitters[env].radiance(Vec3::INFINITY, direction)
        })
    }
}

/// Projected onto the sphere, with the bound on its error.
fn sphere_position(shape: &SphereShape, ray: &Ray, hit: &Hit) -> (Vec3, Vec3) {
    let sphere = shape.spheres[hit.primitive as usize];
    let position = sphere.center + sphere.radius * (ray.at(hit.t) - sphere.center).normalize();
    (position, sphere_point_error(position))
}

/// Where a hit on a triangle lies and the bound on its error: from the barycentrics (accurate
/// to the vertices' precision, unlike ray.at(t)).
#[inline(always)]
fn triangle_position(shape: &MeshShape, hit: &Hit) -> (Vec3, Vec3) {
    let vertices = shape.mesh.triangle(hit.primitive as usize);
    let barycentrics = [1.0 - hit.u - hit.v, hit.u, hit.v];
    let [p0, p1, p2] = vertices;
    let position = barycentrics[0] * p0 + barycentrics[1] * p1 + barycentrics[2] * p2;
    (position, triangle_point_error(vertices, barycentrics))
}

/// The mesh's vertex normals interpolated at (u, v) of a triangle, where it has them. A
/// function, not a closure, so that it inlines into each kernel level.
#[inline(always)]
fn vertex_normal(shape: &MeshShape, triangle: usize, u: f32, v: f32) -> Option<Vec3> {
    let normals = shape.mesh.normals.as_ref()?;
    let [a, b, c] = shape.mesh.triangles[triangle].map(|i| normals[i as usize]);
    ((1.0 - u - v) * a + u * b + v * c).try_normalize()
}

/// The point on a triangle of `shape`, in the mesh's own space.
#[inline(always)]
fn mesh_surface(shape: &MeshShape, hit: &Hit) -> SurfacePoint {
    let (position, error) = triangle_position(shape, hit);
    let triangle = hit.primitive as usize;
    let (u, v) = (hit.u, hit.v);
    let geometric_normal = hit.geometric_normal;
    let shading_normal = vertex_normal(shape, triangle, u, v)
        .map_or(geometric_normal, |n| n * n.dot(geometric_normal).signum());
    SurfacePoint {
        position,
        geometric_normal,
        error,
        shading: Frame::from_normal(shading_normal),
        material: Some(shape.material),
        emitter: shape.first_emitter.map(|first| first + triangle),
    }
}

impl InstanceShape {
    /// A point of the prototype, in world space: its normals by the inverse transpose, its
    /// error bound carried through the transform with the transform's own rounding.
    #[inline(always)]
    fn to_world(&self, point: &SurfacePoint) -> SurfacePoint {
        let normal = |n: Vec3| self.normal_to_world.mul_vec3(n).normalize();
        let linear = glam::Mat3::from(self.object_to_world.matrix3);
        let abs_linear = glam::Mat3::from_cols(linear.x_axis.abs(), linear.y_axis.abs(), linear.z_axis.abs());
        let translation = Vec3::from(self.object_to_world.translation);
        let rounding = gamma(4) * (abs_linear * point.position.abs() + translation.abs());
        SurfacePoint {
            position: self.object_to_world.transform_point3(point.position),
            geometric_normal: normal(point.geometric_normal),
            error: abs_linear * point.error + rounding,
            shading: Frame::from_normal(normal(point.shading.normal)),
            material: point.material,
            emitter: None,
        }
    }
}
