//! Isotropic Ward: f = ρd/π + ρs · exp(−tan²θh/α²) / (4π α² √(cosθi cosθo)); the specular
//! lobe is sampled through the half vector (Walter 2005, "Notes on the Ward BRDF").

use glam::Vec3;
use std::f32::consts::{FRAC_1_PI, PI, TAU};

use super::choose_lobe;
use crate::math::color::{luminance, Rgb};
use crate::sampling::{warp, BsdfValues};

#[derive(Debug, Clone, PartialEq)]
pub struct Ward {
    pub diffuse: Rgb,
    pub specular: Rgb,
    pub alpha: f32,
}

impl Ward {
    /// Probability of sampling the specular lobe: its share of the luminance.
    #[inline(always)]
    fn specular_probability(&self) -> f32 {
        let (d, s) = (luminance(self.diffuse), luminance(self.specular));
        if d + s > 0.0 {
            s / (d + s)
        } else {
            0.5
        }
    }

    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let half = (wo + wi).normalize();
        let specular =
            self.specular * self.half_vector_pdf(half) / (4.0 * (wi.z * wo.z).sqrt() / half.z.powi(3));
        self.diffuse * FRAC_1_PI + specular
    }

    /// p(h) = exp(−tan²θh/α²) / (π α² cos³θh), normalised over the hemisphere.
    #[inline(always)]
    fn half_vector_pdf(&self, half: Vec3) -> f32 {
        let cos2 = half.z * half.z;
        if cos2 <= 0.0 {
            return 0.0;
        }
        let tan2 = (1.0 - cos2) / cos2;
        let alpha2 = self.alpha * self.alpha;
        (-tan2 / alpha2).exp() / (PI * alpha2 * cos2 * half.z)
    }

    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let half = (wo + wi).normalize();
        let specular = self.half_vector_pdf(half) / (4.0 * wo.dot(half));
        let p_specular = self.specular_probability();
        (1.0 - p_specular) * wi.z * FRAC_1_PI + p_specular * specular
    }

    #[inline(always)]
    pub fn sample(&self, wo: Vec3, values: BsdfValues) -> Vec3 {
        let (specular, u) = choose_lobe(values, self.specular_probability());
        if !specular {
            return warp::cosine_hemisphere(u).direction;
        }
        // tan θh = α √(−ln u), with 1 − u so that u = 0 stays finite.
        let tan_theta = self.alpha * (-(1.0 - u.x).ln()).sqrt();
        let cos_theta = 1.0 / (1.0 + tan_theta * tan_theta).sqrt();
        let sin_theta = tan_theta * cos_theta;
        let phi = TAU * u.y;
        let half = Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta);
        2.0 * wo.dot(half) * half - wo
    }
}
