//! Light samplers against closed forms: Lambert's polygon formula and the sphere's cap.

use crate::support::lambert;

use glam::{Vec2, Vec3};
use veach::light::{
    Emitter, PointLight, Receiver, SamplingMode, SphereLight, TriangleLight, TriangleSampling,
};
use veach::light_selection::LightSampler;
use veach::sampling::{LightValues, PointValues, Rng};
use veach::LightSelection;

struct Estimate {
    mean: f64,
    standard_error: f64,
}

fn irradiance_estimate(
    light: &Emitter,
    x: Vec3,
    n: Vec3,
    mode: TriangleSampling,
    samples: usize,
) -> Estimate {
    let mode = SamplingMode { triangles: mode, ..Default::default() };
    let mut rng = Rng::new(99, 1);
    let (mut sum, mut sum2) = (0.0f64, 0.0f64);
    for _ in 0..samples {
        let value = match light.sample(x, rng.next_vec2(), mode) {
            Some(s) => {
                let point = x + s.distance * s.direction;
                let pdf = light.pdf_solid_angle(x, s.direction, point, mode);
                assert!(
                    (pdf - s.pdf_solid_angle).abs() <= 2e-3 * pdf,
                    "pdf {pdf} vs sampled {}",
                    s.pdf_solid_angle
                );
                (s.radiance.x * s.direction.dot(n).max(0.0) / s.pdf_solid_angle) as f64
            }
            None => 0.0,
        };
        sum += value;
        sum2 += value * value;
    }
    let mean = sum / samples as f64;
    let variance = (sum2 / samples as f64 - mean * mean).max(0.0);
    Estimate { mean, standard_error: (variance / samples as f64).sqrt() }
}

#[test]
fn triangle_light_irradiance_matches_lambert_in_both_modes() {
    let x = Vec3::ZERO;
    let n = Vec3::Y;
    // Facing down (counter-clockwise seen from below), above and to the side of x.
    let cases = [
        [Vec3::new(-0.5, 1.0, -0.5), Vec3::new(0.5, 1.0, -0.5), Vec3::new(0.0, 1.0, 0.6)],
        [Vec3::new(0.2, 0.3, -2.0), Vec3::new(3.0, 0.1, -1.0), Vec3::new(0.5, 2.0, 1.0)],
        // Small and far: solid angle about 1e-5 sr.
        [Vec3::new(0.0, 10.0, 0.0), Vec3::new(0.03, 10.0, 0.0), Vec3::new(0.0, 10.0, 0.03)],
    ];
    for vertices in cases {
        let mut light = TriangleLight::new(vertices, Vec3::ONE).unwrap();
        if (x - vertices[0]).dot((vertices[1] - vertices[0]).cross(vertices[2] - vertices[0])) < 0.0 {
            light = TriangleLight::new([vertices[0], vertices[2], vertices[1]], Vec3::ONE).unwrap();
        }
        let polygon = vertices.map(|v| v.as_dvec3());
        let expected = lambert::polygon_irradiance(x.as_dvec3(), n.as_dvec3(), &polygon);
        for mode in [TriangleSampling::Area, TriangleSampling::SolidAngle] {
            let estimate = irradiance_estimate(&Emitter::Triangle(light.clone()), x, n, mode, 200_000);
            assert!(
                (estimate.mean - expected).abs() < 4.0 * estimate.standard_error + 1e-6 * expected,
                "{mode:?} {vertices:?}: {} ± {} vs {expected}",
                estimate.mean,
                estimate.standard_error
            );
        }
    }
}

#[test]
fn solid_angle_sampling_has_less_variance_for_a_close_triangle() {
    let vertices = [Vec3::new(-2.0, 0.2, -2.0), Vec3::new(2.0, 0.2, -2.0), Vec3::new(0.0, 0.2, 2.0)];
    let light = Emitter::Triangle(TriangleLight::new(vertices, Vec3::ONE).unwrap());
    let area = irradiance_estimate(&light, Vec3::ZERO, Vec3::Y, TriangleSampling::Area, 50_000);
    let solid = irradiance_estimate(&light, Vec3::ZERO, Vec3::Y, TriangleSampling::SolidAngle, 50_000);
    assert!(
        solid.standard_error < 0.5 * area.standard_error,
        "{} vs {}",
        solid.standard_error,
        area.standard_error
    );
}

