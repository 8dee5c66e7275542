//! Each material's sampler draws from exactly the density its pdf reports (a chi-square test
//! over a binned hemisphere), and the pdf integrates to the fraction of samples it keeps.

use crate::support::chi_square;

use glam::{Vec2, Vec3};
use std::f64::consts::TAU;
use veach::bsdf::{Diffuse, Ggx, Material, Ward};
use veach::sampling::{BsdfValues, LobeValue, Rng};

const COS_BINS: usize = 10;
const PHI_BINS: usize = 20;
const SAMPLES: usize = 1_000_000;

fn materials() -> Vec<(&'static str, Material)> {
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
        ("ggx 0.1", Material::Ggx(Ggx { reflectance: Vec3::ONE, alpha: 0.1 })),
        ("ggx 0.5", Material::Ggx(Ggx { reflectance: Vec3::ONE, alpha: 0.5 })),
    ]
}

fn outgoing_directions() -> Vec<Vec3> {
    [10.0f32, 45.0, 80.0]
        .iter()
        .map(|deg| {
            let t = deg.to_radians();
            Vec3::new(t.sin(), 0.0, t.cos())
        })
        .collect()
}

fn direction(cos_theta: f64, phi: f64) -> Vec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    Vec3::new((sin_theta * phi.cos()) as f32, (sin_theta * phi.sin()) as f32, cos_theta as f32)
}

fn bin_of(w: Vec3) -> usize {
    let c = ((w.z as f64) * COS_BINS as f64).clamp(0.0, COS_BINS as f64 - 1.0) as usize;
    let phi = (w.y as f64).atan2(w.x as f64).rem_euclid(TAU);
    let p = ((phi / TAU) * PHI_BINS as f64).clamp(0.0, PHI_BINS as f64 - 1.0) as usize;
    c * PHI_BINS + p
}

/// ∫ pdf over each bin (midpoint rule on a fine sub-grid; dω = d cosθ dφ).
fn integrated_bins(material: &Material, wo: Vec3) -> Vec<f64> {
    const SUB: usize = 60;
    let (dc, dp) = (1.0 / (COS_BINS * SUB) as f64, TAU / (PHI_BINS * SUB) as f64);
    let mut bins = vec![0.0; COS_BINS * PHI_BINS];
    for i in 0..COS_BINS * SUB {
        for j in 0..PHI_BINS * SUB {
            let w = direction((i as f64 + 0.5) * dc, (j as f64 + 0.5) * dp);
            bins[(i / SUB) * PHI_BINS + j / SUB] += material.pdf(wo, w) as f64 * dc * dp;
        }
    }
    bins
}

/// The lobe drawn apart (independent numbers) or shared with the direction (Sobol points).
fn values(rng: &mut Rng, shared: bool) -> BsdfValues {
    let direction = rng.next_vec2();
    let lobe = if shared { LobeValue::SharedWithDirection } else { LobeValue::Drawn(rng.next_f32()) };
    BsdfValues { direction, lobe }
}

#[test]
fn samplers_match_their_pdfs() {
    for (name, material, shared) in
        materials().into_iter().flat_map(|(n, m)| [(n, m.clone(), false), (n, m, true)])
    {
        for wo in outgoing_directions() {
            let mut rng = Rng::new(11, 3);
            let mut observed = vec![0.0f64; COS_BINS * PHI_BINS];
            let mut kept = 0usize;
            for _ in 0..SAMPLES {
                if let Some(s) = material.sample(wo, values(&mut rng, shared)) {
                    kept += 1;
                    observed[bin_of(s.wi)] += 1.0;
                    let pdf = material.pdf(wo, s.wi);
                    assert!((s.pdf_solid_angle - pdf).abs() <= 1e-4 * pdf, "{name}: pdf mismatch");
                }
            }
            let expected: Vec<f64> =
                integrated_bins(&material, wo).iter().map(|p| p * SAMPLES as f64).collect();

            // The kept fraction equals ∫ pdf over the upper hemisphere, within 4 σ.
            let integral: f64 = expected.iter().sum::<f64>() / SAMPLES as f64;
            let fraction = kept as f64 / SAMPLES as f64;
            let sigma = (fraction * (1.0 - fraction) / SAMPLES as f64).sqrt().max(1.0 / SAMPLES as f64);
            assert!(integral <= 1.0 + 2e-3, "{name} wo={wo}: pdf integrates to {integral}");
            assert!(
                (integral - fraction).abs() < 4.0 * sigma + 1e-3,
                "{name} wo={wo}: ∫pdf {integral} vs kept {fraction}"
            );

            chi_square::assert_fits(&observed, &expected, &format!("{name} wo={wo}"));
        }
    }
}

#[test]
fn materials_are_two_sided_and_reflect_only() {
    let wo = Vec3::new(0.3, 0.1, 0.9).normalize();
    let wi = Vec3::new(-0.4, 0.2, 0.8).normalize();
    let below = |w: Vec3| Vec3::new(w.x, w.y, -w.z);
    for (name, material) in materials() {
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
