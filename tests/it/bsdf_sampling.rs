//! Each material's sampler draws from exactly the density its pdf reports (a chi-square test
//! over binned directions, both hemispheres), the pdf integrates to the fraction of samples
//! it keeps, and delta lobes are chosen as often as their closed forms say.

use crate::support::chi_square;

use glam::{Vec2, Vec3};
use std::f64::consts::TAU;
use veach::bsdf::{
    ComplexIor, Dielectric, Diffuse, Distribution, Material, Microfacet, Plastic, RoughConductor,
    RoughDielectric, RoughPlastic, SmoothConductor, Ward,
};
use veach::sampling::{BsdfValues, LobeValue, Rng};

const COS_BINS: usize = 10;
const PHI_BINS: usize = 20;
const SAMPLES: usize = 1_000_000;

/// Gold's η and k as Mitsuba's RGB variants reduce them.
pub fn gold() -> ComplexIor {
    ComplexIor { eta: Vec3::new(0.143, 0.374, 1.442), k: Vec3::new(3.983, 2.385, 1.603) }
}

fn microfacet(distribution: Distribution, alpha: f32) -> Microfacet {
    Microfacet { distribution, alpha }
}

fn reflecting() -> Vec<(&'static str, Material)> {
    use Distribution::{Beckmann, Ggx};
    vec![
        ("diffuse", Material::Diffuse(Diffuse { albedo: Vec3::splat(0.5) })),
        (
            "ward 0.2",
            Material::Ward(Ward { diffuse: Vec3::splat(0.2), specular: Vec3::splat(0.6), alpha: 0.2 }),
        ),
        (
            "ward 0.05",
            Material::Ward(Ward { diffuse: Vec3::splat(0.1), specular: Vec3::splat(0.8), alpha: 0.05 }),
        ),
        (
            "ward specular only 0.3",
            Material::Ward(Ward { diffuse: Vec3::ZERO, specular: Vec3::ONE, alpha: 0.3 }),
        ),
        (
            "ggx 0.1",
            Material::RoughConductor(RoughConductor {
                reflectance: Vec3::ONE,
                ior: None,
                microfacet: microfacet(Ggx, 0.1),
            }),
        ),
        (
            "ggx 0.5 gold",
            Material::RoughConductor(RoughConductor {
                reflectance: Vec3::ONE,
                ior: Some(gold()),
                microfacet: microfacet(Ggx, 0.5),
            }),
        ),
        (
            "beckmann 0.2 gold",
            Material::RoughConductor(RoughConductor {
                reflectance: Vec3::ONE,
                ior: Some(gold()),
                microfacet: microfacet(Beckmann, 0.2),
            }),
        ),
        ("plastic", Material::Plastic(Plastic::new(Vec3::new(0.6, 0.3, 0.1), Vec3::ONE, 1.49, false))),
        ("plastic nonlinear", Material::Plastic(Plastic::new(Vec3::splat(0.8), Vec3::ONE, 1.7, true))),
        (
            "roughplastic ggx 0.2",
            Material::RoughPlastic(RoughPlastic::new(
                Vec3::splat(0.5),
                Vec3::ONE,
                1.49,
                false,
                microfacet(Ggx, 0.2),
            )),
        ),
        (
            "roughplastic beckmann 0.4",
            Material::RoughPlastic(RoughPlastic::new(
                Vec3::new(0.2, 0.6, 0.3),
                Vec3::splat(0.7),
                1.6,
                false,
                microfacet(Beckmann, 0.4),
            )),
        ),
    ]
}

fn transmitting() -> Vec<(&'static str, Material)> {
    let rough = |distribution, alpha| {
        Material::RoughDielectric(RoughDielectric {
            eta: 1.5,
            reflectance: Vec3::ONE,
            transmittance: Vec3::ONE,
            microfacet: microfacet(distribution, alpha),
        })
    };
    vec![
        ("roughdielectric ggx 0.3", rough(Distribution::Ggx, 0.3)),
        ("roughdielectric beckmann 0.35", rough(Distribution::Beckmann, 0.35)),
    ]
}

