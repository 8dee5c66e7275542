//! Environment lighting against closed forms: the white furnace and a sky of two constant
//! hemispheres; and bad maps.

use glam::Vec3;
use veach::files::image_file::write_exr;
use veach::mesh::save_obj;
use veach::mesh::uv_sphere;
use veach::scene::Scene;
use veach::settings::RenderSection;
use veach::LightSelection;

use crate::support::common::{assert_within_four_sigma, every_method, pixel, render_with, scratch, write};

fn environment_table(map: &str, compensation: bool) -> String {
    format!("\n[render]\ncompensation = {compensation}\n\n[environment]\n{map}\n")
}

#[test]
fn white_furnace_gives_the_albedo_for_every_method() {
    let dir = scratch("furnace");
    let albedo = 0.7;
    // Faceted (no vertex normals): each facet sees exactly its hemisphere of the sky.
    let mut sphere = uv_sphere(Vec3::ZERO, 1.0, 800);
    sphere.normals = None;
    save_obj(&sphere, &dir.join("sphere.obj"), &Default::default()).unwrap();
    for compensation in [true, false] {
        let text = format!(
            "[camera]\neye = [0.0, 0.3, 4.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 4.0\n\n[film]\nwidth = 3\nheight = 3\n\n\
             [[material]]\nname = \"m\"\ntype = \"diffuse\"\nalbedo = [{albedo}, {albedo}, {albedo}]\n\n\
             [[mesh]]\nfile = \"sphere.obj\"\nmaterial = \"m\"\n{}",
            environment_table("radiance = [1.0, 1.0, 1.0]", compensation)
        );
        let scene = write(&dir, &format!("furnace-{compensation}.toml"), &text);
        for (index, overrides) in every_method(2_000).into_iter().enumerate() {
            let overrides = RenderSection { seed: Some(index as u64), ..overrides };
            let result = render_with(&scene, &overrides, 2);
            for (x, y) in (0..3).flat_map(|y| (0..3).map(move |x| (x, y))) {
                let estimate = pixel(&result, x, y);
                let (mean, error) = (estimate.mean.x as f64, estimate.standard_error.x as f64);
                // Diffuse × constant sky: BSDF sampling has no variance at all.
                assert!(
                    (mean - albedo).abs() <= 4.0 * error + 1e-5,
                    "compensation {compensation}, {overrides:?}, pixel ({x}, {y}): {mean} ± {error}"
                );
            }
        }
    }
}

/// An 8 × 4 map: the two upper rows `upper`, the two lower `lower`.
fn two_hemispheres(path: &std::path::Path, upper: f32, lower: f32) {
    let texels: Vec<Vec3> = (0..32).map(|i| Vec3::splat(if i < 16 { upper } else { lower })).collect();
    write_exr(path, 8, 4, &texels).unwrap();
}

#[test]
fn tilted_plane_under_two_hemispheres_matches_the_closed_form() {
    let dir = scratch("hemispheres");
    let (upper, lower, albedo) = (2.0f64, 0.5f64, 0.6f64);
    two_hemispheres(&dir.join("sky.exr"), upper as f32, lower as f32);
    // A plane through the origin whose normal leans 50° from +y toward +x.
    let tilt = 50f64.to_radians();
    let normal = Vec3::new(tilt.sin() as f32, tilt.cos() as f32, 0.0);
    let (t1, t2) = (Vec3::Z.cross(normal) * 3.0, Vec3::Z * 3.0);
    let corners = [-t1 - t2, t1 - t2, t1 + t2, -t1 + t2];
    let obj: String = corners.iter().map(|c| format!("v {} {} {}\n", c.x, c.y, c.z)).collect::<String>()
        + "f 1 2 3\nf 1 3 4\n";
    write(&dir, "plane.obj", &obj);
    let eye = normal * 2.0 + Vec3::Z * 0.5;
    let expected = albedo * (upper * (1.0 + tilt.cos()) / 2.0 + lower * (1.0 - tilt.cos()) / 2.0);
    for compensation in [true, false] {
        let text = format!(
            "[camera]\neye = [{}, {}, {}]\ntarget = [0.0, 0.0, 0.0]\nfov = 0.01\n\n[film]\nwidth = 1\nheight = 1\n\n\
             [[material]]\nname = \"m\"\ntype = \"diffuse\"\nalbedo = [{albedo}, {albedo}, {albedo}]\n\n\
             [[mesh]]\nfile = \"plane.obj\"\nmaterial = \"m\"\n{}",
            eye.x,
            eye.y,
            eye.z,
            environment_table("file = \"sky.exr\"", compensation)
        );
        let scene = write(&dir, &format!("plane-{compensation}.toml"), &text);
        for (index, overrides) in every_method(20_000).into_iter().enumerate() {
            let overrides = RenderSection { seed: Some(index as u64), ..overrides };
            let estimate = pixel(&render_with(&scene, &overrides, 2), 0, 0);
            let error = estimate.standard_error.x as f64;
            assert!(error < 0.02 * expected, "{overrides:?}: σ = {error}");
            assert_within_four_sigma(
                &estimate,
                expected,
                &format!("compensation {compensation}, {overrides:?}"),
            );
        }
    }
}

