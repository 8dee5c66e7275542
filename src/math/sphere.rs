//! A sphere by its centre and radius, and where a ray meets it.

use glam::Vec3;

use super::ray::Ray;

/// A sphere light's shape, intersected analytically by the tracer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
}

/// The bound on how far `ray.at(t)` of a hit from `Sphere::intersect` lies from the sphere,
/// in units of `f32::EPSILON × (|origin − centre| + radius)`; checked against f64 in the tests.
#[cfg(any(test, feature = "internals"))]
pub const SURFACE_ERROR_ULPS: f32 = 8.0;

impl Sphere {
    /// The nearest t in `[ray.tnear, ray.tfar]` where the ray meets the sphere (entering it, or
    /// leaving it from inside). The discriminant is r² − |ℓ|², ℓ the centre's offset from the
    /// line, not b² − 4ac, which cancels for small or distant spheres; each root comes from the
    /// larger-magnitude one, so neither cancels.
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray) -> Option<f32> {
        let offset = ray.origin - self.center;
        let a = ray.direction.length_squared();
        let half_b = offset.dot(ray.direction);
        let across = offset - (half_b / a) * ray.direction;
        let across = across.length();
        let discriminant = (self.radius - across) * (self.radius + across);
        // A NaN discriminant gives NaN roots, which no range holds.
        if discriminant < 0.0 {
            return None;
        }
        let distance = offset.length();
        let c = (distance - self.radius) * (distance + self.radius);
        let q = -half_b - (a * discriminant).sqrt().copysign(half_b);
        let (near, far) = match q == 0.0 {
            // A tangent ray through the centre's foot: one root, at the foot itself.
            true => (-half_b / a, -half_b / a),
            false => {
                let (t0, t1) = (c / q, q / a);
                (t0.min(t1), t0.max(t1))
            }
        };
        [near, far].into_iter().find(|&t| t >= ray.tnear && t <= ray.tfar)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f64 roots of |o + t d − c|² = r², for the same f32 inputs.
    fn exact_roots(sphere: &Sphere, ray: &Ray) -> Option<(f64, f64)> {
        let (o, d, c) = (ray.origin.as_dvec3(), ray.direction.as_dvec3(), sphere.center.as_dvec3());
        let r = sphere.radius as f64;
        let f = o - c;
        let (a, half_b) = (d.length_squared(), f.dot(d));
        let discriminant = half_b * half_b - a * (f.length_squared() - r * r);
        (discriminant >= 0.0)
            .then(|| ((-half_b - discriminant.sqrt()) / a, (-half_b + discriminant.sqrt()) / a))
    }

    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f32 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        fn unit(&mut self) -> Vec3 {
            loop {
                let v = Vec3::new(self.next(), self.next(), self.next()) * 2.0 - 1.0;
                if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
                    return v.normalize();
                }
            }
        }
    }

    #[test]
    fn hits_lie_on_the_sphere_within_the_stated_bound_and_agree_with_f64_roots() {
        let mut rng = Lcg(11);
        let (mut hits, mut worst) = (0, 0.0f64);
        for case in 0..200_000 {
            // Radii 1e-3..1e3, centres up to 1e4 away, origins up to 1e4 radii off.
            let radius = 10f32.powf(rng.next() * 6.0 - 3.0);
            let center = rng.unit() * 10f32.powf(rng.next() * 4.0);
            let distance = radius * 10f32.powf(rng.next() * 4.0 - 0.5);
            let origin = center + rng.unit() * distance;
            // Aim near the sphere, so that most rays hit and many graze it.
            let aim = center + rng.unit() * radius * 1.2 - origin;
            let direction = if case % 2 == 0 { aim.normalize() } else { aim };
            let (sphere, ray) = (Sphere { center, radius }, Ray::new(origin, direction));
            let exact = exact_roots(&sphere, &ray);
            let scale = f32::EPSILON as f64 * ((origin - center).length() + radius) as f64;
            let Some(t) = sphere.intersect(&ray) else {
                // A miss: f64 misses too, or the ray grazes within the rounding bound (the
                // line's depth into the sphere is chord² / 8r).
                if let Some((near, far)) = exact {
                    let chord = (far - near) * direction.as_dvec3().length();
                    let depth = chord * chord / (8.0 * radius as f64);
                    assert!(
                        far < 0.0 || depth <= SURFACE_ERROR_ULPS as f64 * scale,
                        "missed {sphere:?} {ray:?}"
                    );
                }
                continue;
            };
            hits += 1;
            let point = origin.as_dvec3() + t as f64 * direction.as_dvec3();
            let off = ((point - center.as_dvec3()).length() - radius as f64).abs();
            worst = worst.max(off / scale);
            assert!(off <= SURFACE_ERROR_ULPS as f64 * scale, "{off} from {sphere:?} along {ray:?}");
            // Along the ray a grazing hit moves by up to √(2r · depth error).
            if let Some((near, far)) = exact {
                let root = if near >= 0.0 { near } else { far };
                let along = (t as f64 - root).abs() * direction.as_dvec3().length();
                let graze = (2.0 * radius as f64 * SURFACE_ERROR_ULPS as f64 * scale).sqrt();
                assert!(along <= graze + SURFACE_ERROR_ULPS as f64 * scale, "t {t} against {root}");
            }
        }
        assert!(hits > 100_000, "{hits} hits: the cases should mostly hit");
        assert!(worst > 0.25, "the bound is not vacuous: the worst case reached {worst} ulps");
    }

    #[test]
    fn a_ray_from_inside_leaves_through_the_far_side_and_ranges_are_respected() {
        let sphere = Sphere { center: Vec3::new(1.0, 2.0, 3.0), radius: 2.0 };
        let inside = Ray::new(Vec3::new(1.0, 2.0, 3.0), Vec3::X);
        assert!((sphere.intersect(&inside).unwrap() - 2.0).abs() < 1e-6);
        let outside = Ray::new(Vec3::new(-4.0, 2.0, 3.0), Vec3::X);
        assert!((sphere.intersect(&outside).unwrap() - 3.0).abs() < 1e-6);
        assert_eq!(sphere.intersect(&Ray::segment(outside.origin, Vec3::X, 0.0, 2.9)), None);
        assert!(
            (sphere.intersect(&Ray::segment(outside.origin, Vec3::X, 3.5, 9.0)).unwrap() - 7.0).abs() < 1e-6
        );
        assert_eq!(sphere.intersect(&Ray::new(outside.origin, -Vec3::X)), None);
        assert_eq!(sphere.intersect(&Ray::new(outside.origin, Vec3::Y)), None);
    }
}