fn at_angle(degrees: f32, below: bool) -> Vec3 {
    let t = degrees.to_radians();
    Vec3::new(t.sin(), 0.0, if below { -t.cos() } else { t.cos() })
}

fn outgoing_directions(both_sides: bool) -> Vec<Vec3> {
    let above = [10.0f32, 45.0, 80.0].map(|d| at_angle(d, false));
    let below = [10.0f32, 35.0, 60.0].map(|d| at_angle(d, true));
    if both_sides {
        above.into_iter().chain(below).collect()
    } else {
        above.to_vec()
    }
}

fn direction(cos_theta: f64, phi: f64) -> Vec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    Vec3::new((sin_theta * phi.cos()) as f32, (sin_theta * phi.sin()) as f32, cos_theta as f32)
}

/// Bins over cos θ in [−1, 1] (2 · COS_BINS) and φ.
fn bin_of(w: Vec3) -> usize {
    let bins = 2 * COS_BINS;
    let c = (((w.z as f64) + 1.0) * COS_BINS as f64).clamp(0.0, bins as f64 - 1.0) as usize;
    let phi = (w.y as f64).atan2(w.x as f64).rem_euclid(TAU);
    let p = ((phi / TAU) * PHI_BINS as f64).clamp(0.0, PHI_BINS as f64 - 1.0) as usize;
    c * PHI_BINS + p
}

/// ∫ pdf over each bin (midpoint rule on a fine sub-grid; dω = d cosθ dφ).
fn integrated_bins(material: &Material, wo: Vec3) -> Vec<f64> {
    const SUB: usize = 50;
    let bins = 2 * COS_BINS;
    let (dc, dp) = (2.0 / (bins * SUB) as f64, TAU / (PHI_BINS * SUB) as f64);
    let mut integrated = vec![0.0; bins * PHI_BINS];
    for i in 0..bins * SUB {
        for j in 0..PHI_BINS * SUB {
            let w = direction(-1.0 + (i as f64 + 0.5) * dc, (j as f64 + 0.5) * dp);
            integrated[(i / SUB) * PHI_BINS + j / SUB] += material.pdf(wo, w) as f64 * dc * dp;
        }
    }
    integrated
}

/// The lobe drawn apart (independent numbers) or shared with the direction (Sobol points).
fn values(rng: &mut Rng, shared: bool) -> BsdfValues {
    let direction = rng.next_vec2();
    let lobe = if shared { LobeValue::SharedWithDirection } else { LobeValue::Drawn(rng.next_f32()) };
    BsdfValues { direction, lobe }
}

fn check_sampler(name: &str, material: &Material, wo: Vec3, shared: bool) {
    let mut rng = Rng::new(11, 3);
    let mut observed = vec![0.0f64; 2 * COS_BINS * PHI_BINS];
    let mut kept = 0usize;
    for _ in 0..SAMPLES {
        let Some(s) = material.sample(wo, values(&mut rng, shared)) else { continue };
        if s.delta {
            continue;
        }
        kept += 1;
        observed[bin_of(s.wi)] += 1.0;
        let pdf = material.pdf(wo, s.wi);
        assert!((s.pdf_solid_angle - pdf).abs() <= 1e-4 * pdf, "{name}: pdf mismatch");
        assert_eq!(s.f, material.eval(wo, s.wi), "{name}: the sample's f is eval's");
    }
    let expected: Vec<f64> = integrated_bins(material, wo).iter().map(|p| p * SAMPLES as f64).collect();

    // The kept fraction equals ∫ pdf over the sphere, within 4 σ.
    let integral: f64 = expected.iter().sum::<f64>() / SAMPLES as f64;
    let fraction = kept as f64 / SAMPLES as f64;
    let sigma = (fraction * (1.0 - fraction) / SAMPLES as f64).sqrt().max(1.0 / SAMPLES as f64);
    assert!(integral <= 1.0 + 2e-3, "{name} wo={wo}: pdf integrates to {integral}");
    assert!(
        (integral - fraction).abs() < 4.0 * sigma + 1e-3,
        "{name} wo={wo}: ∫pdf {integral} vs kept {fraction}"
    );
    chi_square::assert_fits(&observed, &expected, &format!("{name} wo={wo} shared={shared}"));
}

