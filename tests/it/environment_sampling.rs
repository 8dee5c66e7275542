//! The environment sampler draws from exactly the density its pdf reports, for a map with a
//! small sun, with and without MIS compensation; the pdf integrates to 1 over the sphere.

use crate::support::chi_square;

use glam::{Mat3, Vec2, Vec3};
use std::f64::consts::PI;
use veach::light::sky::SkyOptions;
use veach::light::{direction_to_uv, uv_to_direction, EnvironmentLight, EnvironmentMap, Interpolation};
use veach::sampling::Rng;

/// Bins over the map's (u, v) at half the size of its sampling cells (64 × 32 texels; 64 × 31
/// squares between texel values when bilinear, the first starting at u = 1/128, a bin's edge),
/// so that the chi-square also sees how samples spread inside a cell.
const U_BINS: usize = 128;
const SUB: usize = 8;
const SAMPLES: usize = 2_000_000;

fn sky() -> EnvironmentMap {
    SkyOptions { width: 64, sun_size: 6.0, sun_radiance: 3000.0, ..Default::default() }.map()
}

/// A light under test, with the bins its cells align with: `v_bins` rows of (u, v) in map
/// coordinates, which are world directions turned back by `turn`.
#[derive(Clone)]
struct Case {
    name: &'static str,
    light: EnvironmentLight,
    v_bins: usize,
    turn: Mat3,
}

impl Case {
    fn bin_of(&self, w: Vec3) -> usize {
        let uv = direction_to_uv(self.turn.transpose() * w);
        let u = ((uv.x * U_BINS as f32) as usize).min(U_BINS - 1);
        let v = ((uv.y * self.v_bins as f32) as usize).min(self.v_bins - 1);
        v * U_BINS + u
    }

    /// ∫ pdf dω over each bin, as ∫∫ pdf(ω(u, v)) · 2π² sin θ du dv by the midpoint rule.
    fn integrated_bins(&self, compensated: bool) -> Vec<f64> {
        let (du, dv) = (1.0 / (U_BINS * SUB) as f64, 1.0 / (self.v_bins * SUB) as f64);
        let mut bins = vec![0.0; U_BINS * self.v_bins];
        for i in 0..self.v_bins * SUB {
            let v = (i as f64 + 0.5) * dv;
            let jacobian = 2.0 * PI * PI * (PI * v).sin();
            for j in 0..U_BINS * SUB {
                let u = (j as f64 + 0.5) * du;
                let w = self.turn * uv_to_direction(Vec2::new(u as f32, v as f32));
                bins[(i / SUB) * U_BINS + j / SUB] +=
                    self.light.pdf_solid_angle(w, compensated) as f64 * jacobian * du * dv;
            }
        }
        bins
    }
}

/// The test map read three ways: per texel; bilinear; bilinear and turned off every axis.
fn cases() -> Vec<Case> {
    let bilinear = || sky().interpolated(Interpolation::Bilinear).unwrap();
    let turn = Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
    let light = EnvironmentLight::new(sky(), 1.0, 1.0);
    vec![
        Case { name: "nearest", light, v_bins: 64, turn: Mat3::IDENTITY },
        Case {
            name: "bilinear",
            light: EnvironmentLight::new(bilinear(), 1.0, 1.0),
            v_bins: 62,
            turn: Mat3::IDENTITY,
        },
        Case {
            name: "bilinear turned",
            light: EnvironmentLight::new(bilinear(), 1.0, 1.0).rotated(turn),
            v_bins: 62,
            turn,
        },
    ]
}

