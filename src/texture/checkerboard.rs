//! Two colours in alternating squares, each half a unit of (u, v) wide.

use glam::Vec2;

use crate::math::color::Rgb;

#[derive(Debug, Clone, PartialEq)]
pub struct Checkerboard {
    pub color0: Rgb,
    pub color1: Rgb,
}

impl Checkerboard {
    #[inline(always)]
    pub fn eval(&self, uv: Vec2) -> Rgb {
        let upper = (uv - uv.floor()).cmpgt(Vec2::splat(0.5));
        if upper.x == upper.y {
            self.color0
        } else {
            self.color1
        }
    }

    pub fn mean(&self) -> Rgb {
        0.5 * (self.color0 + self.color1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squares_alternate_every_half_unit() {
        let board = Checkerboard { color0: Rgb::splat(0.4), color1: Rgb::splat(0.2) };
        assert_eq!(board.eval(Vec2::new(0.25, 0.25)), board.color0);
        assert_eq!(board.eval(Vec2::new(0.75, 0.25)), board.color1);
        assert_eq!(board.eval(Vec2::new(0.75, 0.75)), board.color0);
        assert_eq!(board.eval(Vec2::new(-0.25, 0.25)), board.color1, "negative coordinates wrap");
        assert_eq!(board.eval(Vec2::new(3.25, 7.75)), board.color1);
    }
}
