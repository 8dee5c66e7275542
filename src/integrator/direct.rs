//! Direct illumination at the first hit of a camera ray, in three sections: emitters seen
//! directly, light sampling, BSDF sampling (Mitsuba's `direct`; Veach & Guibas 1995). The
//! samples' weights are here; the loop that draws them is the wave's (`wave/`).
//!
//! Multi-sample: F = Σ_i (1/n_i) Σ_j w_i(X_ij) f(X_ij) / p_i(X_ij).
//! One-sample:   each sample picks technique i with c_i = n_i / Σ n and adds f / Σ_k c_k p_k.

use super::adaptive_weights::PixelWeights;
use super::shading_points::VisibleSurface;
use super::technique::{Technique, TechniqueSample};
use super::{Heuristic, Method, RayCounts, SampleCounts};
use crate::math::color::Rgb;
use crate::math::ray::{Hit, Ray};
use crate::scene::{Scene, SurfacePoint, MAX_SEE_THROUGH};

/// What a camera ray found: a value already (the environment, an emitter, a surface that
/// reflects nothing), or a surface to shade.
pub enum FirstHit {
    Done(Rgb),
    Shade(VisibleSurface),
}

/// 1. Emitters seen directly (the environment, on a miss, behind everything); they reflect nothing.
///
/// With `hide_emitters` the camera sees through emissive shapes to what is behind them, and
/// black where it would see the environment (Mitsuba's `hide_emitters`).
#[inline(always)]
pub fn first_hit(
    scene: &Scene,
    ray: &Ray,
    hit: Option<Hit>,
    hide_emitters: bool,
    rays: &mut RayCounts,
) -> FirstHit {
    let (ray, point, found) = match visible_surface(scene, *ray, hit, hide_emitters, rays) {
        Ok(visible) => visible,
        Err(radiance) => return FirstHit::Done(radiance),
    };
    shade_visible(scene, &ray, point, &found)
}

/// A visible surface point's material: black where it has none or is seen from behind, else
/// the surface to shade.
#[inline(always)]
pub fn shade_visible(scene: &Scene, ray: &Ray, point: SurfacePoint, found: &Hit) -> FirstHit {
    let Some(material_index) = point.material else {
        return FirstHit::Done(Rgb::ZERO);
    };
    let material = &scene.materials[material_index];
    // A one-sided material seen from behind is black, as Mitsuba renders it.
    if material.one_sided && ray.direction.dot(point.shading.normal) > 0.0 {
        return FirstHit::Done(Rgb::ZERO);
    }
    let uv = match material.textures.is_empty() {
        true => glam::Vec2::ZERO,
        false => scene.texture_coordinates(found),
    };
    FirstHit::Shade(VisibleSurface { point, material: material_index, uv, wo_world: -ray.direction })
}

/// The surface a camera ray sees, past hidden emitters and cut-out surfaces, with the ray that
/// reached it; or the radiance it sees instead (an emitter, the environment, or black). Each
/// ray traced again past a surface counts as a camera ray.
#[inline(always)]
fn visible_surface(
    scene: &Scene,
    mut ray: Ray,
    mut hit: Option<Hit>,
    hide_emitters: bool,
    rays: &mut RayCounts,
) -> Result<(Ray, SurfacePoint, Hit), Rgb> {
    for _ in 0..=MAX_SEE_THROUGH {
        let Some(found) = hit else {
            return Err(match hide_emitters {
                true => Rgb::ZERO,
                false => scene.environment_radiance(ray.direction),
            });
        };
        let point = scene.surface(&ray, &found);
        let see_through = match point.emitter {
            Some(emitter) if !hide_emitters => {
                return Err(scene.emitters[emitter].radiance(point.position, ray.direction))
            }
            Some(_) => true,
            None => scene.cuts_out(&ray, &found, &point),
        };
        if !see_through {
            return Ok((ray, point, found));
        }
        ray = scene.continued(&ray, &found, &point);
        hit = scene.tracer.intersect(&ray);
        rays.camera += 1;
    }
    Err(Rgb::ZERO)
}

