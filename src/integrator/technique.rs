//! The two sampling techniques at one shading point: light sampling and BSDF sampling. Each
//! returns the unweighted integrand with both techniques' densities, for the MIS weights.

use glam::Vec3;

use crate::bsdf::Material;
use crate::color::Rgb;
use crate::embree::{Hit, Ray};
use crate::light::LightSampler;
use crate::sampling::Rng;
use crate::scene::{Scene, SurfacePoint};

/// One sampled direction: f · Le · |cos θ| and the densities p_light and p_bsdf of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TechniqueSample {
    pub integrand: Rgb,
    pub pdf_light: f32,
    pub pdf_bsdf: f32,
}

/// Rays traced, by kind.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct RayCounts {
    pub camera: u64,
    pub shadow: u64,
    pub bsdf: u64,
}

impl RayCounts {
    pub fn total(&self) -> u64 {
        self.camera + self.shadow + self.bsdf
    }

    pub fn add(&mut self, other: &RayCounts) {
        self.camera += other.camera;
        self.shadow += other.shadow;
        self.bsdf += other.bsdf;
    }
}

/// A shading point with its material and outgoing direction (local frame).
pub struct ShadingPoint<'a> {
    pub scene: &'a Scene,
    pub lights: &'a LightSampler,
    pub point: SurfacePoint,
    /// Where every ray from this point starts, just off the surface on the side of ωo; both
    /// techniques sample directions from here, so their densities describe the same rays.
    pub origin: Vec3,
    pub material: &'a Material,
    pub wo: Vec3,
}

impl<'a> ShadingPoint<'a> {
    /// `wo_world` points away from the surface, toward the viewer.
    pub fn new(
        scene: &'a Scene,
        lights: &'a LightSampler,
        point: SurfacePoint,
        material: &'a Material,
        wo_world: Vec3,
    ) -> Self {
        ShadingPoint {
            scene,
            lights,
            origin: scene.spawn_origin(&point, wo_world),
            wo: point.shading.to_local(wo_world),
            point,
            material,
        }
    }

    /// Picks an emitter and a point on it, then traces a shadow ray to it.
    pub fn sample_light(&self, rng: &mut Rng, rays: &mut RayCounts) -> Option<TechniqueSample> {
        let pending = self.draw_light(rng)?;
        rays.shadow += 1;
        (!self.scene.accel.occluded(&pending.shadow_ray)).then_some(pending.sample)
    }

    /// Samples the BSDF and follows the ray; it counts when it reaches an emitter.
    pub fn sample_bsdf(&self, rng: &mut Rng, rays: &mut RayCounts) -> Option<TechniqueSample> {
        let pending = self.draw_bsdf(rng)?;
        rays.bsdf += 1;
        self.finish_bsdf(&pending, self.scene.accel.intersect(&pending.ray))
    }

    /// A light sample before its shadow ray is traced: what it adds if nothing blocks the ray.
    pub fn draw_light(&self, rng: &mut Rng) -> Option<PendingLight> {
        let emitters = &self.scene.emitters;
        let selected = self.lights.sample(emitters, self.origin, rng.next_f32(), rng.next_vec2())?;
        let light = selected.sample;
        let wi = self.point.shading.to_local(light.direction);
        let f = self.material.eval(self.wo, wi);
        if f == Rgb::ZERO || light.radiance == Rgb::ZERO {
            return None;
        }
        let shadow_ray =
            self.scene.shadow_ray(self.origin, light.direction, light.distance, light.point_error);
        let sample = TechniqueSample {
            integrand: f * light.radiance * wi.z.abs(),
            pdf_light: light.pdf_solid_angle,
            pdf_bsdf: if light.is_delta { 0.0 } else { self.material.pdf(self.wo, wi) },
        };
        Some(PendingLight { shadow_ray, sample })
    }

    /// A BSDF sample before its ray is traced.
    pub fn draw_bsdf(&self, rng: &mut Rng) -> Option<PendingBsdf> {
        let u = rng.next_vec2();
        let sample = self.material.sample(self.wo, u, rng.next_f32())?;
        let direction = self.point.shading.to_world(sample.wi);
        Some(PendingBsdf {
            ray: Ray::new(self.origin, direction),
            f: sample.f,
            cos_theta: sample.wi.z.abs(),
            pdf_bsdf: sample.pdf_solid_angle,
        })
    }

    /// A traced BSDF sample: it counts when its ray reached an emitter (`hit`, or the
    /// environment on a miss), whose light-sampling density enters the weight.
    pub fn finish_bsdf(&self, pending: &PendingBsdf, hit: Option<Hit>) -> Option<TechniqueSample> {
        let ray = &pending.ray;
        let (emitter, point) = match hit {
            Some(hit) => {
                let reached = self.scene.emitter_hit(ray, &hit)?;
                (reached.emitter, reached.position)
            }
            None => (self.scene.environment?, Vec3::INFINITY),
        };
        let emitters = &self.scene.emitters;
        let radiance = emitters[emitter].radiance(point, ray.direction);
        if radiance == Rgb::ZERO {
            return None;
        }
        let pdf_light = self.lights.pdf_solid_angle(emitters, emitter, self.origin, ray.direction, point);
        Some(TechniqueSample {
            integrand: pending.f * radiance * pending.cos_theta,
            pdf_light,
            pdf_bsdf: pending.pdf_bsdf,
        })
    }
}

/// A light sample whose shadow ray is still to be traced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendingLight {
    pub shadow_ray: Ray,
    /// What the sample is worth if the shadow ray reaches the light.
    pub sample: TechniqueSample,
}

/// A BSDF sample whose ray is still to be traced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendingBsdf {
    pub ray: Ray,
    pub f: Rgb,
    pub cos_theta: f32,
    pub pdf_bsdf: f32,
}