#[test]
fn environment_and_sphere_light_together_match_the_sum() {
    let dir = scratch("env-and-sphere");
    let (upper, albedo) = (1.5f64, 0.5f64);
    two_hemispheres(&dir.join("sky.exr"), upper as f32, 0.0);
    write(&dir, "plane.obj", "v -3 0 -3\nv -3 0 3\nv 3 0 3\nv 3 0 -3\nf 1 2 3\nf 1 3 4\n");
    let (center, radius, radiance) = (Vec3::new(0.8, 1.5, -0.4), 0.3f32, 40.0f64);
    let offset = center.as_dvec3();
    let sphere_irradiance = radiance * std::f64::consts::PI * (radius as f64).powi(2)
        / offset.length_squared()
        * offset.normalize().y;
    // The sphere hides part of the sky: subtract the sky it covers (the cap formula with L = upper).
    let covered = upper * std::f64::consts::PI * (radius as f64).powi(2) / offset.length_squared()
        * offset.normalize().y;
    let expected =
        albedo / std::f64::consts::PI * (std::f64::consts::PI * upper + sphere_irradiance - covered);
    let text = format!(
        "[camera]\neye = [1.0, 1.0, 1.5]\ntarget = [0.0, 0.0, 0.0]\nfov = 0.01\n\n[film]\nwidth = 1\nheight = 1\n\n\
         [[material]]\nname = \"m\"\ntype = \"diffuse\"\nalbedo = [{albedo}, {albedo}, {albedo}]\n\n\
         [[mesh]]\nfile = \"plane.obj\"\nmaterial = \"m\"\n\n\
         [[light]]\ntype = \"sphere\"\ncenter = [{}, {}, {}]\nradius = {radius}\nradiance = [{radiance}, {radiance}, {radiance}]\n\n\
         [environment]\nfile = \"sky.exr\"\n",
        center.x, center.y, center.z
    );
    let scene = write(&dir, "scene.toml", &text);
    for selection in [LightSelection::Bvh, LightSelection::Power, LightSelection::Uniform] {
        for (index, overrides) in every_method(20_000).into_iter().enumerate() {
            let overrides =
                RenderSection { seed: Some(index as u64), light_selection: Some(selection), ..overrides };
            let estimate = pixel(&render_with(&scene, &overrides, 2), 0, 0);
            assert_within_four_sigma(&estimate, expected, &format!("{overrides:?}"));
        }
    }
}

#[test]
fn bad_maps_are_clear_errors() {
    let dir = scratch("bad-maps");
    write(&dir, "plane.obj", "v -1 0 -1\nv -1 0 1\nv 1 0 1\nf 1 2 3\n");
    write(&dir, "text.exr", "this is not an EXR file\n");
    let mut nan = vec![Vec3::ONE; 32];
    nan[13] = Vec3::new(1.0, f32::NAN, 1.0);
    write_exr(&dir.join("nan.exr"), 8, 4, &nan).unwrap();
    let header = "[camera]\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\n[film]\nwidth = 4\nheight = 4\n\n[[mesh]]\nfile = \"plane.obj\"\n";
    let cases = [
        ("missing", "file = \"nowhere.exr\"", "nowhere.exr"),
        ("text", "file = \"text.exr\"", "text.exr: cannot read EXR"),
        ("nan", "file = \"nan.exr\"", "nan.exr: texel (5, 1) is"),
        ("both", "file = \"nan.exr\"\nradiance = [1.0, 1.0, 1.0]", "exactly one of"),
        ("scale", "radiance = [1.0, 1.0, 1.0]\nscale = -2.0", "scale must be"),
    ];
    for (name, table, expected) in cases {
        let path = write(&dir, &format!("{name}.toml"), &format!("{header}\n[environment]\n{table}\n"));
        let error = Scene::load(&path).err().unwrap_or_else(|| panic!("{name} loads"));
        let line = error.to_string();
        assert!(line.contains(expected) && !line.contains('\n'), "{name}: {line}");
    }
}

