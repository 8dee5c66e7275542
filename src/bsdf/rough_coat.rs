//! What a rough dielectric coat lets through, by quadrature over its visible normals: the
//! transmittance T(cos θ) into the coat from outside, tabulated, and the internal diffuse
//! reflectance the base sees from below (Mitsuba's `roughplastic` tables).

use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::fresnel;
use super::microfacet::{reflect, Microfacet};

/// Entries of the T(cos θ) table, at cos θ = i / (N − 1) (the first at 10⁻⁶).
pub const TABLE_SIZE: usize = 64;
/// Quadrature points per axis of the sample square.
const POINTS: usize = 48;

/// A coat's tables for one roughness and index.
#[derive(Debug, Clone, PartialEq)]
pub struct RoughCoat {
    /// Shared: a textured material's per-point copies refer to one table.
    transmittance: Arc<[f32; TABLE_SIZE]>,
    /// 2 ∫ R_int(μ) μ dμ, light inside the coat reflected back down.
    pub internal_reflectance: f32,
}

impl RoughCoat {
    pub fn new(microfacet: &Microfacet, eta: f32) -> Self {
        let mut transmittance = [0.0; TABLE_SIZE];
        let mut internal = 0.0f64;
        for (i, entry) in transmittance.iter_mut().enumerate() {
            let cos_theta = table_cosine(i);
            let w = Vec3::new((1.0 - cos_theta * cos_theta).sqrt(), 0.0, cos_theta);
            *entry = average_over_normals(microfacet, w, |m| transmitted(microfacet, w, m, eta)) as f32;
            let reflected = average_over_normals(microfacet, w, |m| reflected(microfacet, w, m, 1.0 / eta));
            internal += reflected * cos_theta as f64;
        }
        // Mitsuba's rule: the mean over the table's cosines, times 2.
        RoughCoat {
            transmittance: Arc::new(transmittance),
            internal_reflectance: (2.0 * internal / TABLE_SIZE as f64) as f32,
        }
    }

    /// T(cos θ), linearly interpolated.
    #[inline(always)]
    pub fn transmittance(&self, cos_theta: f32) -> f32 {
        let x = cos_theta.clamp(0.0, 1.0) * (TABLE_SIZE - 1) as f32;
        let index = (x as usize).min(TABLE_SIZE - 2);
        let t = x - index as f32;
        self.transmittance[index] * (1.0 - t) + self.transmittance[index + 1] * t
    }
}

fn table_cosine(i: usize) -> f32 {
    (i as f32 / (TABLE_SIZE - 1) as f32).max(1e-6)
}

/// E over visible normals m of `g(m)`: ∫ g(m) G1(w, m) |w·m| D(m) / cos θw dm, by the midpoint
/// rule on the sample square, each point weighted by the visible density over the sampler's.
fn average_over_normals(microfacet: &Microfacet, w: Vec3, g: impl Fn(Vec3) -> f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..POINTS {
        for j in 0..POINTS {
            let u = Vec2::new((i as f32 + 0.5) / POINTS as f32, (j as f32 + 0.5) / POINTS as f32);
            let m = microfacet.sample_normal(w, u);
            let sampled = microfacet.normal_pdf(w, m);
            if sampled > 0.0 {
                let visible = microfacet.masking(w, m) * w.dot(m).abs() * microfacet.density(m) / w.z;
                sum += g(m) * (visible / sampled) as f64;
            }
        }
    }
    sum / (POINTS * POINTS) as f64
}

/// The light through facet m that leaves it unmasked: (1 − F) G1(ωt, m).
fn transmitted(microfacet: &Microfacet, w: Vec3, m: Vec3, eta: f32) -> f64 {
    let f = fresnel::dielectric(w.dot(m), eta);
    let cos_wm = w.dot(m);
    let refracted = m * (cos_wm * f.eta_ratio + f.cos_transmitted) - w * f.eta_ratio;
    if refracted.z * w.z >= 0.0 {
        return 0.0;
    }
    ((1.0 - f.reflectance) * microfacet.masking(refracted, m)) as f64
}

/// The light facet m reflects that leaves it unmasked: F G1(ωr, m).
fn reflected(microfacet: &Microfacet, w: Vec3, m: Vec3, eta: f32) -> f64 {
    let out = reflect(w, m);
    if out.z <= 0.0 {
        return 0.0;
    }
    (fresnel::dielectric(w.dot(m), eta).reflectance * microfacet.masking(out, m)) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::microfacet::Distribution;

    #[test]
    fn a_nearly_smooth_coat_transmits_one_minus_fresnel() {
        for distribution in [Distribution::Ggx, Distribution::Beckmann] {
            let coat = RoughCoat::new(&Microfacet { distribution, alpha: 0.002 }, 1.5);
            for cos_theta in [0.2f32, 0.5, 0.9, 1.0] {
                let smooth = 1.0 - fresnel::dielectric(cos_theta, 1.5).reflectance;
                let rough = coat.transmittance(cos_theta);
                assert!((rough - smooth).abs() < 2e-3, "{distribution:?} {cos_theta}: {rough} vs {smooth}");
            }
        }
    }

    #[test]
    fn a_rough_coat_transmits_less_than_all_and_more_at_normal_incidence() {
        let coat = RoughCoat::new(&Microfacet { distribution: Distribution::Ggx, alpha: 0.4 }, 1.5);
        assert!(coat.transmittance(1.0) < 1.0 && coat.transmittance(1.0) > coat.transmittance(0.1));
        assert!(coat.internal_reflectance > 0.0 && coat.internal_reflectance < 1.0);
    }
}