#[test]
fn reflecting_samplers_match_their_pdfs() {
    for (name, material) in reflecting() {
        for wo in outgoing_directions(false) {
            for shared in [false, true] {
                check_sampler(name, &material, wo, shared);
            }
        }
    }
}

#[test]
fn transmitting_samplers_match_their_pdfs() {
    for (name, material) in transmitting() {
        for wo in outgoing_directions(true) {
            for shared in [false, true] {
                check_sampler(name, &material, wo, shared);
            }
        }
    }
}

#[test]
fn reflecting_materials_are_two_sided_and_transmit_nothing() {
    let wo = Vec3::new(0.3, 0.1, 0.9).normalize();
    let wi = Vec3::new(-0.4, 0.2, 0.8).normalize();
    let below = |w: Vec3| Vec3::new(w.x, w.y, -w.z);
    for (name, material) in reflecting() {
        assert!(!material.transmits(), "{name}");
        assert_eq!(material.eval(wo, wi), material.eval(below(wo), below(wi)), "{name}");
        assert_eq!(material.pdf(wo, wi), material.pdf(below(wo), below(wi)), "{name}");
        assert_eq!(material.eval(wo, below(wi)), Vec3::ZERO, "{name}: transmission");
        assert_eq!(material.pdf(wo, below(wi)), 0.0, "{name}: transmission pdf");
        let mut rng = Rng::new(5, 5);
        for _ in 0..1000 {
            if let Some(s) = material.sample(below(wo), values(&mut rng, false)) {
                assert!(s.wi.z < 0.0, "{name}: a sample from below stays below");
                assert!(s.f.is_finite() && s.pdf_solid_angle.is_finite());
            }
        }
        // Grazing and degenerate directions give finite values.
        let grazing = Vec3::new(1.0, 0.0, 1e-7).normalize();
        assert!(material.eval(grazing, wi).is_finite() && material.pdf(grazing, wi).is_finite(), "{name}");
        let half = BsdfValues { direction: Vec2::splat(0.5), lobe: LobeValue::Drawn(0.5) };
        assert!(material.sample(Vec3::X, half).is_none(), "{name}");
    }
}

/// Reflection is symmetric, f(ωo, ωi) = f(ωi, ωo); transmission carries radiance, so
/// f(ωi, ωo) = (η(ωi's side) / η(ωo's side))² f(ωo, ωi).
#[test]
fn materials_are_reciprocal() {
    let mut rng = Rng::new(21, 4);
    let mut random_direction = || {
        let u = rng.next_vec2();
        direction(2.0 * u.x as f64 - 1.0, TAU * u.y as f64)
    };
    let all = reflecting().into_iter().chain(transmitting());
    for (name, material) in all {
        for _ in 0..2000 {
            let (wo, wi) = (random_direction(), random_direction());
            let (forward, backward) = (material.eval(wo, wi), material.eval(wi, wo));
            let eta_ratio = match (&material, wo.z * wi.z < 0.0) {
                (Material::RoughDielectric(d), true) => {
                    if wo.z > 0.0 {
                        d.eta
                    } else {
                        1.0 / d.eta
                    }
                }
                _ => 1.0,
            };
            let expected = forward * eta_ratio * eta_ratio;
            let tolerance = 2e-4 * expected.max_element().max(1e-3) + 1e-6;
            assert!(
                (backward - expected).abs().max_element() <= tolerance,
                "{name}: {wo} {wi}: {forward} vs {backward}"
            );
        }
    }
}

