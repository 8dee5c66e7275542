//! Pinhole camera: Mitsuba's `perspective` sensor with `fov_axis = "y"`.

use glam::{Vec2, Vec3};

use super::pixel_filter::{FilmSample, PixelFilter};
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
    #[error("crop {0:?} must be at least 1 x 1 and lie inside the {1} x {2} film")]
    Crop([u32; 4], u32, u32),
    #[error("near_clip {0} and far_clip {1} must satisfy 0 <= near_clip < far_clip, near_clip finite")]
    Clip(f32, f32),
}

/// Distances along the view direction between which the camera sees (Mitsuba's `near_clip`
/// and `far_clip`): a camera ray is the segment between the two planes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clip {
    pub near: f32,
    pub far: f32,
}

/// A window of the film rendered alone, `width` x `height` pixels from (`x`, `y`): its pixels
/// are the film's own, sampled as the whole film samples them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Crop {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

/// `v` / |v|, scaled first so that neither tiny nor huge vectors under- or overflow.
fn normalize(v: Vec3) -> Option<Vec3> {
    let largest = v.abs().max_element();
    if !(largest > 0.0 && largest.is_finite()) {
        return None;
    }
    (v / largest).try_normalize()
}

#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    tan_half_fov: f32,
    film_width: u32,
    film_height: u32,
    /// The rendered window; the whole film unless cropped.
    crop: Crop,
    /// `None`: every distance from the eye on.
    clip: Option<Clip>,
    /// Where in and around its pixel a sample lies, and its weight.
    filter: PixelFilter,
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
            film_width: width,
            film_height: height,
            crop: Crop { x: 0, y: 0, width, height },
            clip: None,
            filter: PixelFilter::Box,
        })
    }

    /// The camera whose samples lie where `filter` draws them.
    pub fn filtered(self, filter: PixelFilter) -> Self {
        Camera { filter, ..self }
    }

    /// Where a sample of the pixel with corner `pixel` lies on the film, from its 2D value.
    #[inline(always)]
    pub fn film_sample(&self, pixel: Vec2, u: Vec2) -> FilmSample {
        self.filter.sample(pixel, u)
    }

    /// The camera seeing only what lies between the planes `clip.near` and `clip.far` in front
    /// of it.
    pub fn clipped(self, clip: Clip) -> Result<Self, CameraError> {
        if !(clip.near >= 0.0 && clip.near.is_finite() && clip.far > clip.near) {
            return Err(CameraError::Clip(clip.near, clip.far));
        }
        Ok(Camera { clip: Some(clip), ..self })
    }

    /// The camera rendering only the window `crop` of its film.
    pub fn cropped(self, crop: Crop) -> Result<Self, CameraError> {
        let inside =
            |offset: u32, size: u32, film: u32| size >= 1 && offset as u64 + size as u64 <= film as u64;
        if !inside(crop.x, crop.width, self.film_width) || !inside(crop.y, crop.height, self.film_height) {
            let window = [crop.x, crop.y, crop.width, crop.height];
            return Err(CameraError::Crop(window, self.film_width, self.film_height));
        }
        Ok(Camera { crop, ..self })
    }

    /// Width of the rendered image: the crop window's.
    pub fn width(&self) -> u32 {
        self.crop.width
    }

    pub fn height(&self) -> u32 {
        self.crop.height
    }

    pub fn film_width(&self) -> u32 {
        self.film_width
    }

    pub fn film_height(&self) -> u32 {
        self.film_height
    }

    /// The window of the film that is rendered.
    pub fn crop(&self) -> Crop {
        self.crop
    }

    /// The film pixel that pixel (x, y) of the rendered image is.
    pub fn film_pixel(&self, x: u32, y: u32) -> (u32, u32) {
        (x + self.crop.x, y + self.crop.y)
    }

    /// The primary ray through film position `film` (pixels of the whole film, cropped or not;
    /// (0, 0) is its top-left corner).
    #[inline(always)]
    pub fn ray(&self, film: Vec2) -> Ray {
        let mut ray = Ray::new(self.eye, self.direction(film));
        if let Some(clip) = self.clip {
            (ray.tnear, ray.tfar) = clip_distances(clip, ray.direction.dot(self.forward));
        }
        ray
    }

    /// The unit direction of the ray through `film`.
    #[inline(always)]
    fn direction(&self, film: Vec2) -> Vec3 {
        let aspect = self.film_width as f32 / self.film_height as f32;
        let ndc_x = 2.0 * film.x / self.film_width as f32 - 1.0;
        let ndc_y = 1.0 - 2.0 * film.y / self.film_height as f32;
        let direction = self.forward
            + ndc_x * aspect * self.tan_half_fov * self.right
            + ndc_y * self.tan_half_fov * self.up;
        direction.normalize()
    }

    /// `ray` through each pixel's film sample from its jitter, into `rays`, 16 lanes at a time
    /// as arrays of each coordinate: loops of a fixed count, inlined, which the compiler
    /// vectorizes. `weights` gets each sample's filter weight, and stays empty for a box filter.
    #[inline(always)]
    pub fn rays(&self, pixels: &[Vec2], jitters: &[Vec2], rays: &mut Vec<Ray>, weights: &mut Vec<f32>) {
        const LANES: usize = 16;
        rays.clear();
        rays.resize(pixels.len(), Ray::new(self.eye, self.forward));
        weights.clear();
        let box_filter = self.filter.is_box();
        let batches = rays.chunks_mut(LANES).zip(pixels.chunks(LANES).zip(jitters.chunks(LANES)));
        for (rays, (pixels, jitters)) in batches {
            let mut film = [[0.0; LANES]; 2];
            // The box filter's loop apart, branch-free, so that it stays a vector loop.
            if box_filter {
                for (lane, (&pixel, &jitter)) in pixels.iter().zip(jitters).enumerate() {
                    let position = pixel + jitter;
                    (film[0][lane], film[1][lane]) = (position.x, position.y);
                }
            } else {
                for (lane, (&pixel, &jitter)) in pixels.iter().zip(jitters).enumerate() {
                    let sample = self.filter.sample(pixel, jitter);
                    weights.push(sample.weight);
                    (film[0][lane], film[1][lane]) = (sample.position.x, sample.position.y);
                }
            }
            let (mut xs, mut ys, mut zs) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            for lane in 0..LANES {
                let direction = self.direction(Vec2::new(film[0][lane], film[1][lane]));
                (xs[lane], ys[lane], zs[lane]) = (direction.x, direction.y, direction.z);
            }
            for (ray, ((x, y), z)) in rays.iter_mut().zip(xs.into_iter().zip(ys).zip(zs)) {
                ray.direction = Vec3::new(x, y, z);
            }
        }
        if let Some(clip) = self.clip {
            for ray in rays.iter_mut() {
                (ray.tnear, ray.tfar) = clip_distances(clip, ray.direction.dot(self.forward));
            }
        }
    }
}

