//! Sine and cosine of an angle within an eighth of a turn, by polynomials: no range reduction
//! and no call into libm, so that they inline into the lane loops and run as vectors.
//!
//! Both are the Taylor series to degree 9 (sine) and 8 (cosine), evaluated in Horner form with
//! plain multiplies and adds (no FMA, so that every instruction-set level gives the same bits).
//! Over |t| ≤ π/4 the series' truncation is below 3e-8 and the result is within 2 ulp of the
//! true value (`stays_within_two_ulp_over_the_domain` checks it against f64).

/// The largest |t| the polynomials are accurate for.
#[cfg(any(test, feature = "internals"))]
pub const EIGHTH_TURN: f32 = std::f32::consts::FRAC_PI_4;

/// (sin t, cos t) for |t| ≤ π/4.
#[inline(always)]
pub fn sin_cos_eighth_turn(t: f32) -> (f32, f32) {
    let t2 = t * t;
    let sin =
        t * (1.0 + t2 * (-1.0 / 6.0 + t2 * (1.0 / 120.0 + t2 * (-1.0 / 5040.0 + t2 * (1.0 / 362_880.0)))));
    let cos = 1.0 + t2 * (-0.5 + t2 * (1.0 / 24.0 + t2 * (-1.0 / 720.0 + t2 * (1.0 / 40_320.0))));
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How many f32 steps `value` is from `exact`, in units of the f32 spacing at `exact`.
    fn ulps(value: f32, exact: f64) -> f64 {
        let spacing = (exact.abs() as f32).max(f32::MIN_POSITIVE);
        let ulp = (f32::from_bits(spacing.to_bits() + 1) - spacing) as f64;
        (value as f64 - exact).abs() / ulp
    }

    #[test]
    fn stays_within_two_ulp_over_the_domain() {
        let steps = 2_000_000;
        let (mut worst_sin, mut worst_cos) = (0.0f64, 0.0f64);
        for step in 0..=steps {
            let t = -EIGHTH_TURN + 2.0 * EIGHTH_TURN * (step as f32 / steps as f32);
            let (sin, cos) = sin_cos_eighth_turn(t);
            worst_sin = worst_sin.max(ulps(sin, (t as f64).sin()));
            worst_cos = worst_cos.max(ulps(cos, (t as f64).cos()));
        }
        assert!(worst_sin <= 2.0 && worst_cos <= 2.0, "sin {worst_sin:.2} ulp, cos {worst_cos:.2} ulp");
        // The bound is near what the polynomials reach, so a worse polynomial fails it.
        assert!(worst_sin > 0.5 || worst_cos > 0.5, "sin {worst_sin:.2} ulp, cos {worst_cos:.2} ulp");
    }

    #[test]
    fn is_exact_at_zero_and_odd_and_even() {
        assert_eq!(sin_cos_eighth_turn(0.0), (0.0, 1.0));
        for t in [1e-20, 1e-3, 0.3, EIGHTH_TURN] {
            let (sin, cos) = sin_cos_eighth_turn(t);
            assert_eq!(sin_cos_eighth_turn(-t), (-sin, cos), "t = {t}");
        }
    }
}
