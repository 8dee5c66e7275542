//! The environment sampler draws from exactly the density its pdf reports, for a map with a
//! small sun, with and without MIS compensation; the pdf integrates to 1 over the sphere.

use crate::support::chi_square;

use glam::{Vec2, Vec3};
use std::f64::consts::PI;
use veach::light::sky::SkyOptions;
use veach::light::{direction_to_uv, uv_to_direction, EnvironmentLight, EnvironmentMap};
use veach::sampling::Rng;

/// Bins over (u, v) at half the texel size of the 64 × 32 test map, so that the chi-square
/// also sees how samples spread inside a texel.
const U_BINS: usize = 128;
const V_BINS: usize = 64;
const SUB: usize = 8;
const SAMPLES: usize = 2_000_000;

fn sky() -> EnvironmentMap {
    SkyOptions { width: 64, sun_size: 6.0, sun_radiance: 3000.0, ..Default::default() }.map()
}

fn bin_of(w: Vec3) -> usize {
    let uv = direction_to_uv(w);
    let u = ((uv.x * U_BINS as f32) as usize).min(U_BINS - 1);
    let v = ((uv.y * V_BINS as f32) as usize).min(V_BINS - 1);
    v * U_BINS + u
}

/// ∫ pdf dω over each bin, as ∫∫ pdf(ω(u, v)) · 2π² sin θ du dv by the midpoint rule.
fn integrated_bins(light: &EnvironmentLight, compensated: bool) -> Vec<f64> {
    let (du, dv) = (1.0 / (U_BINS * SUB) as f64, 1.0 / (V_BINS * SUB) as f64);
    let mut bins = vec![0.0; U_BINS * V_BINS];
    for i in 0..V_BINS * SUB {
        let v = (i as f64 + 0.5) * dv;
        let jacobian = 2.0 * PI * PI * (PI * v).sin();
        for j in 0..U_BINS * SUB {
            let u = (j as f64 + 0.5) * du;
            let w = uv_to_direction(Vec2::new(u as f32, v as f32));
            bins[(i / SUB) * U_BINS + j / SUB] +=
                light.pdf_solid_angle(w, compensated) as f64 * jacobian * du * dv;
        }
    }
    bins
}

#[test]
fn sampler_matches_pdf_with_and_without_compensation() {
    for compensated in [false, true] {
        let light = EnvironmentLight::new(sky(), 1.0, 1.0);
        let expected: Vec<f64> =
            integrated_bins(&light, compensated).iter().map(|p| p * SAMPLES as f64).collect();
        let integral: f64 = expected.iter().sum::<f64>() / SAMPLES as f64;
        assert!((integral - 1.0).abs() < 1e-4, "compensated {compensated}: ∫ pdf = {integral}");

        let mut observed = vec![0.0f64; U_BINS * V_BINS];
        let mut rng = Rng::new(21, 0);
        let (mut sun_hits, mut at_poles) = (0, 0);
        for _ in 0..SAMPLES {
            // Exactly at a pole sin θ = 0 and the density is undefined: no sample.
            let Some(s) = light.sample(rng.next_vec2(), compensated) else {
                at_poles += 1;
                continue;
            };
            assert!(
                (s.pdf_solid_angle - light.pdf_solid_angle(s.direction, compensated)).abs()
                    <= 1e-3 * s.pdf_solid_angle
            );
            assert!(s.distance.is_infinite());
            observed[bin_of(s.direction)] += 1.0;
            sun_hits += usize::from(s.radiance.x > 100.0);
        }
        assert!(at_poles <= SAMPLES / 100_000, "{at_poles} samples without a density");
        chi_square::assert_fits(&observed, &expected, &format!("compensated {compensated}"));
        // Most samples go to the sun; compensation sends even more there.
        assert!(sun_hits > SAMPLES / 2, "compensated {compensated}: {sun_hits} sun samples");
    }
}

#[test]
fn compensation_never_samples_below_the_mean_and_constant_maps_are_uniform() {
    let light = EnvironmentLight::new(sky(), 1.0, 1.0);
    // The ground (luminance 0.16) is below the sky's mean: compensated sampling skips it.
    assert_eq!(light.pdf_solid_angle(-Vec3::Y, true), 0.0);
    assert!(light.pdf_solid_angle(Vec3::new(0.0, -0.5, 0.8).normalize(), true) == 0.0);
    assert!(light.pdf_solid_angle(Vec3::new(0.0, -0.5, 0.8).normalize(), false) > 0.0);
    for compensated in [false, true] {
        let constant = EnvironmentLight::new(EnvironmentMap::constant(Vec3::splat(2.0)), 1.0, 1.0);
        for w in [Vec3::Y, -Vec3::Y, Vec3::new(0.3, 0.1, -0.9).normalize()] {
            assert!((constant.pdf_solid_angle(w, compensated) as f64 - 1.0 / (4.0 * PI)).abs() < 1e-7);
        }
        let s = constant.sample(Vec2::new(0.3, 0.8), compensated).unwrap();
        assert_eq!(s.radiance, Vec3::splat(2.0));
    }
}

#[test]
fn map_texels_are_checked() {
    assert!(EnvironmentMap::from_texels(0, 4, vec![]).unwrap_err().0.contains("no texels"));
    assert!(EnvironmentMap::from_texels(2, 1, vec![Vec3::ONE]).is_err());
    let inf = EnvironmentMap::from_texels(2, 1, vec![Vec3::ONE, Vec3::splat(f32::INFINITY)]);
    assert!(inf.unwrap_err().0.contains("texel (1, 0)"));
    let clamped = EnvironmentMap::from_texels(1, 1, vec![Vec3::new(-1.0, 0.5, -0.0)]).unwrap();
    assert_eq!(clamped.texels[0], Vec3::new(0.0, 0.5, 0.0), "negative components become 0");
}

#[test]
fn half_float_rgba_maps_are_read() {
    use exr::prelude::{f16, Image, SpecificChannels, WritableImage};
    let path = std::env::temp_dir().join(format!("veach-half-{}.exr", std::process::id()));
    let channels = SpecificChannels::rgba(|p: exr::math::Vec2<usize>| {
        let value = f16::from_f32(if p.y() == 0 { 2.0 } else { 0.5 });
        (value, value, value, f16::ONE)
    });
    Image::from_channels((4, 2), channels).write().to_file(&path).unwrap();
    let (width, height, texels) = veach::files::image_file::read_exr(&path).unwrap();
    assert_eq!((width, height), (4, 2));
    assert_eq!(texels[0], Vec3::splat(2.0));
    assert_eq!(texels[7], Vec3::splat(0.5));
}
