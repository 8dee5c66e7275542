//! The pixel reconstruction filter: a box (each sample counts in its own pixel alone), or
//! Mitsuba 3's tent or Gaussian, sampled by importance: a sample's film position is drawn from
//! the filter around its pixel's centre and its value weighted by f / p, whose mean is one
//! (exactly one for the tent, whose density is the filter itself).

use glam::Vec2;

use crate::sampling::Discrete;

/// Bins of the tabulated distribution over [−radius, radius], per axis.
const BINS: usize = 64;
/// Points of the midpoint rule that normalises the filter.
const QUADRATURE_POINTS: usize = 1 << 14;

#[derive(Debug, Clone, PartialEq)]
pub enum PixelFilter {
    Box,
    Tent(TentFilter),
    Gaussian(GaussianFilter),
}

/// Mitsuba's `tent` rfilter per axis: 1 − |x| / radius, zero beyond.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TentFilter {
    radius: f32,
}

/// Mitsuba's `gaussian` rfilter per axis: exp(−x² / 2σ²) less its value at the radius 4σ,
/// zero beyond.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianFilter {
    stddev: f32,
    radius: f32,
    /// Bins of [−radius, radius] chosen by their filter mass.
    bins: Discrete,
    /// ∫ f over [−radius, radius]: the weight is f / (p ∫ f).
    integral: f64,
}

/// Where a sample lies on the film, and what its value is worth there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmSample {
    pub position: Vec2,
    pub weight: f32,
}

impl PixelFilter {
    /// The film position of a sample of the pixel whose corner is `pixel`, from its 2D value.
    #[inline(always)]
    pub fn sample(&self, pixel: Vec2, u: Vec2) -> FilmSample {
        match self {
            PixelFilter::Box => FilmSample { position: pixel + u, weight: 1.0 },
            PixelFilter::Tent(tent) => FilmSample {
                position: pixel + Vec2::splat(0.5) + Vec2::new(tent.sample(u.x), tent.sample(u.y)),
                weight: 1.0,
            },
            PixelFilter::Gaussian(gaussian) => {
                let (x, weight_x) = gaussian.sample(u.x);
                let (y, weight_y) = gaussian.sample(u.y);
                FilmSample {
                    position: pixel + Vec2::splat(0.5) + Vec2::new(x, y),
                    weight: weight_x * weight_y,
                }
            }
        }
    }

    pub fn is_box(&self) -> bool {
        matches!(self, PixelFilter::Box)
    }
}

impl TentFilter {
    /// `None` unless the radius (in pixels) is positive and at most 16.
    pub fn new(radius: f32) -> Option<Self> {
        (radius > 0.0 && radius <= 16.0).then_some(TentFilter { radius })
    }

    /// An offset from the pixel's centre with density (1 − |x| / r) / r: the inverse of the
    /// triangle's distribution function, one half on each side.
    #[inline(always)]
    fn sample(&self, u: f32) -> f32 {
        match u < 0.5 {
            true => self.radius * ((2.0 * u).sqrt() - 1.0),
            false => self.radius * (1.0 - (2.0 - 2.0 * u).max(0.0).sqrt()),
        }
    }
}

impl GaussianFilter {
    /// `None` unless the standard deviation (in pixels) is positive and at most 16.
    pub fn new(stddev: f32) -> Option<Self> {
        if !(stddev > 0.0 && stddev <= 16.0) {
            return None;
        }
        let radius = 4.0 * stddev;
        let width = 2.0 * radius as f64 / BINS as f64;
        let mass = |bin: usize| {
            let start = -radius as f64 + bin as f64 * width;
            midpoint_integral(|x| gaussian(stddev, x), start, start + width, QUADRATURE_POINTS / BINS)
        };
        let masses: Vec<f64> = (0..BINS).map(mass).collect();
        let integral = masses.iter().sum();
        Some(GaussianFilter { stddev, radius, bins: Discrete::new(&masses)?, integral })
    }

    /// The filter at offset `x` from the pixel's centre.
    pub fn eval(&self, x: f64) -> f64 {
        gaussian(self.stddev, x)
    }

    /// An offset drawn in proportion to the bins' masses, uniform within its bin, and its
    /// weight f / (p ∫ f).
    #[inline(always)]
    fn sample(&self, u: f32) -> (f32, f32) {
        let chosen = self.bins.sample(u);
        let width = 2.0 * self.radius as f64 / BINS as f64;
        let offset = -self.radius as f64 + (chosen.index as f64 + chosen.remapped as f64) * width;
        let density = chosen.probability as f64 / width;
        (offset as f32, (self.eval(offset).max(0.0) / (density * self.integral)) as f32)
    }
}

/// exp(−x² / 2σ²) less its value at the radius 4σ (negative beyond it).
fn gaussian(stddev: f32, x: f64) -> f64 {
    let alpha = -1.0 / (2.0 * stddev as f64 * stddev as f64);
    let radius = 4.0 * stddev as f64;
    (alpha * x * x).exp() - (alpha * radius * radius).exp()
}

