//! Direct illumination at the first hit of a camera ray, in three sections: emitters seen
//! directly, light sampling, BSDF sampling (Mitsuba's `direct`; Veach & Guibas 1995).
//!
//! Multi-sample: F = Σ_i (1/n_i) Σ_j w_i(X_ij) f(X_ij) / p_i(X_ij).
//! One-sample:   each sample picks technique i with c_i = n_i / Σ n and adds f / Σ_k c_k p_k.

use super::technique::{RayCounts, ShadingPoint, TechniqueSample};
use super::{Heuristic, Method, SampleCounts};
use crate::color::Rgb;
use crate::embree::Ray;
use crate::light::LightSampler;
use crate::sampling::Rng;
use crate::scene::Scene;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimator {
    pub method: Method,
    pub heuristic: Heuristic,
    pub counts: SampleCounts,
}

impl Estimator {
    pub fn new(method: Method, heuristic: Heuristic, light_samples: u32, bsdf_samples: u32) -> Self {
        Estimator { method, heuristic, counts: method.sample_counts(light_samples, bsdf_samples) }
    }

    /// Radiance arriving along a camera ray.
    pub fn radiance(
        &self,
        scene: &Scene,
        lights: &LightSampler,
        ray: &Ray,
        rng: &mut Rng,
        rays: &mut RayCounts,
    ) -> Rgb {
        rays.camera += 1;
        let Some(hit) = scene.accel.intersect(ray) else {
            return scene.environment_radiance(ray.direction);
        };
        let point = scene.surface(ray, &hit);

        // 1. Emitters seen directly (the environment, above, behind everything); they reflect nothing.
        if let Some(emitter) = point.emitter {
            return scene.emitters[emitter].radiance(point.position, ray.direction);
        }
        let Some(material) = point.material.map(|m| &scene.materials[m]) else {
            return Rgb::ZERO;
        };
        let shading = ShadingPoint::new(scene, lights, point, material, -ray.direction);
        match self.method {
            Method::OneSample => self.one_sample(&shading, rng, rays),
            Method::Bsdf | Method::Light | Method::Mis => self.multi_sample(&shading, rng, rays),
        }
    }

    fn multi_sample(&self, shading: &ShadingPoint, rng: &mut Rng, rays: &mut RayCounts) -> Rgb {
        let (n_light, n_bsdf) = (self.counts.light as f32, self.counts.bsdf as f32);
        let mut total = Rgb::ZERO;

        // 2. Light sampling.
        for _ in 0..self.counts.light {
            if let Some(s) = shading.sample_light(rng, rays) {
                let weight = self.heuristic.weight(n_light * s.pdf_light, n_bsdf * s.pdf_bsdf);
                total += s.integrand * (weight / (n_light * s.pdf_light));
            }
        }

        // 3. BSDF sampling.
        for _ in 0..self.counts.bsdf {
            if let Some(s) = shading.sample_bsdf(rng, rays) {
                let weight = self.heuristic.weight(n_bsdf * s.pdf_bsdf, n_light * s.pdf_light);
                total += s.integrand * (weight / (n_bsdf * s.pdf_bsdf));
            }
        }
        total
    }

    fn one_sample(&self, shading: &ShadingPoint, rng: &mut Rng, rays: &mut RayCounts) -> Rgb {
        let samples = self.counts.light + self.counts.bsdf;
        let light_fraction = self.counts.light as f32 / samples.max(1) as f32;
        let mut total = Rgb::ZERO;
        for _ in 0..samples {
            let sample: Option<TechniqueSample> = if rng.next_f32() < light_fraction {
                shading.sample_light(rng, rays)
            } else {
                shading.sample_bsdf(rng, rays)
            };
            if let Some(s) = sample {
                let mixture = light_fraction * s.pdf_light + (1.0 - light_fraction) * s.pdf_bsdf;
                total += s.integrand / mixture;
            }
        }
        total / samples.max(1) as f32
    }
}
