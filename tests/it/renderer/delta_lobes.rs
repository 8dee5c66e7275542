//! Delta lobes end to end: a mirror and a thin glass sheet are reached by BSDF sampling alone,
//! every multi-sample MIS heuristic gives those samples weight 1 (a mirror's pixel is exact), light sampling alone finds nothing there,
//! and glass blocks shadow rays (Mitsuba's `direct`). A plastic's diffuse base and mirror coat
//! together match a quadrature of its BSDF over the light.

use glam::{DVec3, Vec3};
use veach::bsdf::{Material, Plastic};
use veach::settings::Method;
use veach::settings::RenderSection;

use crate::support::common::{assert_within_four_sigma, every_method, pixel, render_with, scratch, write};

const RADIANCE: f64 = 2.0;

fn camera(eye: [f32; 3], target: [f32; 3]) -> String {
    format!(
        "[camera]\neye = {eye:?}\ntarget = {target:?}\nup = [0.0, 1.0, 0.0]\nfov = 0.01\n\n\
         [film]\nwidth = 1\nheight = 1\n\n"
    )
}

fn emitter(file: &str) -> String {
    format!("[[mesh]]\nfile = \"{file}\"\nemission = [{RADIANCE}, {RADIANCE}, {RADIANCE}]\n\n")
}

/// The floor y = 0 (facing +y) and a light above it at y = 1 around (1, 1, 0), facing down.
fn floor_and_light(dir: &std::path::Path) {
    write(dir, "floor.obj", "v -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nf 1 2 3\nf 1 3 4\n");
    write(dir, "light.obj", "v 0.5 1 -0.5\nv 1.5 1 -0.5\nv 1.5 1 0.5\nv 0.5 1 0.5\nf 1 2 3\nf 1 3 4\n");
}

#[test]
fn a_mirror_shows_the_light_exactly_under_every_heuristic_and_nothing_to_light_sampling() {
    let dir = scratch("delta-mirror");
    floor_and_light(&dir);
    // The camera sees the floor's origin at 45°; the mirrored ray meets the light at (1, 1, 0).
    let text = camera([-1.5, 1.5, 0.0], [0.0, 0.0, 0.0])
        + "[[material]]\nname = \"mirror\"\ntype = \"conductor\"\nreflectance = [0.8, 0.8, 0.8]\n\n"
        + "[[mesh]]\nfile = \"floor.obj\"\nmaterial = \"mirror\"\n\n"
        + &emitter("light.obj");
    let scene = write(&dir, "scene.toml", &text);
    for overrides in every_method(16) {
        let expected = if overrides.method == Some(Method::Light) { 0.0 } else { 0.8 * RADIANCE };
        if overrides.method == Some(Method::OneSample) {
            // Each draw picks a technique at random: only its mean is exact.
            let overrides = RenderSection { spp: Some(4000), ..overrides };
            let estimate = pixel(&render_with(&scene, &overrides, 2), 0, 0);
            assert_within_four_sigma(&estimate, expected, "one-sample");
            continue;
        }
        let estimate = pixel(&render_with(&scene, &overrides, 2), 0, 0);
        let mean = estimate.mean.x as f64;
        assert!((mean - expected).abs() <= 1e-5 * RADIANCE, "{overrides:?}: {mean}, expected {expected}");
    }
}

/// F at normal incidence for η = 1.5, and a thin sheet's two faces together.
fn thin_sheet_transmittance() -> f64 {
    let f = (0.5f64 / 2.5).powi(2);
    1.0 - 2.0 * f / (1.0 + f)
}

