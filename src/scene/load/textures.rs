//! `[[texture]]` sections: checkerboards and images, each placed by its `to_uv` map.

use std::sync::Arc;

use glam::{Affine2, Mat2, Vec2};
use toml::Spanned;

use super::super::file::{TextureFilterName, TextureKind, TextureSection, Triple, WrapName};
use super::{Loader, SceneError};
use crate::files::texture_image::read_texture_image;
use crate::math::limits;
use crate::texture::{srgb_to_linear, Bitmap, Checkerboard, Filter, PlacedTexture, Texture, Wrap};

impl Loader<'_> {
    pub(super) fn add_texture(&mut self, section: &Spanned<TextureSection>) -> Result<(), SceneError> {
        let t = section.get_ref();
        let name = t.name.get_ref();
        if self.textures.iter().any(|(n, _)| n == name) {
            return Err(self.error_at(t.name.span(), format!("texture {name:?} is defined twice")));
        }
        let misplaced = match t.kind {
            TextureKind::Checkerboard => [
                ("file", t.file.as_ref().map(Spanned::span)),
                ("filter", t.filter.as_ref().map(Spanned::span)),
                ("wrap", t.wrap.as_ref().map(Spanned::span)),
                ("raw", t.raw.as_ref().map(Spanned::span)),
            ],
            TextureKind::Bitmap => [
                ("color0", t.color0.as_ref().map(Spanned::span)),
                ("color1", t.color1.as_ref().map(Spanned::span)),
                ("file", None),
                ("filter", None),
            ],
        };
        if let Some((key, Some(span))) = misplaced.into_iter().find(|(_, span)| span.is_some()) {
            let kind = format!("{:?}", t.kind).to_lowercase();
            return Err(self.error_at(span, format!("`{key}` is not a key of a {kind} texture")));
        }
        let texture = match t.kind {
            TextureKind::Checkerboard => {
                let color = |value: &Option<Spanned<Triple>>, absent: f32, what: &str| {
                    self.checked(value, Triple([absent; 3]), |c| limits::color(c.0, what))
                };
                // Mitsuba's defaults.
                Texture::Checkerboard(Checkerboard {
                    color0: color(&t.color0, 0.4, "color0")?,
                    color1: color(&t.color1, 0.2, "color1")?,
                })
            }
            TextureKind::Bitmap => Texture::Bitmap(self.bitmap(section)?),
        };
        let to_uv = match &t.to_uv {
            None => Affine2::IDENTITY,
            Some(m) => {
                let [a, b, c, d, e, f] = *m.get_ref();
                if ![a, b, c, d, e, f].iter().all(|x| x.is_finite()) {
                    return Err(self.error_at(m.span(), "to_uv must be six finite numbers"));
                }
                Affine2::from_mat2_translation(
                    Mat2::from_cols(Vec2::new(a, d), Vec2::new(b, e)),
                    Vec2::new(c, f),
                )
            }
        };
        self.textures.push((name.clone(), Arc::new(PlacedTexture { texture, to_uv })));
        Ok(())
    }

    fn bitmap(&mut self, section: &Spanned<TextureSection>) -> Result<Bitmap, SceneError> {
        let t = section.get_ref();
        let Some(file) = &t.file else {
            return Err(self.error_at(section.span(), "a bitmap texture needs `file`"));
        };
        let path = self.relative(file.get_ref());
        self.inputs.push(path.clone());
        let image = read_texture_image(&path).map_err(|e| SceneError::new(&path, e.to_string()))?;
        let raw = t.raw.as_ref().is_some_and(|r| *r.get_ref());
        let decode = image.srgb && !raw;
        let texels = image
            .texels
            .into_iter()
            .map(|c| if decode { c.map(srgb_to_linear) } else { c })
            .collect::<Vec<_>>();
        if texels
            .iter()
            .any(|c| !c.is_finite() || c.min_element() < 0.0 || c.max_element() > limits::MAX_RADIANCE)
        {
            return Err(SceneError::new(
                &path,
                format!("texel values must be finite and in [0, {:e}]", limits::MAX_RADIANCE),
            ));
        }
        let filter = match t.filter.as_ref().map(|f| *f.get_ref()) {
            Some(TextureFilterName::Nearest) => Filter::Nearest,
            Some(TextureFilterName::Bilinear) | None => Filter::Bilinear,
        };
        let wrap = match t.wrap.as_ref().map(|w| *w.get_ref()) {
            Some(WrapName::Mirror) => Wrap::Mirror,
            Some(WrapName::Clamp) => Wrap::Clamp,
            Some(WrapName::Repeat) | None => Wrap::Repeat,
        };
        Bitmap::new(image.width, image.height, texels, filter, wrap)
            .ok_or_else(|| SceneError::new(&path, "the image's texels do not fill it"))
    }
}
