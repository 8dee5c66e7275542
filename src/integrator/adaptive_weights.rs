//! The per-pixel parameters of the optimal and variance-aware weights, measured in a pilot of
//! samples that are not in the image, so that every later sample is unbiased given them.
//!
//! Optimal MIS (Kondapaneni et al. 2019): α solves A α = b with
//! A_ik = ∫ p_i p_k / Σ_j n_j p_j and b_i = ∫ f p_i / Σ_j n_j p_j, each estimated from all the
//! pilot's samples X as Σ p_i p_k / (Σ_j n_j p_j)² and Σ f p_i / (Σ_j n_j p_j)², per channel.
//! Variance-aware MIS (Grittmann et al. 2019): c_i = 1 / Var[f / p_i], technique i alone.

use glam::DVec3;

use super::technique::{Technique, TechniqueSample};
use super::SampleCounts;
use crate::math::color::{luminance, Rgb};

/// What the weights of one pixel take: α_i of the control variate Σ α_i p_i, and the factor
/// c_i on each technique's count. Zero α and unit factors are the balance heuristic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelWeights {
    pub alpha_light: Rgb,
    pub alpha_bsdf: Rgb,
    pub scale_light: f32,
    pub scale_bsdf: f32,
}

impl PixelWeights {
    pub const BALANCE: PixelWeights =
        PixelWeights { alpha_light: Rgb::ZERO, alpha_bsdf: Rgb::ZERO, scale_light: 1.0, scale_bsdf: 1.0 };
}

impl Default for PixelWeights {
    fn default() -> Self {
        PixelWeights::BALANCE
    }
}

/// A technique's own estimate f / p over the pilot: its sum and sum of squares (luminance).
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    samples: u64,
    sum: f64,
    sum_squares: f64,
}

impl std::ops::AddAssign for Moments {
    fn add_assign(&mut self, other: Moments) {
        self.samples += other.samples;
        self.sum += other.sum;
        self.sum_squares += other.sum_squares;
    }
}

impl Moments {
    fn add(&mut self, value: f64) {
        self.samples += 1;
        self.sum += value;
        self.sum_squares += value * value;
    }

    /// The variance of one sample: the larger of the spread of the values and what the
    /// distance of their mean from the MIS estimate `truth` implies, since a heavy-tailed
    /// technique whose few samples missed its large values looks exact; floored at 10⁻⁴ truth².
    fn variance(&self, truth: f64) -> f64 {
        let samples = self.samples.max(1) as f64;
        let mean = self.sum / samples;
        let spread = self.sum_squares / samples - mean * mean;
        let missed = samples * (mean - truth) * (mean - truth);
        spread.max(missed).max(1e-4 * truth * truth)
    }
}

/// The sums of one pixel's pilot.
#[derive(Debug, Clone, Copy, Default)]
pub struct PilotStatistics {
    /// A_ll, A_lb, A_bb.
    a: [f64; 3],
    b_light: DVec3,
    b_bsdf: DVec3,
    light: Moments,
    bsdf: Moments,
    /// Σ luminance(f) / Σ_k n_k p_k over all samples: the pilot's balance-heuristic estimate.
    balance_sum: f64,
    shading_samples: u64,
}

impl std::ops::AddAssign<&PilotStatistics> for PilotStatistics {
    fn add_assign(&mut self, other: &PilotStatistics) {
        for (a, other_a) in self.a.iter_mut().zip(other.a) {
            *a += other_a;
        }
        self.b_light += other.b_light;
        self.b_bsdf += other.b_bsdf;
        self.light += other.light;
        self.bsdf += other.bsdf;
        self.balance_sum += other.balance_sum;
        self.shading_samples += other.shading_samples;
    }
}

/// How a pixel's system was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solution {
    /// The pixel shaded no point: the weights do not matter.
    Unused,
    Solved,
    /// The system was near-singular (or a technique found no light): balance weights.
    Fallback,
}

/// Below this A's determinant over A_ll A_bb, α would be mostly rounding.
const SINGULAR: f64 = 1e-6;

impl PilotStatistics {
    /// Whether any pixel sample reached a shading point.
    pub fn is_empty(&self) -> bool {
        self.shading_samples == 0
    }

    /// Counts a pixel sample that reached a shading point, before its techniques' samples.
    pub fn add_shading_point(&mut self) {
        self.shading_samples += 1;
    }

    /// Adds one technique's sample; `None` for one that failed, was blocked or reached no
    /// emitter, where only its own technique has density (a point of mass p_i with f = 0).
    pub fn add(&mut self, from: Technique, sample: Option<&TechniqueSample>, counts: SampleCounts) {
        let (n_light, n_bsdf) = (counts.light as f64, counts.bsdf as f64);
        let Some(s) = sample else {
            let (index, count, moments) = match from {
                Technique::Light => (0, n_light, &mut self.light),
                Technique::Bsdf => (2, n_bsdf, &mut self.bsdf),
            };
            self.a[index] += 1.0 / (count * count);
            moments.add(0.0);
            return;
        };
        let (p_light, p_bsdf) = (s.pdf_light as f64, s.pdf_bsdf as f64);
        let mixture = n_light * p_light + n_bsdf * p_bsdf;
        if !(mixture > 0.0 && mixture.is_finite()) {
            return;
        }
        let inverse_square = 1.0 / (mixture * mixture);
        let f = s.integrand.as_dvec3();
        self.a[0] += p_light * p_light * inverse_square;
        self.a[1] += p_light * p_bsdf * inverse_square;
        self.a[2] += p_bsdf * p_bsdf * inverse_square;
        self.b_light += f * (p_light * inverse_square);
        self.b_bsdf += f * (p_bsdf * inverse_square);
        let alone = luminance(s.integrand) as f64;
        self.balance_sum += alone / mixture;
        match from {
            Technique::Light => self.light.add(alone / p_light),
            Technique::Bsdf => self.bsdf.add(alone / p_bsdf),
        }
    }