/// The share of light a material returns, ∫ f |cos θi| dωi, estimated by its own sampler:
/// E[f |cos θi| / p] over the smooth lobes plus each delta lobe's share.
fn albedo(material: &Material, wo: Vec3, samples: usize) -> (Vec3, Vec3) {
    let mut rng = Rng::new(3, 9);
    let (mut sum, mut sum2) = (Vec3::ZERO, Vec3::ZERO);
    for _ in 0..samples {
        let value = match material.sample(wo, values(&mut rng, false)) {
            Some(s) if s.delta => s.f / s.pdf_solid_angle,
            Some(s) => s.f * s.wi.z.abs() / s.pdf_solid_angle,
            None => Vec3::ZERO,
        };
        sum += value;
        sum2 += value * value;
    }
    let mean = sum / samples as f32;
    let variance = (sum2 / samples as f32 - mean * mean).max(Vec3::ZERO);
    (mean, (variance / samples as f32).map(f32::sqrt))
}

#[test]
fn a_white_mirror_and_a_white_smooth_plastic_conserve_light() {
    let wo = at_angle(40.0, false);
    let mirror = Material::SmoothConductor(SmoothConductor { reflectance: Vec3::ONE, ior: None });
    let (mirror_albedo, _) = albedo(&mirror, wo, 1000);
    assert!((mirror_albedo - Vec3::ONE).abs().max_element() < 1e-6, "{mirror_albedo}");
    // A white base under a coat: what the coat reflects plus what passes it, about 1 but for
    // the diffuse-Fresnel fit's error; it never exceeds 1 by more than that.
    let plastic = Material::Plastic(Plastic::new(Vec3::ONE, Vec3::ONE, 1.5, true));
    let (plastic_albedo, sigma) = albedo(&plastic, wo, 400_000);
    assert!((plastic_albedo.x - 1.0).abs() < 4.0 * sigma.x + 0.01, "{plastic_albedo} ± {sigma}");
}

#[test]
fn rough_materials_never_return_more_light_than_they_receive() {
    let materials = reflecting().into_iter().chain(transmitting());
    for (name, material) in materials {
        for wo in outgoing_directions(material.transmits()) {
            let (mean, sigma) = albedo(&material, wo, 200_000);
            let mean = match &material {
                // Refracted radiance is scaled by (ηi/ηt)²; the energy is the unscaled share.
                Material::RoughDielectric(_) => continue,
                _ => mean,
            };
            assert!(mean.max_element() <= 1.0 + 4.0 * sigma.max_element() + 2e-3, "{name} {wo}: {mean}");
        }
    }
}

