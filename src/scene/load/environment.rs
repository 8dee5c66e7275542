//! The `[environment]` table: a map or a constant radiance, scaled and turned.

use toml::Spanned;

use super::super::file::{EnvironmentSection, InterpolationName};
use super::{Environment, Loader, SceneError};
use crate::files::texture_image::read_float_image;
use crate::light::{EnvironmentMap, Interpolation};
use crate::math::limits;

impl Loader<'_> {
    pub(super) fn environment(
        &mut self,
        section: &Spanned<EnvironmentSection>,
    ) -> Result<Environment, SceneError> {
        let env = section.get_ref();
        let map = match (&env.file, &env.radiance) {
            (Some(file), None) => {
                let path = self.relative(file.get_ref());
                self.inputs.push(path.clone());
                let (width, height, texels) =
                    read_float_image(&path).map_err(|e| SceneError::new(&path, e.to_string()))?;
                EnvironmentMap::from_texels(width as usize, height as usize, texels)
                    .map_err(|e| SceneError::new(&path, e.to_string()))?
            }
            (None, Some(radiance)) => EnvironmentMap::constant(
                limits::color(radiance.get_ref().0, "radiance").map_err(self.line_error(radiance.span()))?,
            ),
            _ => {
                let message = "[environment] needs exactly one of `file` and `radiance`";
                return Err(self.error_at(section.span(), message));
            }
        };
        let scale = match &env.scale {
            Some(scale) if !(0.0..=limits::MAX_RADIANCE).contains(scale.get_ref()) => {
                let message =
                    format!("scale must be in [0, {:e}], not {}", limits::MAX_RADIANCE, scale.get_ref());
                return Err(self.error_at(scale.span(), message));
            }
            Some(scale) => {
                map.check_scaled(*scale.get_ref()).map_err(self.line_error(scale.span()))?;
                *scale.get_ref()
            }
            None => 1.0,
        };
        let map = match env.interpolation.as_ref().map(|i| (*i.get_ref(), i.span())) {
            Some((InterpolationName::Bilinear, span)) => {
                map.interpolated(Interpolation::Bilinear).map_err(self.line_error(span))?
            }
            _ => map,
        };
        let rotation = match &env.transform {
            Some(transform) => Some(
                super::super::transform::rotation(transform.get_ref())
                    .map_err(self.line_error(transform.span()))?,
            ),
            None => None,
        };
        Ok(Environment { map, scale, rotation })
    }
}
