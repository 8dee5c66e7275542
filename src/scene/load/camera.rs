//! The `[camera]` and `[film]` tables: the camera, its crop, clipping and pixel filter.

use glam::Vec3;
use toml::Spanned;

use super::super::file::{CameraSection, FilmSection, FilterName, SceneFile, Triple};
use super::super::{Camera, CameraError, Clip, Crop, GaussianFilter, PixelFilter, TentFilter};
use super::{Loader, SceneError};
use crate::math::limits;

impl Loader<'_> {
    pub(super) fn camera(&self, file: &SceneFile) -> Result<Camera, SceneError> {
        let film = file.film.get_ref();
        let (width, height) = (*film.width.get_ref(), *film.height.get_ref());
        // The film keeps two f64 RGB sums per pixel: 48 bytes, so 2^26 pixels take 3 GiB.
        if width > 1 << 15 || height > 1 << 15 || width as u64 * height as u64 > 1 << 26 {
            let span =
                if width > 1 << 15 || height <= 1 << 15 { film.width.span() } else { film.height.span() };
            return Err(self.error_at(span, "the film is limited to 32768 pixels a side and 2^26 in all"));
        }
        let c: &CameraSection = file.camera.get_ref();
        let point = |value: &Spanned<Triple>, what: &str| {
            limits::point(value.get_ref().0, what).map_err(self.line_error(value.span()))
        };
        let (eye, target) = (point(&c.eye, "eye")?, point(&c.target, "target")?);
        // A direction: any finite length will do, the camera normalises it.
        let up = match &c.up {
            Some(up) if up.get_ref().0.iter().all(|c| c.is_finite()) => Vec3::from_array(up.get_ref().0),
            Some(up) => {
                return Err(self.error_at(up.span(), format!("up must be finite, not {:?}", up.get_ref().0)))
            }
            None => Vec3::Y,
        };
        let camera = Camera::new(eye, target, up, *c.fov.get_ref(), width, height).map_err(|e| {
            let span = match e {
                CameraError::EyeAtTarget => c.target.span(),
                CameraError::UpParallelToView | CameraError::UpIsZero => {
                    c.up.as_ref().map_or(file.camera.span(), |up| up.span())
                }
                CameraError::FieldOfView(_) => c.fov.span(),
                CameraError::FilmSize(..) => {
                    if width == 0 {
                        film.width.span()
                    } else {
                        film.height.span()
                    }
                }
                CameraError::Crop(..) | CameraError::Clip(..) => file.film.span(),
            };
            self.error_at(span, e.to_string())
        })?;
        let camera = match (&c.near_clip, &c.far_clip) {
            (None, None) => camera,
            (near, far) => {
                let value = |v: &Option<Spanned<f32>>, default| v.as_ref().map_or(default, |v| *v.get_ref());
                let clip = Clip { near: value(near, 0.0), far: value(far, f32::INFINITY) };
                let span = near.as_ref().or(far.as_ref()).map_or(file.camera.span(), |v| v.span());
                camera.clipped(clip).map_err(self.line_error(span))?
            }
        };
        let camera = camera.filtered(self.pixel_filter(film)?);
        match &film.crop {
            Some(crop) => {
                let [x, y, width, height] = *crop.get_ref();
                camera.cropped(Crop { x, y, width, height }).map_err(self.line_error(crop.span()))
            }
            None => Ok(camera),
        }
    }

    pub(super) fn pixel_filter(&self, film: &FilmSection) -> Result<PixelFilter, SceneError> {
        let name = film.filter.as_ref().map_or(FilterName::Box, |f| *f.get_ref());
        let foreign = [
            ("filter_stddev", &film.filter_stddev, FilterName::Gaussian, "gaussian"),
            ("filter_radius", &film.filter_radius, FilterName::Tent, "tent"),
        ];
        for (key, value, owner, owner_name) in foreign {
            if let (Some(value), true) = (value, name != owner) {
                let message = format!("{key} is the {owner_name} filter's (filter = \"{owner_name}\")");
                return Err(self.error_at(value.span(), message));
            }
        }
        // A filter's width in pixels, checked within (0, 16].
        let width = |key: &str, value: &Option<Spanned<f32>>, default: f32| match value {
            Some(value) if !(*value.get_ref() > 0.0 && *value.get_ref() <= 16.0) => Err(self
                .error_at(value.span(), format!("{key} must be in (0, 16] pixels, not {}", value.get_ref()))),
            Some(value) => Ok(*value.get_ref()),
            None => Ok(default),
        };
        Ok(match name {
            FilterName::Box => PixelFilter::Box,
            FilterName::Tent => {
                let radius = width("filter_radius", &film.filter_radius, 1.0)?;
                PixelFilter::Tent(TentFilter::new(radius).expect("in range"))
            }
            FilterName::Gaussian => {
                let stddev = width("filter_stddev", &film.filter_stddev, 0.5)?;
                PixelFilter::Gaussian(GaussianFilter::new(stddev).expect("in range"))
            }
        })
    }
}