#[test]
fn a_smooth_conductor_reflects_the_fresnel_share_into_the_mirror_direction() {
    let wo = at_angle(60.0, false);
    let conductor =
        Material::SmoothConductor(SmoothConductor { reflectance: Vec3::splat(0.9), ior: Some(gold()) });
    let half = BsdfValues { direction: Vec2::splat(0.3), lobe: LobeValue::Drawn(0.7) };
    let s = conductor.sample(wo, half).unwrap();
    assert!(s.delta && s.pdf_solid_angle == 1.0);
    assert!((s.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-6);
    // Gold's red channel at 60°, by the exact conductor formula in f64.
    let expected = 0.9 * conductor_fresnel_f64(0.5, 0.143, 3.983);
    assert!((s.f.x as f64 - expected).abs() < 1e-5, "{} vs {expected}", s.f.x);
    assert_eq!(conductor.eval(wo, s.wi), Vec3::ZERO, "a delta lobe has no value to evaluate");
    assert_eq!(conductor.pdf(wo, s.wi), 0.0);
}

/// |r_s|² and |r_p|² averaged, from the complex Fresnel equations.
fn conductor_fresnel_f64(cos_i: f64, eta: f64, k: f64) -> f64 {
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: C, b: C| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let sqrt = |a: C| {
        let r = (a.0 * a.0 + a.1 * a.1).sqrt();
        (((r + a.0) / 2.0).sqrt(), ((r - a.0) / 2.0).sqrt().copysign(a.1))
    };
    let n: C = (eta, k);
    let sin2 = 1.0 - cos_i * cos_i;
    let n2 = mul(n, n);
    let cos_t_n = sqrt((n2.0 - sin2, n2.1)); // n cos θt
    let rs = div((cos_i - cos_t_n.0, -cos_t_n.1), (cos_i + cos_t_n.0, cos_t_n.1));
    let n2_cos = (n2.0 * cos_i, n2.1 * cos_i);
    let rp = div((n2_cos.0 - cos_t_n.0, n2_cos.1 - cos_t_n.1), (n2_cos.0 + cos_t_n.0, n2_cos.1 + cos_t_n.1));
    0.5 * (rs.0 * rs.0 + rs.1 * rs.1 + rp.0 * rp.0 + rp.1 * rp.1)
}

/// F for unpolarised light at a dielectric, in f64, from outside at cos θi.
fn dielectric_fresnel_f64(cos_i: f64, eta: f64) -> f64 {
    let sin_t = (1.0 - cos_i * cos_i).sqrt() / eta;
    let cos_t = (1.0 - sin_t * sin_t).sqrt();
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    0.5 * (rs * rs + rp * rp)
}

#[test]
fn smooth_dielectrics_choose_reflection_by_fresnel() {
    let (eta, cos_i) = (1.5f32, 0.4f64);
    let wo = Vec3::new((1.0 - cos_i * cos_i).sqrt() as f32, 0.0, cos_i as f32);
    let f = dielectric_fresnel_f64(cos_i, eta as f64);
    for (thin, reflected) in [(false, f), (true, 2.0 * f / (1.0 + f))] {
        let glass =
            Material::Dielectric(Dielectric { eta, reflectance: Vec3::ONE, transmittance: Vec3::ONE, thin });
        let mut rng = Rng::new(8, 1);
        let n = 200_000;
        let mut reflections = 0;
        for _ in 0..n {
            let s = glass.sample(wo, values(&mut rng, false)).unwrap();
            assert!(s.delta);
            if s.wi.z > 0.0 {
                reflections += 1;
                assert!(
                    (s.f.x as f64 - reflected).abs() < 1e-5
                        && (s.pdf_solid_angle as f64 - reflected).abs() < 1e-5
                );
            } else if thin {
                assert!((s.wi + wo).length() < 1e-6, "a thin sheet passes light straight through");
            } else {
                // Snell's law, and radiance scaled by (ηi/ηt)² = 1/η².
                let sin_t = (s.wi.x * s.wi.x + s.wi.y * s.wi.y).sqrt();
                assert!((wo.x - eta * sin_t).abs() < 1e-5 && s.wi.x < 0.0);
                assert!((s.f.x / s.pdf_solid_angle - 1.0 / (eta * eta)).abs() < 1e-5);
            }
        }
        let fraction = reflections as f64 / n as f64;
        let sigma = (reflected * (1.0 - reflected) / n as f64).sqrt();
        assert!((fraction - reflected).abs() < 4.0 * sigma, "thin={thin}: {fraction} vs {reflected}");
    }
}

#[test]
fn inside_a_smooth_dielectric_past_the_critical_angle_everything_reflects() {
    let glass = Material::Dielectric(Dielectric {
        eta: 1.5,
        reflectance: Vec3::ONE,
        transmittance: Vec3::ONE,
        thin: false,
    });
    let wo = at_angle(50.0, true); // critical angle asin(1/1.5) ≈ 41.8°
    let mut rng = Rng::new(2, 2);
    for _ in 0..1000 {
        let s = glass.sample(wo, values(&mut rng, false)).unwrap();
        assert!(s.wi.z < 0.0 && s.pdf_solid_angle == 1.0 && s.f == Vec3::ONE);
    }
}
