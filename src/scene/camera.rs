//! Pinhole camera: Mitsuba's `perspective` sensor with `fov_axis = "y"`.

use glam::{Vec2, Vec3};

use crate::math::ray::Ray;

#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum CameraError {
    #[error("camera eye and target coincide")]
    EyeAtTarget,
    #[error("camera up is zero")]
    UpIsZero,
    #[error("camera up is parallel to the viewing direction")]
    UpParallelToView,
    #[error("camera fov must be in (0, 180) degrees, not {0}")]
    FieldOfView(f32),
    #[error("film size must be positive, not {0} x {1}")]
    FilmSize(u32, u32),
}

/// `v` / |v|, scaled first so that neither tiny nor huge vectors under- or overflow.
fn normalize(v: Vec3) -> Option<Vec3> {
    let largest = v.abs().max_element();
    if !(largest > 0.0 && largest.is_finite()) {
        return None;
    }
    (v / largest).try_normalize()
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    tan_half_fov: f32,
    width: u32,
    height: u32,
}

impl Camera {
    /// `fov_degrees` is the vertical field of view.
    pub fn new(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_degrees: f32,
        width: u32,
        height: u32,
    ) -> Result<Self, CameraError> {
        let forward = normalize(target - eye).ok_or(CameraError::EyeAtTarget)?;
        let up = normalize(up).ok_or(CameraError::UpIsZero)?;
        let right = normalize(forward.cross(up)).ok_or(CameraError::UpParallelToView)?;
        if !(fov_degrees > 0.0 && fov_degrees < 180.0) {
            return Err(CameraError::FieldOfView(fov_degrees));
        }
        if width == 0 || height == 0 {
            return Err(CameraError::FilmSize(width, height));
        }
        Ok(Camera {
            eye,
            forward,
            right,
            up: right.cross(forward),
            tan_half_fov: (fov_degrees.to_radians() / 2.0).tan(),
            width,
            height,
        })
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// The primary ray through film position `film` (pixels; (0, 0) is the top-left corner).
    pub fn ray(&self, film: Vec2) -> Ray {
        let aspect = self.width as f32 / self.height as f32;
        let ndc_x = 2.0 * film.x / self.width as f32 - 1.0;
        let ndc_y = 1.0 - 2.0 * film.y / self.height as f32;
        let direction = self.forward
            + ndc_x * aspect * self.tan_half_fov * self.right
            + ndc_y * self.tan_half_fov * self.up;
        Ray::new(self.eye, direction.normalize())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_corner_and_orientation() {
        let camera = Camera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, 200, 100).unwrap();
        let centre = camera.ray(Vec2::new(100.0, 50.0));
        assert!((centre.direction - -Vec3::Z).length() < 1e-6);
        // Top-left corner: tan(45°) = 1 vertically, aspect 2 horizontally.
        let corner = camera.ray(Vec2::ZERO).direction;
        let expected = Vec3::new(-2.0, 1.0, -1.0).normalize();
        assert!((corner - expected).length() < 1e-6, "{corner}");
    }

    #[test]
    fn degenerate_cameras_are_errors() {
        assert_eq!(Camera::new(Vec3::ONE, Vec3::ONE, Vec3::Y, 40.0, 8, 8), Err(CameraError::EyeAtTarget));
        assert_eq!(Camera::new(Vec3::ZERO, Vec3::Y, Vec3::Y, 40.0, 8, 8), Err(CameraError::UpParallelToView));
        assert_eq!(
            Camera::new(Vec3::ZERO, Vec3::X, Vec3::Y, 180.0, 8, 8),
            Err(CameraError::FieldOfView(180.0))
        );
    }
}
