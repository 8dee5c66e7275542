//! Pearson's chi-square test of observed bin counts against expected ones.

/// Asserts that `observed` could come from `expected` (bins expected to hold fewer than 5
/// samples are pooled into one); the threshold is χ²'s upper quantile for a tail of 1e-6.
pub fn assert_fits(observed: &[f64], expected: &[f64], what: &str) {
    let (mut chi2, mut bins, mut pooled_observed, mut pooled_expected) = (0.0, 0usize, 0.0, 0.0);
    for (o, e) in observed.iter().zip(expected) {
        if *e < 5.0 {
            pooled_observed += o;
            pooled_expected += e;
        } else {
            chi2 += (o - e) * (o - e) / e;
            bins += 1;
        }
    }
    if pooled_expected >= 5.0 {
        chi2 += (pooled_observed - pooled_expected).powi(2) / pooled_expected;
        bins += 1;
    }
    let threshold = upper_quantile((bins - 1) as f64);
    assert!(chi2 < threshold, "{what}: chi2 {chi2:.1} over {bins} bins, threshold {threshold:.1}");
}

/// Wilson–Hilferty approximation of χ²(dof)'s quantile for a tail of 1e-6 (z = 4.75).
fn upper_quantile(dof: f64) -> f64 {
    let a = 2.0 / (9.0 * dof);
    dof * (1.0 - a + 4.75 * a.sqrt()).powi(3)
}
