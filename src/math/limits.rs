//! The ranges scene values must lie in, checked before anything reaches Embree: beyond them
//! squared distances, areas and powers overflow f32, and Embree rejects the rays.

use glam::Vec3;

/// Largest magnitude of a coordinate or a radius.
pub const MAX_COORDINATE: f32 = 1e12;
/// Largest colour component: reflectances, radiances and intensities.
pub const MAX_RADIANCE: f32 = 1e10;
/// Smallest extent of a whole scene: below it squared distances fall out of f32's normal range.
pub const MIN_SCENE_EXTENT: f32 = 1e-12;

/// A value outside the range it must lie in, and what it was.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct OutOfRange(pub String);

/// A point with every coordinate finite and within ±`MAX_COORDINATE`.
pub fn point(value: [f32; 3], what: &str) -> Result<Vec3, OutOfRange> {
    if value.iter().all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE) {
        Ok(Vec3::from_array(value))
    } else {
        Err(OutOfRange(format!(
            "{what} must have finite coordinates within ±{MAX_COORDINATE:e}, not {value:?}"
        )))
    }
}

/// A direction: a point's bounds and not zero, returned as a unit vector.
pub fn direction(value: [f32; 3], what: &str) -> Result<Vec3, OutOfRange> {
    let vector = point(value, what)?;
    let largest = vector.abs().max_element();
    if largest == 0.0 {
        return Err(OutOfRange(format!("{what} must not be zero, not {value:?}")));
    }
    // Divided by its largest component first, so that a tiny vector's square does not underflow.
    Ok((vector / largest).normalize())
}

/// An angle in degrees within [`low`, `high`].
pub fn angle_degrees(value: f32, what: &str, low: f32, high: f32) -> Result<f32, OutOfRange> {
    if (low..=high).contains(&value) {
        Ok(value)
    } else {
        Err(OutOfRange(format!("{what} must be in [{low}, {high}] degrees, not {value:?}")))
    }
}

/// A colour with every component finite, in [0, `MAX_RADIANCE`].
pub fn color(value: [f32; 3], what: &str) -> Result<Vec3, OutOfRange> {
    if value.iter().all(|c| (0.0..=MAX_RADIANCE).contains(c)) {
        Ok(Vec3::from_array(value))
    } else {
        Err(OutOfRange(format!("{what} must be finite and in [0, {MAX_RADIANCE:e}], not {value:?}")))
    }
}

/// A radius in (0, `MAX_COORDINATE`].
pub fn radius(value: f32) -> Result<f32, OutOfRange> {
    if value > 0.0 && value <= MAX_COORDINATE {
        Ok(value)
    } else {
        Err(OutOfRange(format!("radius must be in (0, {MAX_COORDINATE:e}], not {value:?}")))
    }
}

/// A microfacet roughness in (0, 1].
pub fn roughness(value: f32) -> Result<f32, OutOfRange> {
    if value > 0.0 && value <= 1.0 {
        Ok(value)
    } else {
        Err(OutOfRange(format!("alpha must be in (0, 1], not {value:?}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_direction_of_any_nonzero_length_within_bounds_becomes_its_unit_vector() {
        for tiny in [1e-30, f32::MIN_POSITIVE, 1e-45] {
            assert_eq!(direction([0.0, -tiny, 0.0], "d").unwrap(), Vec3::NEG_Y, "{tiny:e}");
        }
        let large = direction([MAX_COORDINATE, MAX_COORDINATE, 0.0], "d").unwrap();
        assert!((large - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6, "{large}");
        assert!(direction([0.0, -0.0, 0.0], "d").is_err());
    }
}