#[test]
fn lights_behind_give_nothing() {
    let light = Emitter::Triangle(TriangleLight::new([Vec3::ZERO, Vec3::X, Vec3::Z], Vec3::ONE).unwrap());
    // The normal of (0, X, Z) is −y: a point above sees the back.
    let above = Vec3::new(0.2, 1.0, 0.2);
    for triangles in [TriangleSampling::Area, TriangleSampling::SolidAngle] {
        let mode = SamplingMode { triangles, ..Default::default() };
        assert!(light.sample(above, Vec2::splat(0.3), mode).is_none());
        assert_eq!(light.pdf_solid_angle(above, -Vec3::Y, Vec3::new(0.2, 0.0, 0.2), mode), 0.0);
        assert!(light.sample(-above, Vec2::splat(0.3), mode).is_some());
    }
    assert!(TriangleLight::new([Vec3::ZERO, Vec3::X, 2.0 * Vec3::X], Vec3::ONE).is_none(), "zero area");
}

#[test]
fn sphere_light_irradiance_matches_the_cap_formula() {
    // A sphere entirely above the horizon of x: E = π L sin²θmax.
    for (center, radius) in [(Vec3::new(0.0, 3.0, 0.0), 1.0f32), (Vec3::new(0.0, 50.0, 0.0), 0.05)] {
        let light = Emitter::Sphere(SphereLight { center, radius, radiance: Vec3::ONE });
        let sin2 = (radius * radius / center.length_squared()) as f64;
        let expected = std::f64::consts::PI * sin2;
        let estimate = irradiance_estimate(&light, Vec3::ZERO, Vec3::Y, TriangleSampling::Area, 100_000);
        assert!(
            (estimate.mean - expected).abs() < 4.0 * estimate.standard_error + 1e-6 * expected,
            "{center} r={radius}: {} ± {} vs {expected}",
            estimate.mean,
            estimate.standard_error
        );
        // Sampled points lie on the sphere.
        let s = light.sample(Vec3::ZERO, Vec2::new(0.7, 0.2), SamplingMode::default()).unwrap();
        assert!(((s.distance * s.direction - center).length() - radius).abs() < 1e-4 * center.length());
    }
    let inside = Emitter::Sphere(SphereLight { center: Vec3::ZERO, radius: 1.0, radiance: Vec3::ONE });
    assert!(inside.sample(Vec3::new(0.1, 0.0, 0.0), Vec2::splat(0.5), SamplingMode::default()).is_none());
}

/// A receiver at the origin with no surface: only the lights' own bounds matter.
const AT_ORIGIN: Receiver = Receiver { point: Vec3::ZERO, normal: Vec3::ZERO };

#[test]
fn selection_probability_is_part_of_the_pdf() {
    let point = Emitter::Point(PointLight { position: Vec3::Y, intensity: Vec3::splat(3.0) });
    let sphere =
        Emitter::Sphere(SphereLight { center: Vec3::new(0.0, 5.0, 0.0), radius: 0.5, radiance: Vec3::ONE });
    let powers = [point.power() as f64, sphere.power() as f64];
    let emitters = vec![point, sphere];
    let set = LightSampler::new(&emitters, LightSelection::Power, SamplingMode::default());
    let mut rng = Rng::new(1, 2);
    let mut point_count = 0;
    let n = 20_000;
    for i in 0..n {
        // Both forms of the point's value: drawn apart, and shared with the choice.
        let select = rng.next_f32();
        let point = match i % 2 {
            0 => PointValues::Drawn(rng.next_vec2()),
            _ => PointValues::SharedWithChoice { y: rng.next_f32() },
        };
        let selected = set.sample(&emitters, AT_ORIGIN, LightValues { select, point }).unwrap();
        let p_select = (powers[selected.emitter] / (powers[0] + powers[1])) as f32;
        if selected.emitter == 0 {
            point_count += 1;
            assert!(selected.sample.is_delta);
            assert!((selected.sample.pdf_solid_angle - p_select).abs() < 1e-6);
        } else {
            let s = selected.sample;
            let pdf = set.pdf_solid_angle(&emitters, 1, AT_ORIGIN, s.direction, s.distance * s.direction);
            assert!((s.pdf_solid_angle - pdf).abs() < 1e-3 * pdf);
        }
    }
    let p = powers[0] / (powers[0] + powers[1]);
    let sigma = (p * (1.0 - p) / n as f64).sqrt();
    assert!((point_count as f64 / n as f64 - p).abs() < 4.0 * sigma);
    let uniform = LightSampler::new(&emitters, LightSelection::Uniform, SamplingMode::default());
    assert_eq!(
        uniform.pdf_solid_angle(&emitters, 0, AT_ORIGIN, Vec3::Y, Vec3::Y),
        0.0,
        "a point light is never hit"
    );
}
