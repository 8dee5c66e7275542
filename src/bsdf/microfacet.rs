//! Isotropic microfacet normal distributions, GGX (Trowbridge–Reitz) and Beckmann, with
//! Smith's separable masking. GGX samples visible normals (Heitz 2018); Beckmann samples
//! D(m) cos θm (Walter et al. 2007), whose pdf needs no error function.

use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Distribution {
    Ggx,
    Beckmann,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Microfacet {
    pub distribution: Distribution,
    pub alpha: f32,
}

impl Microfacet {
    /// D(m) for a normal in the upper hemisphere.
    #[inline(always)]
    pub fn density(&self, m: Vec3) -> f32 {
        let alpha2 = self.alpha * self.alpha;
        let cos2 = m.z * m.z;
        if cos2 <= 0.0 {
            return 0.0;
        }
        match self.distribution {
            Distribution::Ggx => {
                let denominator = cos2 * (alpha2 - 1.0) + 1.0;
                alpha2 / (PI * denominator * denominator)
            }
            Distribution::Beckmann => {
                let tan2 = (1.0 - cos2).max(0.0) / cos2;
                (-tan2 / alpha2).exp() / (PI * alpha2 * cos2 * cos2)
            }
        }
    }

    /// Smith's G1(v, m): the share of microfacets with normal m that v sees; zero where v
    /// would see m's back.
    #[inline(always)]
    pub fn masking(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        let cos2 = v.z * v.z;
        let tan2 = (1.0 - cos2).max(0.0) / cos2;
        let alpha2_tan2 = self.alpha * self.alpha * tan2;
        if alpha2_tan2 == 0.0 {
            return 1.0;
        }
        match self.distribution {
            Distribution::Ggx => 2.0 / (1.0 + (1.0 + alpha2_tan2).sqrt()),
            Distribution::Beckmann => {
                // Walter et al.'s rational fit of the exact form (under 0.35 % off).
                let a = 1.0 / alpha2_tan2.sqrt();
                if a >= 1.6 {
                    1.0
                } else {
                    (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
                }
            }
        }
    }

    /// G(ωo, ωi, m) = G1(ωo, m) G1(ωi, m).
    #[inline(always)]
    pub fn shadowing(&self, wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
        self.masking(wo, m) * self.masking(wi, m)
    }

    /// The density `sample_normal` draws m with, for ωo in the upper hemisphere.
    #[inline(always)]
    pub fn normal_pdf(&self, wo: Vec3, m: Vec3) -> f32 {
        match self.distribution {
            Distribution::Ggx => self.density(m) * self.masking(wo, m) * wo.dot(m).abs() / wo.z,
            Distribution::Beckmann => self.density(m) * m.z,
        }
    }

    /// A microfacet normal for ωo in the upper hemisphere, from two uniform numbers.
    #[inline(always)]
    pub fn sample_normal(&self, wo: Vec3, u: Vec2) -> Vec3 {
        match self.distribution {
            Distribution::Ggx => self.sample_visible_ggx(wo, u),
            Distribution::Beckmann => {
                // tan²θ = −α² ln(1 − u), with 1 − u so that u = 0 stays finite.
                let tan2 = -self.alpha * self.alpha * (1.0 - u.x).ln();
                let cos_theta = 1.0 / (1.0 + tan2).sqrt();
                let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
                let phi = TAU * u.y;
                Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
            }
        }
    }

    #[inline(always)]
    fn sample_visible_ggx(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let alpha = self.alpha;
        // Stretch ωo to the hemisphere configuration of a unit-roughness surface.
        let view = Vec3::new(alpha * wo.x, alpha * wo.y, wo.z).normalize();
        let length2 = view.x * view.x + view.y * view.y;
        let t1_axis = if length2 > 0.0 { Vec3::new(-view.y, view.x, 0.0) / length2.sqrt() } else { Vec3::X };
        let t2_axis = view.cross(t1_axis);
        let radius = u.x.sqrt();
        let phi = TAU * u.y;
        let t1 = radius * phi.cos();
        let s = 0.5 * (1.0 + view.z);
        let t2 = (1.0 - s) * (1.0 - t1 * t1).sqrt() + s * radius * phi.sin();
        let normal = t1 * t1_axis + t2 * t2_axis + (1.0 - t1 * t1 - t2 * t2).max(0.0).sqrt() * view;
        Vec3::new(alpha * normal.x, alpha * normal.y, normal.z.max(0.0)).normalize()
    }
}

/// ωi mirrored about m.
#[inline(always)]
pub fn reflect(wo: Vec3, m: Vec3) -> Vec3 {
    2.0 * wo.dot(m) * m - wo
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ f(m) dω over the upper hemisphere, cos θ = 1 − t² concentrating points near the pole.
    fn over_hemisphere(n_theta: usize, n_phi: usize, f: impl Fn(Vec3) -> f64) -> f64 {
        let dphi = std::f64::consts::TAU / n_phi as f64;
        let mut integral = 0.0;
        for i in 0..n_theta {
            let t = (i as f64 + 0.5) / n_theta as f64;
            let cos_theta = 1.0 - t * t;
            let jacobian = 2.0 * t / n_theta as f64;
            let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
            for j in 0..n_phi {
                let phi = (j as f64 + 0.5) * dphi;
                let m = Vec3::new(
                    (sin_theta * phi.cos()) as f32,
                    (sin_theta * phi.sin()) as f32,
                    cos_theta as f32,
                );
                integral += f(m) * jacobian * dphi;
            }
        }
        integral
    }

    /// ∫ D(m) cos θm dω = 1: the projected microfacet area is the macro surface's.
    #[test]
    fn distributions_are_normalised() {
        for distribution in [Distribution::Ggx, Distribution::Beckmann] {
            for alpha in [0.05f32, 0.3, 0.9] {
                let microfacet = Microfacet { distribution, alpha };
                let integral = over_hemisphere(4000, 8, |m| (microfacet.density(m) * m.z) as f64);
                assert!((integral - 1.0).abs() < 2e-3, "{distribution:?} α {alpha}: {integral}");
            }
        }
    }

    /// ∫ G1(v, m) max(0, v·m) D(m) dω = cos θv: the visible projected area is the surface's.
    #[test]
    fn masking_conserves_projected_area() {
        for distribution in [Distribution::Ggx, Distribution::Beckmann] {
            for alpha in [0.1f32, 0.5] {
                let microfacet = Microfacet { distribution, alpha };
                let v = Vec3::new(0.6, 0.0, 0.8);
                let integral = over_hemisphere(3000, 64, |m| {
                    (microfacet.masking(v, m) * v.dot(m).max(0.0) * microfacet.density(m)) as f64
                });
                // Beckmann's G1 is a fit within 0.35 %.
                let tolerance = if distribution == Distribution::Ggx { 3e-3 } else { 6e-3 };
                assert!((integral - 0.8).abs() < tolerance * 0.8, "{distribution:?} α {alpha}: {integral}");
            }
        }
    }
}