/// The distances along a unit direction at `cos_view` to the view direction at which it
/// crosses the clip planes.
#[inline(always)]
fn clip_distances(clip: Clip, cos_view: f32) -> (f32, f32) {
    (clip.near / cos_view, clip.far / cos_view)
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

    /// The 16-lane batch gives each lane `ray`'s bits, over whole and partial batches.
    #[test]
    fn rays_in_batches_are_each_rays_own() {
        let camera = Camera::new(Vec3::new(0.3, 1.0, 3.4), Vec3::Y, Vec3::Y, 40.0, 64, 48).unwrap();
        let mut rng = crate::sampling::Rng::new(5, 1);
        let clipped = camera.clone().clipped(Clip { near: 0.5, far: 7.0 }).unwrap();
        let gaussian =
            camera.clone().filtered(PixelFilter::Gaussian(super::super::GaussianFilter::new(0.5).unwrap()));
        let cameras =
            [(camera.clone(), 1), (camera.clone(), 16), (camera.clone(), 37), (clipped, 37), (gaussian, 37)];
        for (camera, count) in cameras {
            let pixels: Vec<Vec2> = (0..count).map(|i| Vec2::new((i % 64) as f32, (i / 3) as f32)).collect();
            let jitters: Vec<Vec2> = (0..count).map(|_| rng.next_vec2()).collect();
            let (mut rays, mut weights) = (Vec::new(), Vec::new());
            camera.rays(&pixels, &jitters, &mut rays, &mut weights);
            let samples: Vec<FilmSample> =
                pixels.iter().zip(&jitters).map(|(&p, &j)| camera.film_sample(p, j)).collect();
            let expected: Vec<Ray> = samples.iter().map(|s| camera.ray(s.position)).collect();
            assert_eq!(rays, expected, "{count} lanes");
            let expected_weights: Vec<f32> = samples.iter().map(|s| s.weight).collect();
            assert!(
                weights == expected_weights
                    || (weights.is_empty() && expected_weights.iter().all(|&w| w == 1.0))
            );
        }
    }

    /// A clipped ray runs from the near plane to the far plane, at an angle or straight ahead.
    #[test]
    fn clip_planes_bound_every_ray() {
        let camera = Camera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, 200, 100).unwrap();
        let clipped = camera.clone().clipped(Clip { near: 0.5, far: 10.0 }).unwrap();
        for film in [Vec2::new(100.0, 50.0), Vec2::ZERO, Vec2::new(13.0, 77.0)] {
            let ray = clipped.ray(film);
            let depth = |t: f32| -(ray.origin + t * ray.direction).z;
            assert!(
                (depth(ray.tnear) - 0.5).abs() < 1e-6 && (depth(ray.tfar) - 10.0).abs() < 1e-5,
                "{ray:?}"
            );
        }
        for (near, far) in [(-1.0, 2.0), (2.0, 2.0), (f32::INFINITY, f32::INFINITY), (0.0, f32::NAN)] {
            assert!(
                matches!(camera.clone().clipped(Clip { near, far }), Err(CameraError::Clip(..))),
                "{near} {far}"
            );
        }
        assert_eq!(
            camera.clone().clipped(Clip { near: 0.0, far: f32::INFINITY }).unwrap().ray(Vec2::ZERO),
            camera.ray(Vec2::ZERO)
        );
    }

    #[test]
    fn a_cropped_camera_sees_its_window_of_the_film() {
        let camera = Camera::new(Vec3::ZERO, -Vec3::Z, Vec3::Y, 90.0, 200, 100).unwrap();
        let crop = Crop { x: 30, y: 20, width: 50, height: 10 };
        let cropped = camera.clone().cropped(crop).unwrap();
        assert_eq!((cropped.width(), cropped.height(), cropped.film_width()), (50, 10, 200));
        assert_eq!(cropped.film_pixel(4, 5), (34, 25));
        let position = Vec2::new(34.25, 25.5);
        assert_eq!(cropped.ray(position).direction, camera.ray(position).direction);
        for bad in [Crop { width: 0, ..crop }, Crop { x: 151, ..crop }, Crop { y: u32::MAX, ..crop }] {
            assert!(matches!(camera.clone().cropped(bad), Err(CameraError::Crop(..))), "{bad:?}");
        }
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
