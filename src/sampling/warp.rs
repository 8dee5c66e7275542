//! Warps from the unit square to directions, in a local frame whose z axis is the normal.

use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, FRAC_PI_4};

use crate::math::trig::sin_cos_eighth_turn;
use crate::simd::lanes::V3;
use pulp::Simd;

/// A direction with the density it was drawn from (per steradian).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionSample {
    pub direction: Vec3,
    pub pdf_solid_angle: f32,
}

/// Cosine-weighted hemisphere around +z (Malley's method over a concentric disk).
#[inline(always)]
pub fn cosine_hemisphere(u: Vec2) -> DirectionSample {
    let disk = concentric_disk(u);
    let z = (1.0 - disk.length_squared()).max(0.0).sqrt();
    DirectionSample { direction: Vec3::new(disk.x, disk.y, z), pdf_solid_angle: z * FRAC_1_PI }
}

/// Shirley–Chiu concentric map of [0,1)² onto the unit disk. In the wedge around the y axis
/// the angle is π/2 − t, whose cosine and sine are t's sine and cosine: |t| ≤ π/4 either way.
#[inline(always)]
pub fn concentric_disk(u: Vec2) -> Vec2 {
    let offset = 2.0 * u - Vec2::ONE;
    if offset == Vec2::ZERO {
        return Vec2::ZERO;
    }
    if offset.x.abs() > offset.y.abs() {
        let (sin, cos) = sin_cos_eighth_turn(FRAC_PI_4 * (offset.y / offset.x));
        offset.x * Vec2::new(cos, sin)
    } else {
        let (sin, cos) = sin_cos_eighth_turn(FRAC_PI_4 * (offset.x / offset.y));
        offset.y * Vec2::new(sin, cos)
    }
}

/// `cosine_hemisphere(u).direction` for `S::F32_LANES` values of u at once, each lane with the
/// scalar warp's operations in its order (the wedge chosen by a mask, not a branch).
#[inline(always)]
pub fn cosine_hemisphere_lanes<S: Simd>(simd: S, ux: S::f32s, uy: S::f32s) -> V3<S::f32s> {
    let (one, two) = (simd.splat_f32s(1.0), simd.splat_f32s(2.0));
    let (x, y) = (simd.sub_f32s(simd.mul_f32s(two, ux), one), simd.sub_f32s(simd.mul_f32s(two, uy), one));
    let zero = simd.splat_f32s(0.0);
    let centre = simd.and_m32s(simd.equal_f32s(x, zero), simd.equal_f32s(y, zero));
    let around_x = simd.greater_than_f32s(simd.abs_f32s(x), simd.abs_f32s(y));
    let (along, across) = (simd.select_f32s(around_x, x, y), simd.select_f32s(around_x, y, x));
    let t = simd.mul_f32s(simd.splat_f32s(FRAC_PI_4), simd.div_f32s(across, along));
    let (sin, cos) = sin_cos_eighth_turn_lanes(simd, t);
    let disk_x = simd.mul_f32s(along, simd.select_f32s(around_x, cos, sin));
    let disk_y = simd.mul_f32s(along, simd.select_f32s(around_x, sin, cos));
    let (disk_x, disk_y) = (simd.select_f32s(centre, zero, disk_x), simd.select_f32s(centre, zero, disk_y));
    let length_squared = simd.add_f32s(simd.mul_f32s(disk_x, disk_x), simd.mul_f32s(disk_y, disk_y));
    // `max` keeps its second operand where the first is NaN, as f32::max does.
    let z = simd.sqrt_f32s(simd.max_f32s(simd.sub_f32s(one, length_squared), zero));
    V3 { x: disk_x, y: disk_y, z }
}

/// `sin_cos_eighth_turn`, lane by lane, with its polynomials' constants and order.
#[inline(always)]
fn sin_cos_eighth_turn_lanes<S: Simd>(simd: S, t: S::f32s) -> (S::f32s, S::f32s) {
    let t2 = simd.mul_f32s(t, t);
    let sin =
        simd.mul_f32s(t, horner(simd, t2, [1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0]));
    let cos = horner(simd, t2, [1.0, -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40_320.0]);
    (sin, cos)
}

/// c0 + x (c1 + x (c2 + x (c3 + x c4))), innermost first as the scalar polynomials nest.
#[inline(always)]
fn horner<S: Simd>(simd: S, x: S::f32s, coefficients: [f32; 5]) -> S::f32s {
    let mut value = simd.splat_f32s(coefficients[4]);
    for index in (0..4).rev() {
        value = simd.add_f32s(simd.splat_f32s(coefficients[index]), simd.mul_f32s(x, value));
    }
    value
}

/// Uniform barycentric coordinates (b1, b2) on a triangle: x = (1 − b1 − b2)·p0 + b1·p1 + b2·p2.
#[inline(always)]
pub fn uniform_triangle(u: Vec2) -> Vec2 {
    let root = u.x.sqrt();
    Vec2::new(1.0 - root, u.y * root)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float_error::ONE_BELOW;
    use crate::simd::Isa;

    /// Draws `cosine_hemisphere_lanes` over a list of values under one level.
    struct Lanes<'a>(&'a [Vec2]);

    impl pulp::WithSimd for Lanes<'_> {
        type Output = Vec<Vec3>;

        #[inline(always)]
        fn with_simd<S: Simd>(self, simd: S) -> Vec<Vec3> {
            let mut directions = Vec::new();
            for chunk in self.0.chunks(S::F32_LANES) {
                let mut lanes = [[0.0f32; 16]; 2];
                for (lane, u) in chunk.iter().enumerate() {
                    (lanes[0][lane], lanes[1][lane]) = (u.x, u.y);
                }
                let load = |values: &[f32; 16]| S::as_simd_f32s(&values[..S::F32_LANES]).0[0];
                let drawn = cosine_hemisphere_lanes(simd, load(&lanes[0]), load(&lanes[1]));
                let mut out = [[0.0f32; 16]; 3];
                for (axis, values) in [drawn.x, drawn.y, drawn.z].into_iter().enumerate() {
                    S::as_mut_simd_f32s(&mut out[axis][..S::F32_LANES]).0[0] = values;
                }
                directions
                    .extend((0..chunk.len()).map(|lane| Vec3::new(out[0][lane], out[1][lane], out[2][lane])));
            }
            directions
        }
    }

    #[test]
    fn the_vector_cosine_warp_gives_the_scalar_bits_at_every_level() {
        // A 67 × 67 grid with both edges, the centre (0.5, 0.5) and the wedges' diagonals.
        let steps = 66;
        let grid: Vec<Vec2> = (0..=steps)
            .flat_map(|i| {
                (0..=steps).map(move |j| Vec2::new(i as f32 / steps as f32, j as f32 / steps as f32))
            })
            .map(|u| u.min(Vec2::splat(ONE_BELOW)))
            .collect();
        let expected: Vec<[u32; 3]> =
            grid.iter().map(|&u| cosine_hemisphere(u).direction.to_array().map(f32::to_bits)).collect();
        assert!(grid.contains(&Vec2::splat(0.5)), "the centre is drawn");
        for level in Isa::available() {
            let drawn: Vec<[u32; 3]> =
                level.run(Lanes(&grid)).iter().map(|d| d.to_array().map(f32::to_bits)).collect();
            assert_eq!(drawn, expected, "{level}");
        }
    }
}
