//! Image error against a reference: relMSE, RMSE and MAPE over all pixels and channels.

use glam::Vec3;

/// ε in the relative metrics, so that black reference pixels do not dominate.
pub const RELATIVE_EPSILON: f64 = 0.01;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ImageError {
    /// Mean of (x − r)² / (r² + ε).
    pub relmse: f64,
    /// √(mean of (x − r)²).
    pub rmse: f64,
    /// Mean of |x − r| / (r + ε).
    pub mape: f64,
}

/// `None` when the images differ in width or height, or are empty; rows are `width` long.
pub fn image_error(
    image: &[Vec3],
    width: u32,
    reference: &[Vec3],
    reference_width: u32,
) -> Option<ImageError> {
    if width != reference_width || image.len() != reference.len() || image.is_empty() {
        return None;
    }
    let (mut relmse, mut squared, mut mape) = (0.0, 0.0, 0.0);
    for (x, r) in image.iter().zip(reference) {
        for (x, r) in x.to_array().into_iter().zip(r.to_array()) {
            let (x, r) = (x as f64, r as f64);
            let difference = x - r;
            relmse += difference * difference / (r * r + RELATIVE_EPSILON);
            squared += difference * difference;
            mape += difference.abs() / (r.abs() + RELATIVE_EPSILON);
        }
    }
    let n = (3 * image.len()) as f64;
    Some(ImageError { relmse: relmse / n, rmse: (squared / n).sqrt(), mape: mape / n })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_answers_on_hand_made_images() {
        let reference = [Vec3::splat(1.0), Vec3::splat(0.0)];
        assert_eq!(
            image_error(&reference, 2, &reference, 2),
            Some(ImageError { relmse: 0.0, rmse: 0.0, mape: 0.0 })
        );
        // One pixel off by 0.5 in every channel, the other exact.
        let image = [Vec3::splat(1.5), Vec3::splat(0.0)];
        let error = image_error(&image, 2, &reference, 2).unwrap();
        assert!((error.relmse - 0.5 * 0.25 / 1.01).abs() < 1e-12);
        assert!((error.rmse - (0.5f64 * 0.25).sqrt()).abs() < 1e-12);
        assert!((error.mape - 0.5 * 0.5 / 1.01).abs() < 1e-12);
        // On black, ε keeps the relative error finite: 0.1² / 0.01 = 1 per channel.
        let on_black = image_error(&[Vec3::splat(0.1)], 1, &[Vec3::ZERO], 1).unwrap();
        assert!((on_black.relmse - 1.0).abs() < 1e-6);
        assert_eq!(image_error(&image, 2, &reference[..1], 1), None);
        // Same pixel count, other shape: 1 × 2 against 2 × 1.
        assert_eq!(image_error(&image, 1, &reference, 2), None);
    }
}
