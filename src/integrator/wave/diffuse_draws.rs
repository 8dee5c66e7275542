//! A BSDF stage's draws at its diffuse shading points, as vectors: each point's 2D value and
//! frame are gathered into arrays, the cosine-weighted directions and their world directions
//! computed `S::F32_LANES` at a time, and the samples pushed in the points' order, each with
//! the bits `Material::sample` and `Techniques::draw_bsdf` give it.

use std::f32::consts::FRAC_1_PI;

use glam::Vec3;
use pulp::Simd;

use super::Wave;
use crate::bsdf::Material;
use crate::integrator::technique::PendingBsdf;
use crate::math::ray::Ray;
use crate::sampling::warp::cosine_hemisphere_lanes;
use crate::scene::Scene;
use crate::simd::lanes::{load, store, V3};

/// Points drawn at once: a whole wave's.
const CAPACITY: usize = 256;

/// The gathered values, frames and results, one fixed array each (stores by index, not pushes).
pub struct DiffuseDraws {
    /// The shading point of each gathered draw.
    entries: Vec<u32>,
    u: [[f32; CAPACITY]; 2],
    wo_z: [f32; CAPACITY],
    frames: [[[f32; CAPACITY]; 3]; 3],
    /// The local direction's z (its sign that of ωo), the world direction, the density, and
    /// whether the draw gives a sample (1) or none (0).
    wi_z: [f32; CAPACITY],
    directions: [[f32; CAPACITY]; 3],
    pdfs: [f32; CAPACITY],
    valid: [f32; CAPACITY],
}

impl Default for DiffuseDraws {
    fn default() -> Self {
        let zeros = [0.0; CAPACITY];
        DiffuseDraws {
            entries: Vec::with_capacity(CAPACITY),
            u: [zeros; 2],
            wo_z: zeros,
            frames: [[zeros; 3]; 3],
            wi_z: zeros,
            directions: [zeros; 3],
            pdfs: zeros,
            valid: zeros,
        }
    }
}

impl Wave {
    /// Draws the BSDF samples of the diffuse shading points among `group` (entries of
    /// `points.by_kind`), in order, into the stage's BSDF samples and rays.
    #[inline(always)]
    pub(super) fn draw_diffuse<S: Simd>(&mut self, simd: S, scene: &Scene, group: std::ops::Range<usize>) {
        for chunk in group.clone().step_by(CAPACITY) {
            let chunk = chunk..(chunk + CAPACITY).min(group.end);
            self.gather_diffuse(chunk);
            self.diffuse_draws.compute(simd);
            self.push_diffuse(scene);
        }
    }

    #[inline(always)]
    fn gather_diffuse(&mut self, chunk: std::ops::Range<usize>) {
        let draws = &mut self.diffuse_draws;
        draws.entries.clear();
        for (index, by_kind) in chunk.enumerate() {
            let entry = self.points.by_kind()[by_kind] as usize;
            let lane = self.points.lanes()[entry] as usize;
            let u = self.technique_values[lane].bsdf().direction;
            let frame = self.points.frames[entry];
            draws.entries.push(entry as u32);
            (draws.u[0][index], draws.u[1][index]) = (u.x, u.y);
            draws.wo_z[index] = self.points.wo[entry].z;
            for (axis, vector) in [frame.tangent, frame.bitangent, frame.normal].into_iter().enumerate() {
                draws.frames[axis][0][index] = vector.x;
                draws.frames[axis][1][index] = vector.y;
                draws.frames[axis][2][index] = vector.z;
            }
        }
    }

    /// Each valid draw's pending sample, in the points' order.
    #[inline(always)]
    fn push_diffuse(&mut self, scene: &Scene) {
        let draws = &self.diffuse_draws;
        for (index, &entry) in draws.entries.iter().enumerate() {
            if draws.valid[index] == 0.0 {
                continue;
            }
            let entry = entry as usize;
            let Material::Diffuse(diffuse) = self.points.bsdf(scene, entry) else {
                unreachable!("the group holds diffuse points only")
            };
            let [x, y, z] = &draws.directions;
            let wi = Vec3::new(0.0, 0.0, draws.wi_z[index]);
            let ray = Ray::new(self.points.origin_toward(entry, wi), Vec3::new(x[index], y[index], z[index]));
            self.bsdf_entries.push(entry as u32);
            self.bsdf_rays.push(ray);
            self.bsdf_samples.push(PendingBsdf {
                ray,
                f: diffuse.albedo * FRAC_1_PI,
                cos_theta: draws.wi_z[index].abs(),
                pdf_bsdf: draws.pdfs[index],
                delta: false,
            });
        }
    }
}

impl DiffuseDraws {
    /// The directions of every gathered draw (the arrays past the draws hold stale values,
    /// which the vectors compute on and nobody reads).
    #[inline(always)]
    fn compute<S: Simd>(&mut self, simd: S) {
        let padded = self.entries.len().div_ceil(16) * 16;
        for start in (0..padded).step_by(S::F32_LANES) {
            self.compute_lanes(simd, start);
        }
    }

    /// `Material::sample` of a diffuse material, then `draw_bsdf`'s world direction.
    #[inline(always)]
    fn compute_lanes<S: Simd>(&mut self, simd: S, start: usize) {
        let zero = simd.splat_f32s(0.0);
        let upper =
            cosine_hemisphere_lanes(simd, load(simd, &self.u[0], start), load(simd, &self.u[1], start));
        let wo_z = load(simd, &self.wo_z, start);
        // Mirrored below the surface with ωo (two-sidedness).
        let below = simd.less_than_f32s(wo_z, zero);
        let wi_z = simd.select_f32s(below, simd.xor_f32s(upper.z, simd.splat_f32s(-0.0)), upper.z);
        let pdf = simd.mul_f32s(upper.z, simd.splat_f32s(FRAC_1_PI));
        // No sample where ωo is grazing, the drawn direction is not above the surface, the two
        // directions' product underflows, or the density does.
        let grazing = simd.abs_f32s(wo_z);
        let valid = simd.and_m32s(
            simd.and_m32s(simd.greater_than_f32s(grazing, zero), simd.greater_than_f32s(upper.z, zero)),
            simd.and_m32s(
                simd.greater_than_f32s(simd.mul_f32s(wo_z, wi_z), zero),
                simd.greater_than_f32s(pdf, zero),
            ),
        );
        let wi = V3 { x: upper.x, y: upper.y, z: wi_z };
        let [tangent, bitangent, normal] = &self.frames;
        let (tangent, bitangent, normal) = (
            load_axis(simd, tangent, start),
            load_axis(simd, bitangent, start),
            load_axis(simd, normal, start),
        );
        let direction = tangent
            .scale(simd, wi.x)
            .add(simd, bitangent.scale(simd, wi.y))
            .add(simd, normal.scale(simd, wi.z));
        store(simd, &mut self.wi_z, start, wi_z);
        let [x, y, z] = &mut self.directions;
        store(simd, x, start, direction.x);
        store(simd, y, start, direction.y);
        store(simd, z, start, direction.z);
        store(simd, &mut self.pdfs, start, pdf);
        store(simd, &mut self.valid, start, simd.select_f32s(valid, simd.splat_f32s(1.0), zero));
    }
}

#[inline(always)]
fn load_axis<S: Simd>(simd: S, [x, y, z]: &[[f32; CAPACITY]; 3], start: usize) -> V3<S::f32s> {
    V3 { x: load(simd, x, start), y: load(simd, y, start), z: load(simd, z, start) }
}
