//! Textures: a colour that varies over a surface with its (u, v), through the texture's own
//! 2D affine `to_uv` map (Mitsuba's checkerboard and bitmap textures).

mod bitmap;
mod checkerboard;

pub use bitmap::{srgb_to_linear, Bitmap, Filter, Wrap};
pub use checkerboard::Checkerboard;

use glam::{Affine2, Vec2};

use crate::math::color::Rgb;

#[derive(Debug, Clone, PartialEq)]
pub enum Texture {
    Checkerboard(Checkerboard),
    Bitmap(Bitmap),
}

/// A texture and the map from surface (u, v) to its own coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedTexture {
    pub texture: Texture,
    pub to_uv: Affine2,
}

impl PlacedTexture {
    #[inline(always)]
    pub fn eval(&self, uv: Vec2) -> Rgb {
        let uv = self.to_uv.transform_point2(uv);
        match &self.texture {
            Texture::Checkerboard(t) => t.eval(uv),
            Texture::Bitmap(t) => t.eval(uv),
        }
    }

    /// The mean colour over one period of the texture (Mitsuba weights a plastic's lobes by it).
    pub fn mean(&self) -> Rgb {
        match &self.texture {
            Texture::Checkerboard(t) => t.mean(),
            Texture::Bitmap(t) => t.mean(),
        }
    }
}
