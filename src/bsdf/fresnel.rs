//! Fresnel reflectance of unpolarised light at a dielectric and at a conductor interface, and
//! the hemispherical average a diffuse base sees through a dielectric coat.

use crate::math::color::Rgb;

/// What light does at a dielectric interface, seen from the side of the incident direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DielectricFresnel {
    /// The reflected fraction F (1 under total internal reflection).
    pub reflectance: f32,
    /// cos θt of the refracted direction, on the other side of the surface than cos θi.
    pub cos_transmitted: f32,
    /// ηi / ηt (the incident side's index over the other's): Snell's law scales the
    /// direction's tangential part by it.
    pub eta_ratio: f32,
}

/// F for a direction with cosine `cos_incident` to the normal (negative: from inside), at an
/// interface of relative index `eta` = η_inside / η_outside.
#[inline(always)]
pub fn dielectric(cos_incident: f32, eta: f32) -> DielectricFresnel {
    let (eta_incident_over_transmitted, eta_it) =
        if cos_incident >= 0.0 { (1.0 / eta, eta) } else { (eta, 1.0 / eta) };
    let sin2_transmitted = (1.0 - cos_incident * cos_incident) * eta_incident_over_transmitted.powi(2);
    let cos_t = (1.0 - sin2_transmitted).max(0.0).sqrt();
    let cos_i = cos_incident.abs();
    let reflectance = if eta == 1.0 {
        0.0
    } else if cos_i == 0.0 || sin2_transmitted >= 1.0 {
        1.0
    } else {
        let s = (cos_i - eta_it * cos_t) / (cos_i + eta_it * cos_t);
        let p = (eta_it * cos_i - cos_t) / (eta_it * cos_i + cos_t);
        0.5 * (s * s + p * p)
    };
    DielectricFresnel {
        reflectance,
        cos_transmitted: if cos_incident >= 0.0 { -cos_t } else { cos_t },
        eta_ratio: eta_incident_over_transmitted,
    }
}

/// The complex index of refraction η + i k of a conductor, per colour channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexIor {
    pub eta: Rgb,
    pub k: Rgb,
}

/// F at a conductor for cos θi ≥ 0 (the exact unpolarised form, after Moeller's "Optics").
#[inline(always)]
pub fn conductor(cos_incident: f32, ior: ComplexIor) -> Rgb {
    Rgb::new(
        conductor_channel(cos_incident, ior.eta.x, ior.k.x),
        conductor_channel(cos_incident, ior.eta.y, ior.k.y),
        conductor_channel(cos_incident, ior.eta.z, ior.k.z),
    )
}

#[inline(always)]
fn conductor_channel(cos_i: f32, eta: f32, k: f32) -> f32 {
    let cos2 = cos_i * cos_i;
    let sin2 = 1.0 - cos2;
    let t0 = eta * eta - k * k - sin2;
    let a2_plus_b2 = (t0 * t0 + 4.0 * eta * eta * k * k).max(0.0).sqrt();
    let a = (0.5 * (a2_plus_b2 + t0)).max(0.0).sqrt();
    let t1 = a2_plus_b2 + cos2;
    let t2 = 2.0 * cos_i * a;
    let r_s = (t1 - t2) / (t1 + t2);
    let t3 = a2_plus_b2 * cos2 + sin2 * sin2;
    let t4 = t2 * sin2;
    let r_p = r_s * (t3 - t4) / (t3 + t4);
    0.5 * (r_s + r_p)
}

/// The cosine-weighted hemispherical average of F for relative index `eta`, by the fits of
/// Egan & Hilgeman (η < 1) and d'Eon & Irving (η ≥ 1), as Mitsuba's plastics use it.
pub fn diffuse_reflectance(eta: f32) -> f32 {
    if eta < 1.0 {
        0.0636 / eta + eta * (eta * -1.4399 + 0.7099) + 0.6681
    } else {
        let x = 1.0 / eta;
        let coefficients = [0.919317f32, -3.4793, 6.75335, -7.80989, 4.98554, -1.36881];
        coefficients.iter().rev().fold(0.0, |sum, c| sum * x + c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ F(cos θ) 2 cos θ d cos θ by the midpoint rule, in f64 through the f32 F.
    fn average(eta: f32) -> f64 {
        let n = 200_000;
        (0..n)
            .map(|i| {
                let c = (i as f64 + 0.5) / n as f64;
                dielectric(c as f32, eta).reflectance as f64 * 2.0 * c / n as f64
            })
            .sum()
    }

    #[test]
    fn normal_incidence_is_the_closed_form() {
        for eta in [1.33f32, 1.5, 2.4] {
            let expected = ((eta - 1.0) / (eta + 1.0)).powi(2);
            assert!((dielectric(1.0, eta).reflectance - expected).abs() < 1e-6);
            assert!((dielectric(-1.0, eta).reflectance - expected).abs() < 1e-6);
        }
    }

    #[test]
    fn total_internal_reflection_past_the_critical_angle() {
        let eta = 1.5f32;
        let critical = (1.0f32 - 1.0 / (eta * eta)).sqrt();
        assert_eq!(dielectric(-(critical - 1e-3), eta).reflectance, 1.0);
        assert!(dielectric(-(critical + 1e-3), eta).reflectance < 1.0);
    }

    #[test]
    fn snell_holds_for_the_refracted_cosine() {
        let (eta, cos_i) = (1.5f32, 0.6f32);
        let f = dielectric(cos_i, eta);
        let sin_i = (1.0 - cos_i * cos_i).sqrt();
        let sin_t = (1.0 - f.cos_transmitted * f.cos_transmitted).sqrt();
        assert!((sin_i - eta * sin_t).abs() < 1e-6 && f.cos_transmitted < 0.0);
        assert!((f.eta_ratio - 1.0 / eta).abs() < 1e-7);
    }

    #[test]
    fn the_fits_match_the_integrated_average() {
        // The fits' stated accuracy: 0.1 % (η in 1–2), 0.6 % for the inverse 1/1.5 side.
        for eta in [1.2f32, 1.49, 1.8] {
            let exact = average(eta);
            assert!((diffuse_reflectance(eta) as f64 - exact).abs() < 2e-3 * exact.max(0.05), "{eta}");
        }
        for eta in [1.0 / 1.49f32, 1.0 / 1.2] {
            let exact = average(eta);
            assert!((diffuse_reflectance(eta) as f64 - exact).abs() < 6e-3 * exact, "{eta}: {exact}");
        }
    }

    #[test]
    fn a_conductor_with_zero_k_is_a_dielectric() {
        for cos_i in [0.1f32, 0.5, 0.95] {
            let ior = ComplexIor { eta: Rgb::splat(1.5), k: Rgb::ZERO };
            let f = conductor(cos_i, ior).x;
            assert!((f - dielectric(cos_i, 1.5).reflectance).abs() < 1e-5, "{cos_i}");
        }
        let mirror = ComplexIor { eta: Rgb::ZERO, k: Rgb::ONE };
        assert!((conductor(0.3, mirror) - Rgb::ONE).abs().max_element() < 1e-6);
    }
}
