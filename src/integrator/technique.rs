//! The two sampling techniques at a shading point: light sampling and BSDF sampling. Each
//! gives the unweighted integrand with both techniques' densities, for the MIS weights.

use glam::Vec3;

use super::shading_points::ShadingPoints;
use crate::bsdf::Material;
use crate::light::LightSample;
use crate::light_selection::LightSampler;
use crate::math::color::Rgb;
use crate::math::ray::{Hit, Ray};
use crate::sampling::{BsdfValues, LightValues};
use crate::scene::Scene;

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

/// The two techniques over one scene's emitters, drawn at a wave's shading points.
#[derive(Clone, Copy)]
pub struct Techniques<'a> {
    pub scene: &'a Scene,
    pub lights: &'a LightSampler,
    /// Keep samples that carry no light but that the other technique could also draw: the
    /// optimal weights give them a value (α_i / n_i less the control variate's share).
    pub keeps_dark: bool,
}

impl Techniques<'_> {
    /// A light sample from `values` at shading point `entry` before its shadow ray is traced:
    /// what it adds if nothing blocks the ray.
    #[inline(always)]
    pub fn draw_light(
        &self,
        points: &ShadingPoints,
        entry: usize,
        values: LightValues,
    ) -> Option<PendingLight> {
        let bsdf = points.bsdf(self.scene, entry);
        if !bsdf.has_smooth_lobe() {
            return None;
        }
        let selected = self.lights.sample(&self.scene.emitters, points.receivers[entry], values)?;
        self.pending_light(points, entry, bsdf, selected.sample)
    }

    /// What `light` (its pdf with the selection probability) adds at shading point `entry`,
    /// whose BSDF is `bsdf`, if nothing blocks its shadow ray.
    #[inline(always)]
    fn pending_light(
        &self,
        points: &ShadingPoints,
        entry: usize,
        bsdf: &Material,
        light: LightSample,
    ) -> Option<PendingLight> {
        let (frame, wo) = (points.frames[entry], points.wo[entry]);
        let wi = frame.to_local(light.direction);
        let f = bsdf.eval(wo, wi);
        let dark = f == Rgb::ZERO || light.radiance == Rgb::ZERO;
        if dark && !self.keeps_dark {
            return None;
        }
        let sample = TechniqueSample {
            integrand: f * light.radiance * wi.z.abs(),
            pdf_light: light.pdf_solid_angle,
            pdf_bsdf: if light.is_delta { 0.0 } else { bsdf.pdf(wo, wi) },
        };
        if dark && sample.pdf_bsdf == 0.0 {
            return None;
        }
        let origin = points.origin_toward(entry, wi);
        let shadow_ray = self.scene.shadow_ray(origin, light.direction, light.distance, light.point_error);
        Some(PendingLight { shadow_ray, sample })
    }

    /// A BSDF sample from `values` at shading point `entry` before its ray is traced.
    #[inline(always)]
    pub fn draw_bsdf(&self, points: &ShadingPoints, entry: usize, values: BsdfValues) -> Option<PendingBsdf> {
        let sample = points.bsdf(self.scene, entry).sample(points.wo[entry], values)?;
        let direction = points.frames[entry].to_world(sample.wi);
        Some(PendingBsdf {
            ray: Ray::new(points.origin_toward(entry, sample.wi), direction),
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
        let scene = self.scene;
        let (emitter, point, visibility) = match scene.first_emitter(ray, emitter_hit) {
            Some(hit) => {
                let error = scene.emitters[hit.emitter].point_error();
                (hit.emitter, hit.position, scene.shadow_ray(ray.origin, ray.direction, hit.distance, error))
            }
            None => (scene.environment?, Vec3::INFINITY, Ray::new(ray.origin, ray.direction)),
        };
        let radiance = scene.emitters[emitter].radiance(point, ray.direction);
        (radiance != Rgb::ZERO || self.keeps_dark).then_some(BsdfTarget {
            emitter,
            point,
            radiance,
            visibility,
        })
    }

    /// A BSDF sample from shading point `entry` whose ray reached its target unblocked; the
    /// emitter's light-sampling density enters the weight.
    #[inline(always)]
    pub fn finish_bsdf(
        &self,
        points: &ShadingPoints,
        entry: usize,
        pending: &PendingBsdf,
        target: &BsdfTarget,
    ) -> TechniqueSample {
        let pdf_light = match pending.delta {
            true => 0.0,
            false => self.lights.pdf_solid_angle(
                &self.scene.emitters,
                target.emitter,
                points.receivers[entry],
                pending.ray.direction,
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