    /// α = A⁻¹ b per channel, by Cramer's rule on the 2 × 2 system.
    pub fn optimal(&self) -> (PixelWeights, Solution) {
        let [a_ll, a_lb, a_bb] = self.a;
        if a_ll == 0.0 && a_bb == 0.0 {
            return (PixelWeights::BALANCE, Solution::Unused);
        }
        let determinant = a_ll * a_bb - a_lb * a_lb;
        if determinant.is_nan() || determinant <= SINGULAR * a_ll * a_bb {
            return (PixelWeights::BALANCE, Solution::Fallback);
        }
        let alpha_light = (self.b_light * a_bb - self.b_bsdf * a_lb) / determinant;
        let alpha_bsdf = (self.b_bsdf * a_ll - self.b_light * a_lb) / determinant;
        if !(alpha_light.is_finite() && alpha_bsdf.is_finite()) {
            return (PixelWeights::BALANCE, Solution::Fallback);
        }
        let weights = PixelWeights {
            alpha_light: alpha_light.as_vec3(),
            alpha_bsdf: alpha_bsdf.as_vec3(),
            ..PixelWeights::BALANCE
        };
        (weights, Solution::Solved)
    }

    /// c_i = 1 / Var_i, scaled to sum to one; balance where the pilot found no light.
    pub fn variance_aware(&self) -> (PixelWeights, Solution) {
        if self.is_empty() {
            return (PixelWeights::BALANCE, Solution::Unused);
        }
        let truth = self.balance_sum / self.shading_samples as f64;
        if !(truth > 0.0 && truth.is_finite()) {
            return (PixelWeights::BALANCE, Solution::Fallback);
        }
        let (light, bsdf) = (self.light.variance(truth), self.bsdf.variance(truth));
        let total = light + bsdf;
        let weights = PixelWeights {
            scale_light: (bsdf / total) as f32,
            scale_bsdf: (light / total) as f32,
            ..PixelWeights::BALANCE
        };
        (weights, Solution::Solved)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    const ONE_EACH: SampleCounts = SampleCounts { light: 1, bsdf: 1 };

    fn sample(integrand: f32, pdf_light: f32, pdf_bsdf: f32) -> TechniqueSample {
        TechniqueSample { integrand: Rgb::splat(integrand), pdf_light, pdf_bsdf }
    }

    /// Random densities, f = 2 p_l + 3 p_b: the control variate explains f exactly.
    fn linear_pilot() -> PilotStatistics {
        let mut statistics = PilotStatistics::default();
        let mut rng = Rng::new(7, 0);
        for index in 0..64 {
            let (p_light, p_bsdf) = (0.1 + 4.0 * rng.next_f32(), 0.1 + 2.0 * rng.next_f32());
            statistics.add_shading_point();
            let technique = if index % 2 == 0 { Technique::Light } else { Technique::Bsdf };
            statistics.add(technique, Some(&sample(2.0 * p_light + 3.0 * p_bsdf, p_light, p_bsdf)), ONE_EACH);
        }
        statistics
    }

    #[test]
    fn alpha_recovers_an_integrand_made_of_the_densities() {
        let (weights, solution) = linear_pilot().optimal();
        assert_eq!(solution, Solution::Solved);
        assert!((weights.alpha_light - Rgb::splat(2.0)).abs().max_element() < 1e-4, "{weights:?}");
        assert!((weights.alpha_bsdf - Rgb::splat(3.0)).abs().max_element() < 1e-4, "{weights:?}");
    }

    #[test]
    fn proportional_densities_fall_back_to_balance() {
        let mut statistics = PilotStatistics::default();
        for index in 0..16 {
            let p = 0.5 + index as f32;
            statistics.add_shading_point();
            statistics.add(Technique::Light, Some(&sample(1.0, p, 2.0 * p)), ONE_EACH);
        }
        assert_eq!(statistics.optimal(), (PixelWeights::BALANCE, Solution::Fallback));
        assert_eq!(PilotStatistics::default().optimal().1, Solution::Unused);
    }

    #[test]
    fn a_technique_that_missed_the_light_gets_the_smaller_share() {
        let mut statistics = PilotStatistics::default();
        for _ in 0..16 {
            statistics.add_shading_point();
            // Light sampling finds nothing; BSDF sampling always finds f / p = 1.
            statistics.add(Technique::Light, None, ONE_EACH);
            statistics.add(Technique::Bsdf, Some(&sample(0.5, 0.01, 0.5)), ONE_EACH);
        }
        let (weights, solution) = statistics.variance_aware();
        assert_eq!(solution, Solution::Solved);
        assert!(weights.scale_light < 0.01 * weights.scale_bsdf, "{weights:?}");
        assert!((weights.scale_light + weights.scale_bsdf - 1.0).abs() < 1e-6);
    }
}
