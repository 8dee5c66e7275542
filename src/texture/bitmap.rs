//! An image over the unit square of (u, v), texel centres at half-integers of u · width and
//! v · height (row 0 at v = 0), looked up nearest or bilinearly, repeated, mirrored or clamped
//! outside it (Mitsuba's `bitmap`).

use glam::Vec2;

use crate::math::color::Rgb;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Filter {
    Nearest,
    Bilinear,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wrap {
    Repeat,
    Mirror,
    Clamp,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Bitmap {
    width: u32,
    height: u32,
    /// Linear colours, row by row from the top.
    texels: Vec<Rgb>,
    filter: Filter,
    wrap: Wrap,
    mean: Rgb,
}

impl Bitmap {
    /// `texels` already linear; `None` when their count is not width × height.
    pub fn new(width: u32, height: u32, texels: Vec<Rgb>, filter: Filter, wrap: Wrap) -> Option<Self> {
        if width == 0 || height == 0 || texels.len() != width as usize * height as usize {
            return None;
        }
        let sum = texels.iter().fold(glam::DVec3::ZERO, |sum, t| sum + t.as_dvec3());
        let mean = (sum / texels.len() as f64).as_vec3();
        Some(Bitmap { width, height, texels, filter, wrap, mean })
    }

    pub fn mean(&self) -> Rgb {
        self.mean
    }

    /// The texel at integer coordinates, after wrapping.
    #[inline(always)]
    fn texel(&self, x: i64, y: i64) -> Rgb {
        let x = wrap(x, self.width as i64, self.wrap);
        let y = wrap(y, self.height as i64, self.wrap);
        self.texels[y as usize * self.width as usize + x as usize]
    }

    #[inline(always)]
    pub fn eval(&self, uv: Vec2) -> Rgb {
        let size = Vec2::new(self.width as f32, self.height as f32);
        let position = uv * size;
        if !position.is_finite() {
            return Rgb::ZERO;
        }
        match self.filter {
            Filter::Nearest => self.texel(position.x.floor() as i64, position.y.floor() as i64),
            Filter::Bilinear => {
                let p = position - 0.5;
                let corner = p.floor();
                let t = p - corner;
                let (x, y) = (corner.x as i64, corner.y as i64);
                let top = self.texel(x, y) * (1.0 - t.x) + self.texel(x + 1, y) * t.x;
                let bottom = self.texel(x, y + 1) * (1.0 - t.x) + self.texel(x + 1, y + 1) * t.x;
                top * (1.0 - t.y) + bottom * t.y
            }
        }
    }
}

/// An index into 0..size by the wrap mode.
#[inline(always)]
fn wrap(index: i64, size: i64, mode: Wrap) -> i64 {
    match mode {
        Wrap::Repeat => index.rem_euclid(size),
        Wrap::Clamp => index.clamp(0, size - 1),
        Wrap::Mirror => {
            let period = index.rem_euclid(2 * size);
            if period < size {
                period
            } else {
                2 * size - 1 - period
            }
        }
    }
}

/// sRGB-encoded to linear, the standard curve.
pub fn srgb_to_linear(encoded: f32) -> f32 {
    if encoded <= 0.04045 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_by_one(filter: Filter, wrap: Wrap) -> Bitmap {
        Bitmap::new(2, 1, vec![Rgb::ZERO, Rgb::ONE], filter, wrap).unwrap()
    }

    #[test]
    fn bilinear_lookups_blend_between_texel_centres() {
        let image = two_by_one(Filter::Bilinear, Wrap::Clamp);
        assert_eq!(image.eval(Vec2::new(0.25, 0.5)), Rgb::ZERO, "a texel's centre is the texel");
        assert_eq!(image.eval(Vec2::new(0.5, 0.5)), Rgb::splat(0.5));
        assert_eq!(image.eval(Vec2::new(0.99, 0.5)), Rgb::ONE, "clamped past the last centre");
        let repeat = two_by_one(Filter::Bilinear, Wrap::Repeat);
        assert_eq!(repeat.eval(Vec2::new(1.0, 0.5)), Rgb::splat(0.5), "the seam blends both ends");
        assert_eq!(image.mean(), Rgb::splat(0.5));
    }

    #[test]
    fn wrap_modes_continue_the_image_outside_the_unit_square() {
        let at = |wrap, u: f32| two_by_one(Filter::Nearest, wrap).eval(Vec2::new(u, 0.5)).x;
        assert_eq!([at(Wrap::Repeat, 1.25), at(Wrap::Repeat, -0.25)], [0.0, 1.0]);
        assert_eq!(
            [at(Wrap::Mirror, 1.25), at(Wrap::Mirror, 1.75), at(Wrap::Mirror, -0.25)],
            [1.0, 0.0, 0.0]
        );
        assert_eq!([at(Wrap::Clamp, 5.0), at(Wrap::Clamp, -5.0)], [1.0, 0.0]);
    }

    #[test]
    fn the_srgb_curve_is_continuous_and_maps_the_ends_to_themselves() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.04045) - srgb_to_linear(0.040451)).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.214041).abs() < 1e-5);
    }
}
