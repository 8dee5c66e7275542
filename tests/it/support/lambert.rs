//! Lambert's formula for the irradiance from a uniformly emitting polygon.

use glam::DVec3;

/// Irradiance at `x` with unit normal `n` from a polygon of radiance 1 seen entirely above `x`.
pub fn polygon_irradiance(x: DVec3, n: DVec3, polygon: &[DVec3]) -> f64 {
    let mut sum = 0.0;
    for i in 0..polygon.len() {
        let a = (polygon[i] - x).normalize();
        let b = (polygon[(i + 1) % polygon.len()] - x).normalize();
        sum += a.dot(b).clamp(-1.0, 1.0).acos() * n.dot(a.cross(b).normalize());
    }
    (sum / 2.0).abs()
}