#[test]
fn a_thin_glass_sheet_passes_the_light_behind_it_and_shadows_what_it_covers() {
    let dir = scratch("delta-sheet");
    write(&dir, "sheet.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n");
    write(&dir, "behind.obj", "v -1 -1 1\nv -1 1 1\nv 1 1 1\nv 1 -1 1\nf 1 2 3\nf 1 3 4\n");
    let glass = "[[material]]\nname = \"glass\"\ntype = \"thindielectric\"\nior = 1.5\n\n\
                 [[mesh]]\nfile = \"sheet.obj\"\nmaterial = \"glass\"\n\n";
    let text = camera([0.0, 0.0, -2.0], [0.0, 0.0, 0.0]) + glass + &emitter("behind.obj");
    let scene = write(&dir, "scene.toml", &text);
    let expected = thin_sheet_transmittance() * RADIANCE;
    for overrides in every_method(4000) {
        let estimate = pixel(&render_with(&scene, &overrides, 2), 0, 0);
        if overrides.method == Some(Method::Light) {
            assert_eq!(estimate.mean.x, 0.0, "light sampling cannot find a delta lobe");
        } else {
            assert_within_four_sigma(&estimate, expected, &format!("{overrides:?}"));
        }
    }

    // A diffuse floor under the sheet, lit only through it: Mitsuba's `direct` sees no light
    // through glass, by either technique.
    let dir = scratch("delta-shadow");
    floor_and_light(&dir);
    write(&dir, "cover.obj", "v -2 0.5 -2\nv -2 0.5 2\nv 2 0.5 2\nv 2 0.5 -2\nf 1 2 3\nf 1 3 4\n");
    let text = camera([0.0, 0.3, -0.8], [0.6, 0.0, 0.0])
        + "[[material]]\nname = \"white\"\ntype = \"diffuse\"\nalbedo = [0.7, 0.7, 0.7]\n\n"
        + "[[mesh]]\nfile = \"floor.obj\"\nmaterial = \"white\"\n\n"
        + &glass.replace("sheet.obj", "cover.obj")
        + &emitter("light.obj");
    let scene = write(&dir, "scene.toml", &text);
    for overrides in every_method(64) {
        let estimate = pixel(&render_with(&scene, &overrides, 2), 0, 0);
        assert_eq!(estimate.mean, Vec3::ZERO, "{overrides:?}: light reached the floor through glass");
    }
}

/// ∫ f(ωo, ωi) Le cos θi cos θl / r² dA over the light, by the midpoint rule.
fn through_quadrature(material: &Material, point: DVec3, eye: DVec3, corners: [DVec3; 2], y: f64) -> f64 {
    let n = 600;
    let wo = (eye - point).normalize();
    let (low, high) = (corners[0], corners[1]);
    let cell = (high.x - low.x) * (high.z - low.z) / (n * n) as f64;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let x = low.x + (i as f64 + 0.5) / n as f64 * (high.x - low.x);
            let z = low.z + (j as f64 + 0.5) / n as f64 * (high.z - low.z);
            let offset = DVec3::new(x, y, z) - point;
            let (r2, wi) = (offset.length_squared(), offset.normalize());
            // The floor's frame is the world's with y up: local (x, z, y) … only cosines and
            // the angle between the directions matter to an isotropic material.
            let local = |w: DVec3| Vec3::new(w.x as f32, w.z as f32, w.y as f32);
            let f = material.eval(local(wo), local(wi)).x as f64;
            sum += f * RADIANCE * wi.y * wi.y / r2 * cell;
        }
    }
    sum
}

#[test]
fn a_plastic_floor_matches_the_quadrature_of_its_bsdf_under_every_estimator() {
    let dir = scratch("delta-plastic");
    write(&dir, "floor.obj", "v -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nf 1 2 3\nf 1 3 4\n");
    // The light at y = 1 over x in [-0.5, 0.5], z in [-0.3, 0.4], facing down.
    write(&dir, "light.obj", "v -0.5 1 -0.3\nv 0.5 1 -0.3\nv 0.5 1 0.4\nv -0.5 1 0.4\nf 1 2 3\nf 1 3 4\n");
    let (point, eye) = (DVec3::new(0.2, 0.0, 0.1), DVec3::new(1.7, 1.0, 1.6));
    let text = camera(eye.as_vec3().to_array(), point.as_vec3().to_array())
        + "[[material]]\nname = \"plastic\"\ntype = \"plastic\"\ndiffuse = [0.6, 0.6, 0.6]\nior = 1.5\n\n"
        + "[[mesh]]\nfile = \"floor.obj\"\nmaterial = \"plastic\"\n\n"
        + &emitter("light.obj");
    let scene = write(&dir, "scene.toml", &text);
    let material = Material::Plastic(Plastic::new(Vec3::splat(0.6), Vec3::ONE, 1.5, false));
    let corners = [DVec3::new(-0.5, 1.0, -0.3), DVec3::new(0.5, 1.0, 0.4)];
    // The coat's mirror direction misses the light: the base alone lights the pixel.
    let expected = through_quadrature(&material, point, eye, corners, 1.0);
    for (index, overrides) in every_method(20_000).into_iter().enumerate() {
        let overrides = RenderSection { seed: Some(index as u64), ..overrides };
        let estimate = pixel(&render_with(&scene, &overrides, 2), 0, 0);
        assert!(estimate.standard_error.x > 0.0, "{overrides:?}");
        assert_within_four_sigma(&estimate, expected, &format!("{overrides:?}"));
    }
}
