//! What a light BVH node knows of the emitters below it, as the build combines it: where they
//! are (a box), which way they emit (a cone of normals, axis and spread θo, widened by the
//! emission spread θe) and their power.

use std::f32::consts::PI;

use glam::{Quat, Vec3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightBounds {
    pub min: Vec3,
    pub max: Vec3,
    /// Unit axis of the cone of emitting normals.
    pub axis: Vec3,
    /// cos θo: every normal is within θo of the axis (−1: any direction).
    pub cos_theta_o: f32,
    /// cos θe: light leaves within θe of a normal (0 for one-sided emitters).
    pub cos_theta_e: f32,
    pub power: f32,
}

impl LightBounds {
    pub fn centroid(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// Bounds of both: the box around both boxes, the cone around both cones, the power summed.
    pub fn union(&self, other: &LightBounds) -> LightBounds {
        let (axis, cos_theta_o) = cone_union(self.axis, self.cos_theta_o, other.axis, other.cos_theta_o);
        LightBounds {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
            axis,
            cos_theta_o,
            cos_theta_e: self.cos_theta_e.min(other.cos_theta_e),
            power: self.power + other.power,
        }
    }

    /// These bounds grown by another's box, power and emission spread; the cone is left as is.
    pub fn with_box_and_power_of(&self, other: &LightBounds) -> LightBounds {
        LightBounds {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
            cos_theta_e: self.cos_theta_e.min(other.cos_theta_e),
            power: self.power + other.power,
            ..*self
        }
    }

    /// The cost of a node in the build: power × the solid angle its emission cone covers ×
    /// the surface area of its box (the orientation-aware surface area heuristic).
    pub fn cost(&self) -> f32 {
        let theta_o = self.cos_theta_o.clamp(-1.0, 1.0).acos();
        let theta_e = self.cos_theta_e.clamp(-1.0, 1.0).acos();
        let theta_w = (theta_o + theta_e).min(PI);
        let sin_o = theta_o.sin();
        let solid_angle = 2.0 * PI * (1.0 - theta_o.cos())
            + PI / 2.0
                * (2.0 * theta_w * sin_o - (theta_o - 2.0 * theta_w).cos() - 2.0 * theta_o * sin_o
                    + theta_o.cos());
        let extent = (self.max - self.min).max(Vec3::ZERO);
        let area = 2.0 * (extent.x * extent.y + extent.y * extent.z + extent.z * extent.x);
        self.power * solid_angle * area.max(f32::MIN_POSITIVE)
    }
}

/// Bounds around many emitters at once, without the angle functions of pairwise unions: the
/// cone's axis is the mean of the emitters' axes, and its spread the widest of their cones
/// seen from that axis (cos(θd + θo) by the sum formula). Slightly wider than the narrowest
/// cone, and still around every normal.
pub fn bounds_of<'a>(all: impl Iterator<Item = &'a LightBounds> + Clone) -> Option<LightBounds> {
    let mut axes = Vec3::ZERO;
    let mut first: Option<LightBounds> = None;
    for b in all.clone() {
        axes += b.axis;
        first = Some(first.map_or(*b, |f| f.with_box_and_power_of(b)));
    }
    let mut bounds = first?;
    bounds.axis = axes.normalize_or_zero();
    bounds.cos_theta_o = match bounds.axis == Vec3::ZERO {
        true => -1.0,
        false => all.map(|b| spread_from(bounds.axis, b)).fold(1.0, f32::min),
    };
    Some(bounds)
}

/// cos of the angle from `axis` within which every normal of `b` lies.
pub fn spread_from(axis: Vec3, b: &LightBounds) -> f32 {
    if b.cos_theta_o <= -1.0 {
        return -1.0;
    }
    let cos_d = axis.dot(b.axis).clamp(-1.0, 1.0);
    let sin_d = (1.0 - cos_d * cos_d).max(0.0).sqrt();
    let sin_o = (1.0 - b.cos_theta_o * b.cos_theta_o).max(0.0).sqrt();
    // θd + θo beyond π covers every direction.
    let beyond = cos_d < -b.cos_theta_o;
    if beyond {
        -1.0
    } else {
        (cos_d * b.cos_theta_o - sin_d * sin_o).max(-1.0)
    }
}

/// The narrowest cone (axis, cos of its half-angle) around two cones.
fn cone_union(axis_a: Vec3, cos_a: f32, axis_b: Vec3, cos_b: f32) -> (Vec3, f32) {
    let theta_a = cos_a.clamp(-1.0, 1.0).acos();
    let theta_b = cos_b.clamp(-1.0, 1.0).acos();
    let theta_d = axis_a.dot(axis_b).clamp(-1.0, 1.0).acos();
    if (theta_d + theta_b).min(PI) <= theta_a {
        return (axis_a, cos_a);
    }
    if (theta_d + theta_a).min(PI) <= theta_b {
        return (axis_b, cos_b);
    }
    let theta_o = 0.5 * (theta_a + theta_d + theta_b);
    let rotation_axis = axis_a.cross(axis_b);
    if theta_o >= PI || rotation_axis.length_squared() < 1e-12 {
        return (axis_a, -1.0);
    }
    let axis = Quat::from_axis_angle(rotation_axis.normalize(), theta_o - theta_a) * axis_a;
    (axis.normalize(), theta_o.cos())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Numbers in [0, 1) from a linear congruential generator, for test inputs.
    fn numbers(seed: u32) -> impl FnMut() -> f32 {
        let mut state = seed;
        move || {
            state = state.wrapping_mul(1664525).wrapping_add(1013904223);
            state as f32 / u32::MAX as f32
        }
    }

    fn cone(axis: Vec3, cos: f32) -> LightBounds {
        LightBounds { min: Vec3::ZERO, max: Vec3::ONE, axis, cos_theta_o: cos, cos_theta_e: 0.0, power: 1.0 }
    }

    #[test]
    fn the_union_of_cones_holds_both() {
        let mut next = numbers(12345);
        for _ in 0..2000 {
            let mut direction = || Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize();
            let (a, b) = (direction(), direction());
            let (cos_a, cos_b) = (next() * 2.0 - 1.0, next() * 2.0 - 1.0);
            let union = cone(a, cos_a).union(&cone(b, cos_b));
            for (axis, cos) in [(a, cos_a), (b, cos_b)] {
                let theta = union.axis.dot(axis).clamp(-1.0, 1.0).acos() + cos.acos();
                assert!(
                    theta <= union.cos_theta_o.acos() + 1e-3 || union.cos_theta_o <= -1.0,
                    "{a} {cos_a} {b} {cos_b}"
                );
            }
        }
    }

    #[test]
    fn bounds_of_many_hold_every_cone() {
        let mut next = numbers(777);
        for group in 0..300 {
            let members: Vec<LightBounds> = (0..1 + group % 9)
                .map(|_| {
                    let axis = Vec3::new(next() - 0.5, next() - 0.5 + 0.4, next() - 0.5).normalize();
                    cone(axis, if next() < 0.2 { -1.0 } else { 1.0 - next() * next() })
                })
                .collect();
            let all = bounds_of(members.iter()).unwrap();
            for member in &members {
                let theta = all.axis.dot(member.axis).clamp(-1.0, 1.0).acos() + member.cos_theta_o.acos();
                let holds = all.cos_theta_o <= -1.0 || theta <= all.cos_theta_o.acos() + 1e-3;
                assert!(holds, "group {group}: {member:?} outside {all:?}");
            }
            assert!((all.power - members.len() as f32).abs() < 1e-4);
        }
    }
}

/// An emitter's index and bounds, as the build takes them.
#[derive(Debug, Clone, Copy)]
pub struct BoundedLight {
    pub emitter: usize,
    pub bounds: LightBounds,
}
