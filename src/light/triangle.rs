//! An emissive triangle, radiating from its front (counter-clockwise) side, sampled by area
//! or by solid angle (spherical triangle sampling, Arvo 1995).

use glam::{DVec3, Vec2, Vec3};
use std::f64::consts::PI;

use super::light_bounds::LightBounds;
use super::light_sample::{LightSample, TriangleSampling};
use crate::math::color::{luminance, Rgb};
use crate::sampling::warp;

/// Below this solid angle (sr) Arvo's construction loses precision and area sampling is used.
const MIN_SOLID_ANGLE: f64 = 1e-6;

#[derive(Debug, Clone, PartialEq)]
pub struct TriangleLight {
    vertices: [Vec3; 3],
    normal: Vec3,
    area: f32,
    /// Bound on the rounding error of a point interpolated from the vertices.
    point_error: f32,
    pub radiance: Rgb,
}

impl TriangleLight {
    /// `None` for a triangle of zero area.
    pub fn new(vertices: [Vec3; 3], radiance: Rgb) -> Option<Self> {
        let cross = (vertices[1] - vertices[0]).cross(vertices[2] - vertices[0]);
        // Scaled first: the squares in |cross| overflow for edges past about 4e9.
        let scale = cross.abs().max_element();
        let scaled = cross / scale;
        let area = 0.5 * scale * scaled.length();
        let magnitude = vertices.iter().map(|v| v.abs().max_element()).fold(0.0, f32::max);
        (area > 0.0 && area.is_finite()).then(|| TriangleLight {
            vertices,
            normal: scaled.normalize(),
            area,
            point_error: crate::math::float_error::gamma(7) * magnitude,
            radiance,
        })
    }

    /// Le toward −`direction`: only a ray arriving at the front side sees the emission.
    #[inline(always)]
    pub fn radiance(&self, direction: Vec3) -> Rgb {
        if direction.dot(self.normal) < 0.0 {
            self.radiance
        } else {
            Rgb::ZERO
        }
    }

    pub fn point_error(&self) -> f32 {
        self.point_error
    }

    pub fn power(&self) -> f32 {
        std::f32::consts::PI * self.area * luminance(self.radiance)
    }

    /// One-sided: every normal is the triangle's, and light leaves within 90° of it.
    pub fn light_bounds(&self) -> LightBounds {
        let [a, b, c] = self.vertices;
        LightBounds {
            min: a.min(b).min(c),
            max: a.max(b).max(c),
            axis: self.normal,
            cos_theta_o: 1.0,
            cos_theta_e: 0.0,
            power: self.power(),
        }
    }

    #[inline(always)]
    fn faces(&self, reference: Vec3) -> bool {
        (reference - self.vertices[0]).dot(self.normal) > 0.0
    }

    /// The spherical triangle seen from `reference`, when solid-angle sampling applies to it.
    #[inline(always)]
    fn spherical(&self, reference: Vec3, mode: TriangleSampling) -> Option<SphericalTriangle> {
        if mode == TriangleSampling::Area {
            return None;
        }
        let corner = |v: Vec3| (v - reference).as_dvec3().normalize();
        let spherical = SphericalTriangle::new(self.vertices.map(corner));
        (spherical.solid_angle > MIN_SOLID_ANGLE).then_some(spherical)
    }

    #[inline(always)]
    pub fn sample(&self, reference: Vec3, u: Vec2, mode: TriangleSampling) -> Option<LightSample> {
        if !self.faces(reference) {
            return None;
        }
        match self.spherical(reference, mode) {
            Some(spherical) => self.sample_solid_angle(reference, &spherical, u),
            None => self.sample_area(reference, u),
        }
    }

    #[inline(always)]
    fn sample_area(&self, reference: Vec3, u: Vec2) -> Option<LightSample> {
        let b = warp::uniform_triangle(u);
        let [p0, p1, p2] = self.vertices;
        let point = (1.0 - b.x - b.y) * p0 + b.x * p1 + b.y * p2;
        let offset = point - reference;
        let distance2 = offset.length_squared();
        let distance = distance2.sqrt();
        let direction = offset / distance;
        let cos_light = -direction.dot(self.normal);
        if cos_light <= 0.0 || distance2 <= 0.0 {
            return None;
        }
        Some(LightSample {
            direction,
            distance,
            radiance: self.radiance,
            pdf_solid_angle: distance2 / (self.area * cos_light),
            is_delta: false,
            point_error: self.point_error,
        })
    }