fn midpoint_integral(f: impl Fn(f64) -> f64, start: f64, end: f64, points: usize) -> f64 {
    let step = (end - start) / points as f64;
    (0..points).map(|i| f(start + (i as f64 + 0.5) * step)).sum::<f64>() * step
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mitsuba 3.9.1's `gaussian` rfilter (stddev 0.5) has radius 2 and these values; it
    /// evaluates exp in float32, within 5e-4 of the formula.
    #[test]
    fn the_gaussian_is_mitsubas() {
        let filter = GaussianFilter::new(0.5).unwrap();
        assert_eq!(filter.radius, 2.0);
        for (x, mitsuba) in [(0.0, 0.999247133731842), (0.5, 0.606423020362854), (1.0, 0.13496048748493195)] {
            assert!((filter.eval(x) - mitsuba).abs() < 5e-4, "{x}: {}", filter.eval(x));
        }
        assert!(
            filter.eval(2.0).abs() < 1e-12 && filter.eval(2.5) < 0.0,
            "zero at the radius, negative past it"
        );
    }

    /// Over stratified values the weights average to one, and the weighted offsets give the
    /// filter's moments: E[w g(x)] = ∫ f g / ∫ f for g = x² and x⁴ (closed forms from the
    /// quadrature), and E[w x] = 0.
    #[test]
    fn weighted_samples_integrate_against_the_filter() {
        for stddev in [0.5, 1.5] {
            let filter = GaussianFilter::new(stddev).unwrap();
            let radius = filter.radius as f64;
            let moment = |power: i32| {
                midpoint_integral(|x| filter.eval(x) * x.powi(power), -radius, radius, 1 << 20)
                    / filter.integral
            };
            let count = 1 << 20;
            let (mut weight, mut first, mut second, mut fourth) = (0.0, 0.0, 0.0, 0.0);
            for i in 0..count {
                let (x, w) = filter.sample((i as f32 + 0.5) / count as f32);
                let (x, w) = (x as f64, w as f64);
                weight += w;
                first += w * x;
                second += w * x * x;
                fourth += w * x.powi(4);
            }
            let mean = |sum: f64| sum / count as f64;
            assert!((mean(weight) - 1.0).abs() < 1e-5, "σ {stddev}: mean weight {}", mean(weight));
            assert!(mean(first).abs() < 1e-5, "σ {stddev}: {}", mean(first));
            assert!(
                (mean(second) / moment(2) - 1.0).abs() < 1e-4,
                "σ {stddev}: {} against {}",
                mean(second),
                moment(2)
            );
            assert!(
                (mean(fourth) / moment(4) - 1.0).abs() < 1e-4,
                "σ {stddev}: {} against {}",
                mean(fourth),
                moment(4)
            );
        }
        assert!(GaussianFilter::new(0.0).is_none() && GaussianFilter::new(f32::NAN).is_none());
    }

    /// The tent's offsets follow its distribution function, F(x) = (1 + x/r)² / 2 left of the
    /// centre and 1 − (1 − x/r)² / 2 right of it, and stay within the radius.
    #[test]
    fn tent_offsets_have_the_triangles_distribution() {
        for radius in [1.0f32, 2.5] {
            let tent = TentFilter::new(radius).unwrap();
            let count = 1 << 16;
            let offsets: Vec<f32> =
                (0..count).map(|i| tent.sample((i as f32 + 0.5) / count as f32)).collect();
            assert!(offsets.iter().all(|x| x.abs() <= radius), "r {radius}");
            for fraction in [-0.9f32, -0.5, -0.1, 0.0, 0.3, 0.75] {
                let x = fraction * radius;
                let t = 1.0 - x.abs() / radius;
                let expected = if x < 0.0 { t * t / 2.0 } else { 1.0 - t * t / 2.0 };
                let below = offsets.iter().filter(|&&o| o < x).count() as f32 / count as f32;
                assert!(
                    (below - expected).abs() < 2.0 / count as f32,
                    "r {radius}, x {x}: {below} against {expected}"
                );
            }
        }
        assert!(TentFilter::new(0.0).is_none() && TentFilter::new(f32::NAN).is_none());
        assert!(TentFilter::new(16.5).is_none());
    }

    #[test]
    fn a_gaussian_sample_lands_around_the_pixel_centre() {
        let filter = PixelFilter::Gaussian(GaussianFilter::new(0.5).unwrap());
        let sample = filter.sample(Vec2::new(10.0, 20.0), Vec2::splat(0.5));
        assert!((sample.position - Vec2::new(10.5, 20.5)).length() < 0.05, "{sample:?}");
        let corner = PixelFilter::Box.sample(Vec2::new(10.0, 20.0), Vec2::new(0.25, 0.75));
        assert_eq!(corner, FilmSample { position: Vec2::new(10.25, 20.75), weight: 1.0 });
    }
}
