//! The two sampling techniques at one shading point: light sampling and BSDF sampling. Each
//! returns the unweighted integrand with both techniques' densities, for the MIS weights.

use std::borrow::Cow;

use glam::{Vec2, Vec3};

use super::ray_counts::RayCounts;
use crate::bsdf::Material;
use crate::light::Receiver;
use crate::light_selection::LightSampler;
use crate::math::color::Rgb;
use crate::math::frame::Frame;
use crate::math::ray::{Hit, Ray};
use crate::sampling::{BsdfValues, LightValues, PixelSampler};
use crate::scene::{Scene, SurfaceMaterial, SurfacePoint};

/// The two techniques of the multi-sample estimator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Technique {
    Light,
    Bsdf,
}

/// One sampled direction: f · Le · |cos θ| and the densities p_light and p_bsdf of it. A
/// delta lobe's sample carries its lobe's share of Le, the probability of its lobe as p_bsdf,
/// and p_light = 0: light sampling cannot find it, so every heuristic gives it weight 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TechniqueSample {
    pub integrand: Rgb,
    pub pdf_light: f32,
    pub pdf_bsdf: f32,
}

/// A shading point with its material and outgoing direction (local frame).
pub struct ShadingPoint<'a> {
    pub scene: &'a Scene,
    pub lights: &'a LightSampler,
    /// The shading frame: the point itself is not needed once `origin` is known.
    pub frame: Frame,
    /// Where every ray from this point starts, just off the surface on the side of ωo; both
    /// techniques sample directions from here, so their densities describe the same rays.
    pub origin: Vec3,
    /// Where rays through a transmitting surface start, off its other side (else `origin`).
    pub origin_behind: Vec3,
    pub material: &'a SurfaceMaterial,
    /// Where the material's textures are looked up (unused without textures).
    pub uv: Vec2,
    pub wo: Vec3,
    /// Keep samples that carry no light but that the other technique could also draw: the
    /// optimal weights give them a value (α_i / n_i less the control variate's share).
    pub keeps_dark: bool,
}

impl<'a> ShadingPoint<'a> {
    /// `wo_world` points away from the surface, toward the viewer.
    #[inline(always)]
    pub fn new(
        scene: &'a Scene,
        lights: &'a LightSampler,
        point: SurfacePoint,
        material: &'a SurfaceMaterial,
        uv: Vec2,
        wo_world: Vec3,
        keeps_dark: bool,
    ) -> Self {
        let origin = scene.spawn_origin(&point, wo_world);
        ShadingPoint {
            scene,
            lights,
            keeps_dark,
            origin,
            origin_behind: if material.bsdf.transmits() {
                scene.spawn_origin(&point, -wo_world)
            } else {
                origin
            },
            wo: point.shading.to_local(wo_world),
            frame: point.shading,
            material,
            uv,
        }
    }

