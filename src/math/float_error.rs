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

/// The error bound of a point interpolated from triangle vertices by barycentrics.
pub fn triangle_point_error(vertices: [Vec3; 3], barycentrics: [f32; 3]) -> Vec3 {
    let sum: Vec3 = vertices.iter().zip(barycentrics).map(|(p, b)| (b * *p).abs()).sum();
    gamma(7) * sum
}

/// The error bound of a point projected onto a sphere.
pub fn sphere_point_error(point: Vec3) -> Vec3 {
    gamma(5) * point.abs()
}

/// `point` moved along ±`normal` (toward `direction`) past its error bound, then rounded
/// away from the surface, so that a ray from it cannot hit the surface it left.
#[inline(always)]
pub fn offset_origin(point: Vec3, error: Vec3, normal: Vec3, direction: Vec3) -> Vec3 {
    let distance = normal.abs().dot(error);
    let offset = if normal.dot(direction) < 0.0 { -distance * normal } else { distance * normal };
    let moved = point + offset;
    let round = |p: f32, o: f32| match o.partial_cmp(&0.0) {
        Some(std::cmp::Ordering::Greater) => p.next_up(),
        Some(std::cmp::Ordering::Less) => p.next_down(),
        _ => p,
    };
    Vec3::new(round(moved.x, offset.x), round(moved.y, offset.y), round(moved.z, offset.z))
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
}