/// 2 and 3. The weights of light and BSDF samples, multi-sample and one-sample.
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

    /// A light sample's share of the multi-sample estimate: w_l f / (n_l p_l).
    #[inline(always)]
    pub fn weighted_light(&self, s: &TechniqueSample, pixel: &PixelWeights) -> Rgb {
        if self.heuristic.is_adaptive() {
            return self.adapted(s, Technique::Light, pixel);
        }
        let (n_light, n_bsdf) = (self.counts.light as f32, self.counts.bsdf as f32);
        let weight = self.heuristic.weight(n_light * s.pdf_light, n_bsdf * s.pdf_bsdf);
        s.integrand * (weight / (n_light * s.pdf_light))
    }

    /// A BSDF sample's share: w_b f / (n_b p_b).
    #[inline(always)]
    pub fn weighted_bsdf(&self, s: &TechniqueSample, pixel: &PixelWeights) -> Rgb {
        if self.heuristic.is_adaptive() {
            return self.adapted(s, Technique::Bsdf, pixel);
        }
        let (n_light, n_bsdf) = (self.counts.light as f32, self.counts.bsdf as f32);
        let weight = self.heuristic.weight(n_bsdf * s.pdf_bsdf, n_light * s.pdf_light);
        s.integrand * (weight / (n_bsdf * s.pdf_bsdf))
    }

    /// The optimal and variance-aware share of technique i's sample, with w_i as in the paper:
    /// α_i / n_i + c_i (f − α_l p_l − α_b p_b) / (c_l n_l p_l + c_b n_b p_b).
    #[inline(always)]
    fn adapted(&self, s: &TechniqueSample, from: Technique, pixel: &PixelWeights) -> Rgb {
        let (n_light, n_bsdf) = (self.counts.light as f32, self.counts.bsdf as f32);
        let mixture = pixel.scale_light * n_light * s.pdf_light + pixel.scale_bsdf * n_bsdf * s.pdf_bsdf;
        if !(mixture > 0.0 && mixture.is_finite()) {
            return Rgb::ZERO;
        }
        let (alpha, count, scale) = match from {
            Technique::Light => (pixel.alpha_light, n_light, pixel.scale_light),
            Technique::Bsdf => (pixel.alpha_bsdf, n_bsdf, pixel.scale_bsdf),
        };
        let residual = s.integrand - pixel.alpha_light * s.pdf_light - pixel.alpha_bsdf * s.pdf_bsdf;
        alpha / count + residual * (scale / mixture)
    }

    /// The BSDF samples multi-sample MIS draws: n_b, or none where no direction reaches an
    /// emitter (point lights alone). They are a pixel sample's last draws, so skipping them
    /// moves no other, and n_b still weighs the light samples.
    pub fn bsdf_draws(&self, scene: &Scene) -> u32 {
        if scene.directions_can_reach_emitters() {
            self.counts.bsdf
        } else {
            0
        }
    }

    /// Samples one-sample MIS draws per pixel sample: n_l + n_b.
    #[inline(always)]
    pub fn one_sample_count(&self) -> u32 {
        self.counts.light + self.counts.bsdf
    }

    /// c_l, the probability that a one-sample draw samples a light.
    #[inline(always)]
    pub fn light_fraction(&self) -> f32 {
        self.counts.light as f32 / self.one_sample_count().max(1) as f32
    }

    /// A one-sample draw's value, f / Σ_k c_k p_k (before dividing by the draw count).
    #[inline(always)]
    pub fn one_sample_weighted(&self, s: &TechniqueSample) -> Rgb {
        let light_fraction = self.light_fraction();
        let mixture = light_fraction * s.pdf_light + (1.0 - light_fraction) * s.pdf_bsdf;
        s.integrand / mixture
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Heuristic;

    fn estimator(heuristic: Heuristic) -> Estimator {
        Estimator::new(Method::Mis, heuristic, 1, 1)
    }

    #[test]
    fn exact_alpha_gives_every_sample_pair_the_integral() {
        // f = 2 p_l + 3 p_b integrates to 5 over directions: with α = (2, 3) each light
        // sample and BSDF sample together give 5 wherever they land.
        let pixel = PixelWeights {
            alpha_light: Rgb::splat(2.0),
            alpha_bsdf: Rgb::splat(3.0),
            ..PixelWeights::BALANCE
        };
        let optimal = estimator(Heuristic::Optimal);
        for (p_light, p_bsdf) in [(0.3, 2.0), (5.0, 0.01), (1.0, 1.0)] {
            let s = TechniqueSample {
                integrand: Rgb::splat(2.0 * p_light + 3.0 * p_bsdf),
                pdf_light: p_light,
                pdf_bsdf: p_bsdf,
            };
            let light = optimal.weighted_light(&s, &pixel);
            assert!((light - Rgb::splat(2.0)).abs().max_element() < 1e-5, "{light}");
            assert!((optimal.weighted_bsdf(&s, &pixel) - Rgb::splat(3.0)).abs().max_element() < 1e-5);
        }
    }

    #[test]
    fn balance_parameters_are_the_balance_heuristic() {
        let s = TechniqueSample { integrand: Rgb::new(0.2, 0.5, 0.9), pdf_light: 0.7, pdf_bsdf: 2.5 };
        let balance = estimator(Heuristic::Balance);
        for heuristic in [Heuristic::Optimal, Heuristic::VarianceAware] {
            let adaptive = estimator(heuristic);
            let light = adaptive.weighted_light(&s, &PixelWeights::BALANCE);
            let bsdf = adaptive.weighted_bsdf(&s, &PixelWeights::BALANCE);
            assert!((light - balance.weighted_light(&s, &PixelWeights::BALANCE)).abs().max_element() < 1e-6);
            assert!((bsdf - balance.weighted_bsdf(&s, &PixelWeights::BALANCE)).abs().max_element() < 1e-6);
        }
    }
}
