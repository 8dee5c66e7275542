//! Warps from the unit square to directions, in a local frame whose z axis is the normal.

use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, FRAC_PI_4};

use crate::math::trig::sin_cos_eighth_turn;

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

/// Uniform barycentric coordinates (b1, b2) on a triangle: x = (1 − b1 − b2)·p0 + b1·p1 + b2·p2.
#[inline(always)]
pub fn uniform_triangle(u: Vec2) -> Vec2 {
    let root = u.x.sqrt();
    Vec2::new(1.0 - root, u.y * root)
}