    /// The material's BSDF here: the scene's own, or with its textures' values at `uv` (a copy
    /// on the stack, so that shading points stay small for the untextured).
    #[inline(always)]
    fn bsdf(&self) -> Cow<'a, Material> {
        match self.material.textures.is_empty() {
            true => Cow::Borrowed(&self.material.bsdf),
            false => Cow::Owned(self.material.at(self.uv)),
        }
    }

    /// Picks an emitter and a point on it, then traces a shadow ray to it.
    pub fn sample_light(&self, sampler: &mut PixelSampler, rays: &mut RayCounts) -> Option<TechniqueSample> {
        let pending = self.draw_light(sampler.next_light_values())?;
        rays.shadow += 1;
        (!self.scene.occluded(&pending.shadow_ray)).then_some(pending.sample)
    }

    /// Samples the BSDF and follows the ray; it counts when it reaches an emitter.
    pub fn sample_bsdf(&self, sampler: &mut PixelSampler, rays: &mut RayCounts) -> Option<TechniqueSample> {
        let pending = self.draw_bsdf(sampler.next_bsdf_values())?;
        let tracer = &self.scene.tracer;
        rays.bsdf += tracer.has_emitters() as u64;
        let emitter_hit = tracer.intersect_emitters(&pending.ray);
        let target = self.bsdf_target(&pending, emitter_hit)?;
        rays.shadow += 1;
        (!self.scene.occluded(&target.visibility)).then(|| self.finish_bsdf(&pending, &target))
    }

    /// The point and normal light selection sees; both techniques must use the same. The
    /// normal faces ωo's side, where a reflecting material takes its light from; a
    /// transmitting one takes it from every side.
    fn receiver(&self) -> Receiver {
        let normal = match self.material.bsdf.transmits() {
            true => Vec3::ZERO,
            false if self.wo.z < 0.0 => -self.frame.normal,
            false => self.frame.normal,
        };
        Receiver { point: self.origin, normal }
    }

    /// The origin of a ray leaving in the local direction `wi`.
    #[inline(always)]
    fn origin_toward(&self, wi: Vec3) -> Vec3 {
        if wi.z * self.wo.z < 0.0 {
            self.origin_behind
        } else {
            self.origin
        }
    }

    /// A light sample from `values` before its shadow ray is traced: what it adds if nothing
    /// blocks the ray.
    #[inline(always)]
    pub fn draw_light(&self, values: LightValues) -> Option<PendingLight> {
        if !self.material.bsdf.has_smooth_lobe() {
            return None;
        }
        let emitters = &self.scene.emitters;
        let selected = self.lights.sample(emitters, self.receiver(), values)?;
        let light = selected.sample;
        let wi = self.frame.to_local(light.direction);
        let f = self.bsdf().eval(self.wo, wi);
        let dark = f == Rgb::ZERO || light.radiance == Rgb::ZERO;
        if dark && !self.keeps_dark {
            return None;
        }
        let sample = TechniqueSample {
            integrand: f * light.radiance * wi.z.abs(),
            pdf_light: light.pdf_solid_angle,
            pdf_bsdf: if light.is_delta { 0.0 } else { self.bsdf().pdf(self.wo, wi) },
        };
        if dark && sample.pdf_bsdf == 0.0 {
            return None;
        }
        let origin = self.origin_toward(wi);
        let shadow_ray = self.scene.shadow_ray(origin, light.direction, light.distance, light.point_error);
        Some(PendingLight { shadow_ray, sample })
    }

    /// A BSDF sample from `values` before its ray is traced.
    #[inline(always)]
    pub fn draw_bsdf(&self, values: BsdfValues) -> Option<PendingBsdf> {
        let sample = self.bsdf().sample(self.wo, values)?;
        let direction = self.frame.to_world(sample.wi);
        Some(PendingBsdf {
            ray: Ray::new(self.origin_toward(sample.wi), direction),
            f: sample.f,
            // A delta lobe's share of the light already holds its cosine.
            cos_theta: if sample.delta { 1.0 } else { sample.wi.z.abs() },
            pdf_bsdf: sample.pdf_solid_angle,
            delta: sample.delta,
        })
    }

    /// What a BSDF ray would reach (`emitter_hit`: the first emitter along it, from the
    /// emitters' own scene; else the environment, past everything) and the shadow ray that
    /// decides whether it does; `None` when nothing along it shines back.
    #[inline(always)]
    pub fn bsdf_target(&self, pending: &PendingBsdf, emitter_hit: Option<Hit>) -> Option<BsdfTarget> {
        let ray = &pending.ray;
        let emitters = &self.scene.emitters;
        let (emitter, point, visibility) = match self.scene.first_emitter(ray, emitter_hit) {
            Some(hit) => {
                let error = emitters[hit.emitter].point_error();
                (
                    hit.emitter,
                    hit.position,
                    self.scene.shadow_ray(ray.origin, ray.direction, hit.distance, error),
                )
            }
            None => (self.scene.environment?, Vec3::INFINITY, Ray::new(ray.origin, ray.direction)),
        };
        let radiance = emitters[emitter].radiance(point, ray.direction);
        (radiance != Rgb::ZERO || self.keeps_dark).then_some(BsdfTarget {
            emitter,
            point,
            radiance,
            visibility,
        })
    }

    /// A BSDF sample whose ray reached its target unblocked; the emitter's light-sampling
    /// density enters the weight.
    #[inline(always)]
    pub fn finish_bsdf(&self, pending: &PendingBsdf, target: &BsdfTarget) -> TechniqueSample {
        let emitters = &self.scene.emitters;
        let direction = pending.ray.direction;
        let pdf_light = match pending.delta {
            true => 0.0,
            false => self.lights.pdf_solid_angle(
                emitters,
                target.emitter,
                self.receiver(),
                direction,
                target.point,
            ),
        };
        TechniqueSample {
            integrand: pending.f * target.radiance * pending.cos_theta,
            pdf_light,
            pdf_bsdf: pending.pdf_bsdf,
        }
    }
}

/// A light sample whose shadow ray is still to be traced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendingLight {
    pub shadow_ray: Ray,
    /// What the sample is worth if the shadow ray reaches the light.
    pub sample: TechniqueSample,
}

/// The emitter a BSDF ray reaches unless something blocks `visibility`, and what it sends back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BsdfTarget {
    pub emitter: usize,
    pub point: Vec3,
    pub radiance: Rgb,
    pub visibility: Ray,
}

/// A BSDF sample whose ray is still to be traced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendingBsdf {
    pub ray: Ray,
    pub f: Rgb,
    pub cos_theta: f32,
    pub pdf_bsdf: f32,
    pub delta: bool,
}
