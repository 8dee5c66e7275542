//! How fast error falls with samples: the least-squares slope of log(error) against log(spp),
//! about −1 for independent samples and steeper for well-stratified ones.

/// The slope through (x, y) points on log-log axes; `None` without two distinct positive x or
/// with a y that is not positive and finite.
pub fn log_log_slope(points: &[(f64, f64)]) -> Option<f64> {
    let usable = |&(x, y): &(f64, f64)| x > 0.0 && x.is_finite() && y > 0.0 && y.is_finite();
    if points.len() < 2 || !points.iter().all(usable) {
        return None;
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|(x, y)| (x.ln(), y.ln())).collect();
    let n = logs.len() as f64;
    let mean_x = logs.iter().map(|p| p.0).sum::<f64>() / n;
    let mean_y = logs.iter().map(|p| p.1).sum::<f64>() / n;
    let covariance: f64 = logs.iter().map(|(x, y)| (x - mean_x) * (y - mean_y)).sum();
    let variance: f64 = logs.iter().map(|(x, _)| (x - mean_x).powi(2)).sum();
    (variance > 0.0).then(|| covariance / variance)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_power_law_has_its_exponent_as_slope() {
        let points: Vec<(f64, f64)> =
            [16.0, 64.0, 256.0, 1024.0].map(|x: f64| (x, 3.0 * x.powf(-1.5))).to_vec();
        assert!((log_log_slope(&points).unwrap() + 1.5).abs() < 1e-12);
    }

    #[test]
    fn too_few_or_unusable_points_have_no_slope() {
        assert_eq!(log_log_slope(&[(16.0, 1.0)]), None);
        assert_eq!(log_log_slope(&[(16.0, 1.0), (16.0, 2.0)]), None);
        assert_eq!(log_log_slope(&[(16.0, 1.0), (64.0, 0.0)]), None);
        assert_eq!(log_log_slope(&[(16.0, 1.0), (64.0, f64::NAN)]), None);
    }
}
