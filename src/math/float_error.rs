//! Ray origins kept off surfaces by the rounding error of each hit point itself (pbrt-v4's
//! error bounds, Pharr et al. 2023, §6.8): a far-away object does not move a nearby one's rays.

use glam::Vec3;

/// The largest f32 below 1.
pub const ONE_BELOW: f32 = 1.0 - f32::EPSILON / 2.0;

/// γ(n) = n ε / (1 − n ε), the bound on n rounded f32 operations (ε = half an ulp of 1).
pub fn gamma(n: u32) -> f32 {
    let n_epsilon = n as f32 * f32::EPSILON * 0.5;
    n_epsilon / (1.0 - n_epsilon)
}

/// The error bound of a point interpolated from triangle vertices by barycentrics, the same on
/// every axis and widened by how far Embree's own test of that triangle can misplace its plane:
/// - it rounds relative to the largest coordinates, so a plane turned nearly but not exactly
///   onto an axis (a mesh rotated by 90° in f32, its other coordinate ~1e-8) needs more than
///   that coordinate's own rounding;
/// - its normal, a cross product of two edges, tilts by up to ~u / sin of the triangle's
///   smallest angle ≤ u L² / 2A (L the longest edge, A the area), and the plane moves by that
///   tilt over a lever of up to L: slivers (a disk's fan, a scan's) would shadow themselves.
///   Capped at 10⁻³ L, where a sliver is all but a line. One square root, no branch: per hit.
#[inline(always)]
pub fn triangle_point_error(vertices: [Vec3; 3], barycentrics: [f32; 3]) -> Vec3 {
    let sum: Vec3 = vertices.iter().zip(barycentrics).map(|(p, b)| (b * *p).abs()).sum();
    let [p0, p1, p2] = vertices;
    let (edge_a, edge_b) = (p1 - p0, p2 - p0);
    let longest_squared =
        edge_a.length_squared().max(edge_b.length_squared()).max((p2 - p1).length_squared());
    let twice_area_squared = edge_a.cross(edge_b).length_squared();
    // (u L³ / 2A)², capped at (10⁻³ L)²; a zero area takes the cap.
    let tilt_squared = (TILT_ROUNDING * TILT_ROUNDING * longest_squared.powi(3) / twice_area_squared)
        .min(1e-6 * longest_squared);
    Vec3::splat(gamma(7) * sum.max_element() + tilt_squared.sqrt())
}

/// One rounding (the unit roundoff) of Embree's normal, in units of its length / sin of the
/// smallest angle; an eighth of it already keeps the test fans unshadowed.
pub const TILT_ROUNDING: f32 = f32::EPSILON / 2.0;

/// The error bound of a point projected onto a sphere.
pub fn sphere_point_error(point: Vec3) -> Vec3 {
    gamma(5) * point.abs()
}

/// `point` moved along ±`normal` (toward `direction`) past its error bound, then rounded
/// away from the surface, so that a ray from it cannot hit the surface it left. Branch-free:
/// which side a hit leaves from is a coin toss to the branch predictor.
#[inline(always)]
pub fn offset_origin(point: Vec3, error: Vec3, normal: Vec3, direction: Vec3) -> Vec3 {
    let distance = normal.abs().dot(error);
    let side = if normal.dot(direction) < 0.0 { -1.0 } else { 1.0 };
    let offset = (side * distance) * normal;
    let moved = point + offset;
    Vec3::new(
        one_ulp_toward(moved.x, offset.x),
        one_ulp_toward(moved.y, offset.y),
        one_ulp_toward(moved.z, offset.z),
    )
}

/// The finite `value` one ulp up where `sign` is positive, down where it is negative, as is
/// where it is zero: `next_up` / `next_down` on the floats' ordered integer keys.
#[inline(always)]
fn one_ulp_toward(value: f32, sign: f32) -> f32 {
    let step = (sign > 0.0) as i32 - (sign < 0.0) as i32;
    let stepped = f32::from_bits(ordered_key(ordered_key(value.to_bits() as i32) + step) as u32);
    if step == 0 {
        value
    } else {
        stepped
    }
}

/// Maps f32 bit patterns (as i32) to integers in the floats' order, ±0 to 0; its own inverse.
#[inline(always)]
fn ordered_key(bits: i32) -> i32 {
    if bits < 0 {
        i32::MIN.wrapping_sub(bits)
    } else {
        bits
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbours_and_offsets_leave_the_surface_by_the_error_bound() {
        let point = Vec3::new(1e6, 0.0, 0.0);
        let error = Vec3::new(1.0, 0.0, 0.0);
        let off = offset_origin(point, error, Vec3::X, -Vec3::X);
        assert!(off.x < 1e6 - 1.0 + 0.1, "{off}");
        assert_eq!((off.y, off.z), (0.0, 0.0));
    }

    #[test]
    fn one_ulp_toward_is_next_up_and_next_down() {
        let mut rng = crate::sampling::Rng::new(7, 0);
        let specials = [0.0, -0.0, f32::MIN_POSITIVE, -f32::MIN_POSITIVE, 1e-45, -1e-45, f32::MAX, -f32::MAX];
        let randoms = (0..100_000).map(|_| f32::from_bits(rng.next_u32())).filter(|v| v.is_finite());
        for value in specials.into_iter().chain(randoms) {
            assert_eq!(one_ulp_toward(value, 0.5), value.next_up(), "up from {value:e}");
            assert_eq!(one_ulp_toward(value, -2.0), value.next_down(), "down from {value:e}");
            assert_eq!(one_ulp_toward(value, 0.0).to_bits(), value.to_bits(), "still at {value:e}");
        }
    }
}