#[test]
fn gen_sky_puts_a_small_bright_sun_where_asked_over_a_darker_ground() {
    let dir = scratch("gen-sky");
    let path = dir.join("sky.exr");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_veach"))
        .args(["gen-sky", "-o", path.to_str().unwrap(), "--width", "256", "--sun-elevation", "30"])
        .args(["--sun-azimuth", "90", "--sun-size", "4", "--sun-radiance", "5000"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{run:?}");
    let (width, height, texels) = veach::files::image_file::read_exr(&path).unwrap();
    assert_eq!((width, height), (256, 128));
    let brightest = (0..texels.len()).max_by(|&a, &b| texels[a].x.total_cmp(&texels[b].x)).unwrap();
    let uv = glam::Vec2::new((brightest % 256) as f32 + 0.5, (brightest / 256) as f32 + 0.5)
        / glam::Vec2::new(256.0, 128.0);
    let toward = veach::light::uv_to_direction(uv);
    let sun = Vec3::new(30f32.to_radians().cos(), 30f32.to_radians().sin(), 0.0);
    assert!(toward.angle_between(sun) < 2f32.to_radians(), "brightest texel looks along {toward}");
    assert!(texels[brightest].x >= 1000.0, "the sun is thousands of times the sky");
    let sky = texels[256 * 10 + 17].x;
    let ground = texels[256 * 120 + 17].x;
    assert!(sky > 0.2 && sky < 2.0 && ground < sky, "sky {sky}, ground {ground}");
    // The sun's total: 5000 × the solid angle of a 4° disc, within the texels' resolution.
    let solid_angle = |row: usize| {
        let (v0, v1) = (row as f64 / 128.0, (row + 1) as f64 / 128.0);
        2.0 * std::f64::consts::PI / 256.0
            * ((std::f64::consts::PI * v0).cos() - (std::f64::consts::PI * v1).cos())
    };
    let sun_power: f64 = texels
        .iter()
        .enumerate()
        .filter(|(_, t)| t.x > 10.0)
        .map(|(i, t)| (t.x as f64 - 1.0) * solid_angle(i / 256))
        .sum();
    let expected = 5000.0 * 2.0 * std::f64::consts::PI * (1.0 - 2f64.to_radians().cos());
    assert!((sun_power / expected - 1.0).abs() < 0.03, "sun {sun_power} vs {expected}");
}

#[test]
fn an_rgbe_map_renders_the_bits_of_the_same_map_in_openexr() {
    let dir = scratch("rgbe-map");
    two_hemispheres(&dir.join("sky.exr"), 2.0, 0.5);
    // 2.0 = 128 / 256 · 2^(130 − 128) and 0.5 = 128 / 256 · 2^(128 − 128), in flat scanlines.
    let mut rgbe = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 8\n".to_vec();
    (0..32).for_each(|i| rgbe.extend_from_slice(&[128, 128, 128, if i < 16 { 130 } else { 128 }]));
    std::fs::write(dir.join("sky.hdr"), rgbe).unwrap();
    write(&dir, "plane.obj", "v -3 0 -3\nv -3 0 3\nv 3 0 3\nv 3 0 -3\nf 1 2 3\nf 1 3 4\n");
    let render = |map: &str| {
        let text = format!(
            "[camera]\neye = [0.5, 2.0, 0.5]\ntarget = [0.0, 0.0, 0.0]\nfov = 30.0\n\n[film]\nwidth = 4\nheight = 4\n\n\
             [[mesh]]\nfile = \"plane.obj\"\n{}",
            environment_table(&format!("file = \"{map}\""), true)
        );
        let scene = write(&dir, "scene.toml", &text);
        crate::support::common::bits(&render_with(
            &scene,
            &RenderSection { spp: Some(16), ..Default::default() },
            2,
        ))
    };
    assert_eq!(render("sky.hdr"), render("sky.exr"));
}