#[test]
fn sampler_matches_pdf_with_and_without_compensation() {
    for (case, compensated) in cases().into_iter().flat_map(|c| [(c.clone(), false), (c, true)]) {
        let (light, compensated_name) = (&case.light, format!("{}, compensated {compensated}", case.name));
        let expected: Vec<f64> =
            case.integrated_bins(compensated).iter().map(|p| p * SAMPLES as f64).collect();
        let integral: f64 = expected.iter().sum::<f64>() / SAMPLES as f64;
        assert!((integral - 1.0).abs() < 1e-4, "{compensated_name}: ∫ pdf = {integral}");

        let mut observed = vec![0.0f64; U_BINS * case.v_bins];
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
            observed[case.bin_of(s.direction)] += 1.0;
            sun_hits += usize::from(s.radiance.x > 100.0);
        }
        assert!(at_poles <= SAMPLES / 100_000, "{at_poles} samples without a density");
        chi_square::assert_fits(&observed, &expected, &compensated_name);
        // Most samples go to the sun; compensation sends even more there.
        assert!(sun_hits > SAMPLES / 2, "{compensated_name}: {sun_hits} sun samples");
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
    // Finite, but radiance over a pdf would overflow f32.
    let near_max = vec![Vec3::ONE, Vec3::ONE, Vec3::new(1.0, 3e38, 1.0), Vec3::ONE];
    let bright = EnvironmentMap::from_texels(2, 2, near_max).unwrap_err().0;
    assert!(bright.starts_with("texel (0, 1) has radiance 3e38, above the largest, 1e10"), "{bright}");
    let map = EnvironmentMap::from_texels(2, 1, vec![Vec3::ONE, Vec3::splat(1e9)]).unwrap();
    assert!(map.check_scaled(10.0).is_ok());
    let scaled = map.check_scaled(11.0).unwrap_err().0;
    assert!(scaled.starts_with("texel (1, 0) scaled by 11 has radiance 1.1e10, above"), "{scaled}");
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

/// A 4 × 3 map of distinct texels, read bilinearly.
fn small_bilinear_map() -> EnvironmentMap {
    let texels = (0..12).map(|i| Vec3::new(i as f32, 1.0, 0.0)).collect();
    EnvironmentMap::from_texels(4, 3, texels).unwrap().interpolated(Interpolation::Bilinear).unwrap()
}

#[test]
fn bilinear_maps_hold_texel_values_at_column_centres_and_on_rows_from_pole_to_pole() {
    let map = small_bilinear_map();
    let value = |u: f32, v: f32| map.radiance(Vec2::new(u, v)).x;
    let close = |a: f32, b: f32| (a - b).abs() < 1e-5;
    // Texel (x, y) sits at u = (x + ½) / 4, v = y / 2: row 0 at the zenith, row 2 at the nadir.
    for (x, y) in [(0, 0), (3, 0), (1, 1), (2, 2)] {
        let expected = (4 * y + x) as f32;
        assert!(close(value((x as f32 + 0.5) / 4.0, y as f32 / 2.0), expected), "texel ({x}, {y})");
    }
    assert!(close(value(0.25, 0.25), (0.5 + 4.5) / 2.0), "halfway between columns 0, 1 and rows 0, 1");
    assert!(close(value(0.0, 0.5), (7.0 + 4.0) / 2.0), "u = 0 lies between the last column and the first");
    assert!(close(value(0.99, 1.0), 11.0 * 0.54 + 8.0 * 0.46), "wraps near u = 1");
    let one_row = EnvironmentMap::from_texels(2, 1, vec![Vec3::ZERO, Vec3::ONE]).unwrap();
    assert!(one_row.interpolated(Interpolation::Bilinear).unwrap_err().0.contains("at least 2 rows"));
    let constant = EnvironmentMap::constant(Vec3::ONE).interpolated(Interpolation::Bilinear).unwrap();
    assert_eq!(constant.radiance(Vec2::new(0.3, 0.7)), Vec3::ONE, "a constant map reads alike either way");
}

#[test]
fn every_direction_a_bilinear_map_lights_has_density() {
    // One bright texel: its value reaches into the four squares around it, and sampling must too.
    let mut texels = vec![Vec3::ZERO; 8 * 5];
    texels[2 * 8 + 7] = Vec3::ONE;
    let map =
        EnvironmentMap::from_texels(8, 5, texels).unwrap().interpolated(Interpolation::Bilinear).unwrap();
    let light = EnvironmentLight::new(map, 1.0, 1.0);
    let mut rng = Rng::new(5, 0);
    let (mut lit, mut covered) = (0, 0);
    for _ in 0..200_000 {
        let w = uniform_sphere(rng.next_vec2());
        if light.radiance(w).x > 0.0 {
            lit += 1;
            covered += usize::from(light.pdf_solid_angle(w, false) > 0.0);
        }
    }
    assert!(lit > 5_000, "{lit} lit directions");
    assert_eq!(covered, lit, "directions with radiance but no density");
}

#[test]
fn a_turned_map_is_the_map_seen_through_its_rotation() {
    let turn = Mat3::from_axis_angle(Vec3::new(0.3, 1.0, -0.2).normalize(), 1.1);
    let map = || sky().interpolated(Interpolation::Bilinear).unwrap();
    let (plain, turned) =
        (EnvironmentLight::new(map(), 1.0, 1.0), EnvironmentLight::new(map(), 1.0, 1.0).rotated(turn));
    let mut rng = Rng::new(8, 0);
    for _ in 0..1000 {
        let w = uniform_sphere(rng.next_vec2());
        let (a, b) = (plain.radiance(w), turned.radiance(turn * w));
        assert!((a - b).abs().max_element() <= 1e-3 * a.max_element().max(1.0), "{w}: {a} vs {b}");
        let (p, q) = (plain.pdf_solid_angle(w, false), turned.pdf_solid_angle(turn * w, false));
        assert!((p - q).abs() <= 1e-3 * p.max(1e-3), "{w}: pdf {p} vs {q}");
    }
    // The sun moves with the map.
    let sun = SkyOptions::default().sun_direction();
    assert!(turned.radiance(turn * sun).x > 100.0 && turned.radiance(sun).x < 10.0);
}

fn uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.y;
    let radius = (1.0 - z * z).max(0.0).sqrt();
    let phi = std::f32::consts::TAU * u.x;
    Vec3::new(radius * phi.cos(), z, radius * phi.sin())
}
