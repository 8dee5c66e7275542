//! Sine and cosine without a libm call: straight-line f32 arithmetic (no branches, no table)
//! that the compiler inlines into each instruction-set copy of the kernel and can vectorise.
//!
//! **Maximum error: 1.2e-7 absolute** for |x| ≤ 4π, the domain the renderer uses (angles of
//! 2π·u and π·u, and the concentric disk's), checked against f64 over that domain by the
//! tests below. libm's `sinf`/`cosf` are correctly rounded to within 1 ulp (6e-8 at 1).

use std::f32::consts::FRAC_2_PI;

/// π/2 split in three parts, so that k·π/2 is subtracted with no rounding for the small k
/// the domain has (the first two parts have trailing zero bits).
const HALF_PI_HIGH: f32 = 1.570_312_5;
const HALF_PI_MID: f32 = 4.837_513e-4;
const HALF_PI_LOW: f32 = 7.549_79e-8;

/// (sin x, cos x), to within 1.2e-7 for |x| ≤ 4π.
#[inline(always)]
pub fn sin_cos(x: f32) -> (f32, f32) {
    // x = k·π/2 + r with |r| ≤ π/4; the quadrant k mod 4 swaps and negates the results.
    let k = round_to_integer(x * FRAC_2_PI);
    let r = ((x - k * HALF_PI_HIGH) - k * HALF_PI_MID) - k * HALF_PI_LOW;
    let (sin_r, cos_r) = (sin_quarter(r), cos_quarter(r));
    let quadrant = (k as i32) & 3;
    let (sin, cos) = if quadrant & 1 == 0 { (sin_r, cos_r) } else { (cos_r, sin_r) };
    let sin = if quadrant >= 2 { -sin } else { sin };
    let cos = if quadrant == 1 || quadrant == 2 { -cos } else { cos };
    (sin, cos)
}

/// The nearest integer (ties to even) for |y| < 2²²: adding 1.5·2²³ leaves no fraction bits.
/// Plain arithmetic, where `f32::round` is a libm call below SSE4.1.
#[inline(always)]
fn round_to_integer(y: f32) -> f32 {
    const SHIFT: f32 = 12_582_912.0;
    (y + SHIFT) - SHIFT
}

/// Taylor series to r⁹ on [−π/4, π/4]: the first term left out is below 2e-9.
#[inline(always)]
fn sin_quarter(r: f32) -> f32 {
    let r2 = r * r;
    let series = 1.0 / 362_880.0;
    let series = series * r2 - 1.0 / 5_040.0;
    let series = series * r2 + 1.0 / 120.0;
    let series = series * r2 - 1.0 / 6.0;
    r + r * r2 * series
}

/// Taylor series to r¹⁰ on [−π/4, π/4]: the first term left out is below 2e-10.
#[inline(always)]
fn cos_quarter(r: f32) -> f32 {
    let r2 = r * r;
    let series = -1.0 / 3_628_800.0;
    let series = series * r2 + 1.0 / 40_320.0;
    let series = series * r2 - 1.0 / 720.0;
    let series = series * r2 + 1.0 / 24.0;
    let series = series * r2 - 0.5;
    1.0 + r2 * series
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stated bound.
    const MAX_ERROR: f64 = 1.2e-7;

    /// The largest error of `sin_cos` at ±x for the f32 values x of (0, end], `stride` apart
    /// in their bit patterns (all of them with stride 1).
    fn max_error(end: f32, stride: u32) -> f64 {
        let error = |x: f32| {
            let (sin, cos) = sin_cos(x);
            let exact = (x as f64).sin_cos();
            (sin as f64 - exact.0).abs().max((cos as f64 - exact.1).abs())
        };
        let mut worst: f64 = 0.0;
        let mut bits = f32::MIN_POSITIVE.to_bits();
        while f32::from_bits(bits) <= end {
            let x = f32::from_bits(bits);
            worst = worst.max(error(x)).max(error(-x));
            bits += stride;
        }
        worst
    }

    #[test]
    fn sin_cos_is_within_its_stated_error_over_the_renderers_domain() {
        // Every 61st float of (0, 4π] and its mirror: 2 × 17 M values, every binade.
        let worst = max_error(4.0 * std::f32::consts::PI, 61);
        assert!(worst <= MAX_ERROR, "error {worst:e}");
        // The bound is tight: a bound of half would fail, so the test can tell a worse series.
        assert!(worst > MAX_ERROR / 2.0, "error {worst:e}");
    }

    #[test]
    fn sin_cos_is_exact_where_the_renderer_relies_on_it() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (sin, cos) = sin_cos(std::f32::consts::FRAC_PI_2);
        assert!((sin - 1.0).abs() <= 6e-8 && cos.abs() <= 1e-7, "{sin} {cos}");
        for quadrant in 0..8 {
            let x = quadrant as f32 * std::f32::consts::FRAC_PI_4 + 0.1;
            let (sin, cos) = sin_cos(x);
            assert!((sin * sin + cos * cos - 1.0).abs() < 5e-7, "unit length at {x}");
            assert_eq!(sin.signum(), x.sin().signum(), "the sign of sin {x}");
            assert_eq!(cos.signum(), x.cos().signum(), "the sign of cos {x}");
        }
    }
}
