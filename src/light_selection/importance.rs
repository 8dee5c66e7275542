//! The bounds of a light BVH node's four children side by side (lane k: child k), and from
//! them an upper bound on the light each child's emitters send to a receiver, four at once:
//! power over squared distance, times bounds of the emission cosine and of the receiver's
//! cosine (after Conty Estevez & Kulla 2018), and zero where every emitter faces away from
//! the receiver or lies below its surface.

use glam::{BVec4A, Vec3, Vec4};

use crate::light::LightBounds;
use crate::light::Receiver;

/// Children per node of the light BVH.
pub const WIDTH: usize = 4;

/// An f32 cos θo of 1 leaves θo up to 3.5e-4: the normals' slack covers that and more.
const SLACK_ROUNDING: f32 = 1e-3;

/// Three coordinates of four vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lanes3 {
    x: Vec4,
    y: Vec4,
    z: Vec4,
}

impl Lanes3 {
    fn dot(&self, v: Vec3) -> Vec4 {
        self.x * v.x + self.y * v.y + self.z * v.z
    }

    fn dot_lanes(&self, other: &Lanes3) -> Vec4 {
        self.x * other.x + self.y * other.y + self.z * other.z
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChildBounds {
    /// The centre and radius of the sphere around each box.
    center: Lanes3,
    radius: Vec4,
    axis: Lanes3,
    cos_theta_o: Vec4,
    sin_theta_o: Vec4,
    cos_theta_e: Vec4,
    /// Zero in lanes without a child.
    pub power: Vec4,
    /// The lowest of axis · x over the box: one-sided emitters whose normals are the axis send
    /// nothing to a point below this plane.
    lowest_along_axis: Vec4,
    /// At least |n − axis| for any normal n of the cone: 2 sin(θo / 2) and a margin for the
    /// rounding of cos θo near 1; infinite where emission is not bounded to the front.
    normal_slack: Vec4,
}

/// One child's lane values, before they are laid side by side.
struct Lane {
    center: Vec3,
    radius: f32,
    axis: Vec3,
    cos_theta_o: f32,
    sin_theta_o: f32,
    cos_theta_e: f32,
    power: f32,
    lowest_along_axis: f32,
    normal_slack: f32,
}

impl Lane {
    fn new(bounds: &LightBounds) -> Lane {
        let center = bounds.centroid();
        let half_extent = 0.5 * (bounds.max - bounds.min).max(Vec3::ZERO);
        let one_sided = bounds.cos_theta_e >= 0.0 && bounds.cos_theta_o > 0.0;
        Lane {
            center,
            radius: half_extent.length(),
            axis: bounds.axis,
            cos_theta_o: bounds.cos_theta_o,
            sin_theta_o: (1.0 - bounds.cos_theta_o * bounds.cos_theta_o).max(0.0).sqrt(),
            cos_theta_e: bounds.cos_theta_e,
            power: bounds.power,
            lowest_along_axis: bounds.axis.dot(center) - bounds.axis.abs().dot(half_extent),
            normal_slack: match one_sided {
                true => (2.0 * (1.0 - bounds.cos_theta_o)).max(0.0).sqrt() + SLACK_ROUNDING,
                false => f32::INFINITY,
            },
        }
    }

    /// A lane without a child: no power, so no importance.
    fn empty() -> Lane {
        Lane {
            center: Vec3::ZERO,
            radius: 1.0,
            axis: Vec3::Z,
            cos_theta_o: -1.0,
            sin_theta_o: 0.0,
            cos_theta_e: 0.0,
            power: 0.0,
            lowest_along_axis: 0.0,
            normal_slack: f32::INFINITY,
        }
    }
}

impl ChildBounds {
    /// At most `WIDTH` children; the lanes after them are empty.
    pub fn new(children: &[LightBounds]) -> Self {
        assert!(children.len() <= WIDTH, "a light BVH node has at most {WIDTH} children");
        let lanes: [Lane; WIDTH] = std::array::from_fn(|k| children.get(k).map_or(Lane::empty(), Lane::new));
        let scalar = |f: fn(&Lane) -> f32| Vec4::from_array(std::array::from_fn(|k| f(&lanes[k])));
        let vector = |f: fn(&Lane) -> Vec3| Lanes3 {
            x: Vec4::from_array(std::array::from_fn(|k| f(&lanes[k]).x)),
            y: Vec4::from_array(std::array::from_fn(|k| f(&lanes[k]).y)),
            z: Vec4::from_array(std::array::from_fn(|k| f(&lanes[k]).z)),
        };
        ChildBounds {
            center: vector(|l| l.center),
            radius: scalar(|l| l.radius),
            axis: vector(|l| l.axis),
            cos_theta_o: scalar(|l| l.cos_theta_o),
            sin_theta_o: scalar(|l| l.sin_theta_o),
            cos_theta_e: scalar(|l| l.cos_theta_e),
            power: scalar(|l| l.power),
            lowest_along_axis: scalar(|l| l.lowest_along_axis),
            normal_slack: scalar(|l| l.normal_slack),
        }
    }

    /// Bounds the light arriving at the receiver from each child. The receiver's normal faces
    /// the side it reflects toward (zero: no surface, light from every side counts).
    #[inline(always)]
    pub fn importances(&self, receiver: Receiver) -> Vec4 {
        let p = receiver.point;
        let offset = Lanes3 {
            x: Vec4::splat(p.x) - self.center.x,
            y: Vec4::splat(p.y) - self.center.y,
            z: Vec4::splat(p.z) - self.center.z,
        };
        let distance_squared = offset.x * offset.x + offset.y * offset.y + offset.z * offset.z;
        let distance = distance_squared.sqrt();
        // n · (p − x) ≤ axis · (p − x) + |n − axis| |p − x|, and |p − x| ≤ distance + radius.
        let above_lowest = self.axis.dot(p) - self.lowest_along_axis;
        let in_front = (above_lowest + self.normal_slack * (distance + self.radius)).cmpgt(Vec4::ZERO);
        let inside = distance.cmple(self.radius);
        // Cosines toward the point from dot products with the offset, off the square root's path.
        let inverse_distance = distance.recip();
        let cos_w = (self.axis.dot_lanes(&offset) * inverse_distance).clamp(Vec4::NEG_ONE, Vec4::ONE);
        let sin_w = complement(cos_w);
        // The cone of directions from the receiver to each sphere: its half-angle θb.
        let sin_b = self.radius * inverse_distance;
        let cos_b = complement(sin_b);
        // The smallest angle between the emission cone and any direction toward the point.
        let cos_x = cos_sub_clamped(sin_w, cos_w, self.sin_theta_o, self.cos_theta_o);
        let sin_x = sin_sub_clamped(sin_w, cos_w, self.sin_theta_o, self.cos_theta_o);
        let cos_p = cos_sub_clamped(sin_x, cos_x, sin_b, cos_b);
        let mut reaches = cos_p.cmpgt(self.cos_theta_e);
        let mut importance = self.power * cos_p * (inverse_distance * inverse_distance);
        if receiver.normal != Vec3::ZERO {
            let cos_i = (-offset.dot(receiver.normal) * inverse_distance).clamp(Vec4::NEG_ONE, Vec4::ONE);
            let cos_receiver = cos_sub_clamped(complement(cos_i), cos_i, sin_b, cos_b);
            reaches &= cos_receiver.cmpgt(Vec4::ZERO);
            importance *= cos_receiver;
        }
        let importance = Vec4::select(inside, self.power / (self.radius * self.radius), importance);
        let counts = in_front & (inside | reaches) & self.power.cmpgt(Vec4::ZERO);
        Vec4::select(counts, importance, Vec4::ZERO)
    }
}

/// √(1 − v²): sin θ from cos θ for θ in [0, π], or cos θ from sin θ for θ in [0, π/2].
fn complement(v: Vec4) -> Vec4 {
    (Vec4::ONE - v * v).max(Vec4::ZERO).sqrt()
}

/// cos(max(0, a − b)) from the sines and cosines of a and b.
fn cos_sub_clamped(sin_a: Vec4, cos_a: Vec4, sin_b: Vec4, cos_b: Vec4) -> Vec4 {
    let within: BVec4A = cos_a.cmpgt(cos_b);
    Vec4::select(within, Vec4::ONE, cos_a * cos_b + sin_a * sin_b)
}

/// sin(max(0, a − b)) from the sines and cosines of a and b.
fn sin_sub_clamped(sin_a: Vec4, cos_a: Vec4, sin_b: Vec4, cos_b: Vec4) -> Vec4 {
    let within: BVec4A = cos_a.cmpgt(cos_b);
    Vec4::select(within, Vec4::ZERO, sin_a * cos_b - cos_a * sin_b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn window() -> LightBounds {
        LightBounds {
            min: Vec3::new(-0.1, 1.0, -0.1),
            max: Vec3::new(0.1, 1.0, 0.1),
            axis: Vec3::NEG_Y,
            cos_theta_o: 1.0,
            cos_theta_e: 0.0,
            power: 1.0,
        }
    }

    /// The window's importance from a point, in a lane of its own.
    fn seen_from(point: Vec3, normal: Vec3) -> f32 {
        let importances = ChildBounds::new(&[window()]).importances(Receiver { point, normal });
        assert_eq!([importances.y, importances.z, importances.w], [0.0; 3], "empty lanes");
        importances.x
    }

    #[test]
    fn a_light_facing_away_has_no_importance_and_one_facing_has_some() {
        let below = seen_from(Vec3::ZERO, Vec3::Y);
        assert!(below > 0.0);
        assert_eq!(seen_from(Vec3::new(0.0, 2.0, 0.0), Vec3::NEG_Y), 0.0, "behind a one-sided light");
        assert!(seen_from(Vec3::new(0.0, -9.0, 0.0), Vec3::Y) < below / 50.0, "falls with distance squared");
    }

    #[test]
    fn a_point_just_behind_a_plane_of_lights_has_no_importance() {
        // Beside the light and a hair behind its plane: the bounding sphere alone cannot tell.
        assert_eq!(seen_from(Vec3::new(0.05, 1.001, 0.0), Vec3::ZERO), 0.0);
        assert!(seen_from(Vec3::new(0.05, 0.999, 0.0), Vec3::ZERO) > 0.0);
    }

    #[test]
    fn a_light_below_the_receivers_surface_has_no_importance() {
        assert_eq!(seen_from(Vec3::new(3.0, 0.0, 0.0), Vec3::NEG_Y), 0.0);
        assert!(seen_from(Vec3::new(3.0, 0.0, 0.0), Vec3::Y) > 0.0);
    }

    #[test]
    fn lanes_are_independent() {
        let far = LightBounds { min: Vec3::new(5.0, 1.0, 0.0), max: Vec3::new(5.2, 1.0, 0.2), ..window() };
        let receiver = Receiver { point: Vec3::ZERO, normal: Vec3::Y };
        let both = ChildBounds::new(&[window(), far]).importances(receiver);
        let alone = ChildBounds::new(&[far]).importances(receiver);
        assert_eq!(both.y, alone.x);
        assert!(both.x > both.y && both.y > 0.0);
    }
}