    #[inline(always)]
    fn sample_solid_angle(
        &self,
        reference: Vec3,
        spherical: &SphericalTriangle,
        u: Vec2,
    ) -> Option<LightSample> {
        let direction = spherical.sample(u).as_vec3();
        let along_normal = direction.dot(self.normal);
        let distance = (self.vertices[0] - reference).dot(self.normal) / along_normal;
        if !(distance > 0.0 && distance.is_finite()) {
            return None;
        }
        Some(LightSample {
            direction,
            distance,
            radiance: self.radiance,
            pdf_solid_angle: (1.0 / spherical.solid_angle) as f32,
            is_delta: false,
            point_error: self.point_error,
        })
    }

    /// Density of `direction` from `reference`, which reaches the triangle at `point`.
    #[inline(always)]
    pub fn pdf_solid_angle(
        &self,
        reference: Vec3,
        direction: Vec3,
        point: Vec3,
        mode: TriangleSampling,
    ) -> f32 {
        if !self.faces(reference) {
            return 0.0;
        }
        if let Some(spherical) = self.spherical(reference, mode) {
            return (1.0 / spherical.solid_angle) as f32;
        }
        let cos_light = -direction.dot(self.normal);
        if cos_light <= 0.0 {
            return 0.0;
        }
        (point - reference).length_squared() / (self.area * cos_light)
    }
}

/// A triangle on the unit sphere, in double precision.
struct SphericalTriangle {
    corners: [DVec3; 3],
    /// Interior angle at each corner.
    angles: [f64; 3],
    solid_angle: f64,
}

impl SphericalTriangle {
    #[inline(always)]
    fn new(corners: [DVec3; 3]) -> Self {
        let [a, b, c] = corners;
        let angle = |at: DVec3, p: DVec3, q: DVec3| {
            let (n_p, n_q) = (at.cross(p).normalize(), at.cross(q).normalize());
            n_p.dot(n_q).clamp(-1.0, 1.0).acos()
        };
        let angles = [angle(a, b, c), angle(b, c, a), angle(c, a, b)];
        let solid_angle = angles.iter().sum::<f64>() - PI;
        SphericalTriangle {
            corners,
            angles,
            solid_angle: if solid_angle.is_finite() { solid_angle } else { 0.0 },
        }
    }

    /// Arvo's construction: choose the sub-triangle of area u.x·Ω, then a point on its far edge.
    #[inline(always)]
    fn sample(&self, u: Vec2) -> DVec3 {
        let [a, b, c] = self.corners;
        let alpha = self.angles[0];
        let sub_area = u.x as f64 * self.solid_angle;
        let (s, t) = (sub_area - alpha).sin_cos();
        let cos_c = a.dot(b);
        let uu = t - alpha.cos();
        let vv = s + alpha.sin() * cos_c;
        let q = (((vv * t - uu * s) * alpha.cos() - vv) / ((vv * s + uu * t) * alpha.sin())).clamp(-1.0, 1.0);
        let c_hat = q * a + (1.0 - q * q).sqrt() * orthogonal_part(c, a);
        let z = 1.0 - u.y as f64 * (1.0 - c_hat.dot(b));
        z * b + (1.0 - z * z).max(0.0).sqrt() * orthogonal_part(c_hat, b)
    }
}

/// The unit direction of the part of `v` orthogonal to the unit vector `axis`.
fn orthogonal_part(v: DVec3, axis: DVec3) -> DVec3 {
    (v - v.dot(axis) * axis).normalize_or_zero()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_at_the_scene_limits_keeps_its_area_and_normal() {
        // Edges of 2e12: the cross product's squared length is past f32's range.
        let vertices = [Vec3::new(-1e12, 5.0, 0.0), Vec3::new(1e12, 5.0, 0.0), Vec3::new(0.0, 5.0, 1e12)];
        let light = TriangleLight::new(vertices, Vec3::ONE).expect("a representable area");
        assert!((light.area / 1e24 - 1.0).abs() < 1e-6, "area {}", light.area);
        assert!((light.normal - Vec3::NEG_Y).length() < 1e-6, "normal {}", light.normal);
        let tiny = [Vec3::ZERO, Vec3::new(1e-30, 0.0, 0.0), Vec3::new(0.0, 0.0, 1e-30)];
        assert!(TriangleLight::new(tiny, Vec3::ONE).is_none(), "an area below f32's range");
    }
}
