//! Spot and directional lights on a diffuse floor, against their closed forms: a pixel is
//! ρ/π · I · falloff(θ) · cos θ / d² under a spot and ρ/π · E · cos θ under a directional
//! light, exactly under every estimator that samples lights (each sample sees the same value),
//! and black under BSDF sampling alone, which cannot find a delta light.

use glam::DVec3;
use veach::settings::Method;
use veach::settings::RenderSection;

use crate::support::common::{assert_within_four_sigma, every_method, pixel, render_with, scratch, write};

const ALBEDO: f64 = 0.5;

/// One pixel looking straight at `point` on the floor y = 0, with `light` above it.
fn scene(dir: &std::path::Path, point: DVec3, light: &str) -> std::path::PathBuf {
    write(dir, "floor.obj", "v -4 0 -4\nv -4 0 4\nv 4 0 4\nv 4 0 -4\nf 1 2 3\nf 1 3 4\n");
    let text = format!(
        "[camera]\neye = [{}, 0.9, {}]\ntarget = [{}, 0.0, {}]\nup = [0.0, 0.0, 1.0]\nfov = 0.01\n\n\
         [film]\nwidth = 1\nheight = 1\n\n\
         [[material]]\nname = \"floor\"\ntype = \"diffuse\"\nalbedo = [{ALBEDO}, {ALBEDO}, {ALBEDO}]\n\n\
         [[mesh]]\nfile = \"floor.obj\"\nmaterial = \"floor\"\n\n{light}",
        point.x + 0.3,
        point.z + 0.2,
        point.x,
        point.z
    );
    write(dir, "scene.toml", &text)
}

/// Every estimator gives `expected` (the pixel's footprint is 10⁻⁴ rad wide, so the light
/// varies across it by far less than the tolerance); BSDF sampling alone gives black.
fn assert_every_method(scene: &std::path::Path, expected: f64, what: &str) {
    for overrides in every_method(8) {
        let wanted = if overrides.method == Some(Method::Bsdf) { 0.0 } else { expected };
        if overrides.method == Some(Method::OneSample) {
            let overrides = RenderSection { spp: Some(4000), ..overrides };
            assert_within_four_sigma(&pixel(&render_with(scene, &overrides, 2), 0, 0), wanted, what);
            continue;
        }
        let mean = pixel(&render_with(scene, &overrides, 2), 0, 0).mean.x as f64;
        assert!((mean - wanted).abs() <= 1e-3 * expected, "{what}, {overrides:?}: {mean}, expected {wanted}");
    }
}

#[test]
fn a_spot_lights_its_beam_fully_ramps_linearly_in_angle_and_stops_at_its_cutoff() {
    let dir = scratch("delta-spot");
    let (height, intensity) = (2.0f64, 3.0f64);
    let light = format!(
        "[[light]]\ntype = \"spot\"\nposition = [0.0, {height}, 0.0]\ndirection = [0.0, -1.0, 0.0]\n\
         intensity = [{intensity}, {intensity}, {intensity}]\ncutoff_angle = 30.0\nbeam_width = 20.0\n"
    );
    // θ from the axis, and the falloff Mitsuba's spot gives there.
    for (degrees, falloff) in [(0.0f64, 1.0), (10.0, 1.0), (25.0, 0.5), (28.0, 0.2), (35.0, 0.0)] {
        let x = height * degrees.to_radians().tan();
        let distance2 = height * height + x * x;
        let cos_theta = height / distance2.sqrt();
        let expected = ALBEDO / std::f64::consts::PI * intensity * falloff * cos_theta / distance2;
        let path = scene(&dir, DVec3::new(x, 0.0, 0.0), &light);
        if falloff == 0.0 {
            let mean = pixel(&render_with(&path, &RenderSection::default(), 2), 0, 0).mean.x;
            assert_eq!(mean, 0.0, "past the cutoff");
            continue;
        }
        assert_every_method(&path, expected, &format!("{degrees}°"));
    }
}

#[test]
fn a_directional_light_gives_its_irradiance_times_the_cosine_and_a_roof_shadows_it() {
    let dir = scratch("delta-directional");
    let travel = DVec3::new(1.0, -2.0, 0.5);
    let irradiance = 2.0f64;
    let light = format!(
        "[[light]]\ntype = \"directional\"\ndirection = [{}, {}, {}]\nirradiance = [{irradiance}, {irradiance}, {irradiance}]\n",
        travel.x, travel.y, travel.z
    );
    let cos_theta = -travel.normalize().y;
    let expected = ALBEDO / std::f64::consts::PI * irradiance * cos_theta;
    assert_every_method(&scene(&dir, DVec3::new(0.5, 0.0, -0.5), &light), expected, "directional");
    // A roof at y = 1 over x, z in [−3, 0]: the floor's origin looks up-light through it.
    write(&dir, "roof.obj", "v -3 1 -3\nv 0 1 -3\nv 0 1 0\nv -3 1 0\nf 1 2 3\nf 1 3 4\n");
    let roofed = light + "\n[[mesh]]\nfile = \"roof.obj\"\n";
    let shadowed =
        pixel(&render_with(&scene(&dir, DVec3::ZERO, &roofed), &RenderSection::default(), 2), 0, 0);
    assert_eq!(shadowed.mean.x, 0.0, "under the roof");
}
