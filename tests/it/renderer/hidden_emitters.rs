//! `hide_emitters`: the camera sees through an emissive quad to the floor behind it, shaded as
//! if the quad were not in view (ρ/π · I cos θ / d² under a point light), and black where it
//! would see the environment; without it, the quad's radiance and the environment's.

use veach::settings::RenderSection;

use crate::support::common::{pixel, render_with, scratch, write};

const ALBEDO: f32 = 0.5;
const INTENSITY: f32 = 3.0;
const RADIANCE: f32 = 7.0;

/// One pixel straight down at the floor's origin through an emissive quad at y = 0.5 that
/// faces the camera; a point light at (1, 1, 0) lights the floor.
fn scene(dir: &std::path::Path, target_z: f32, environment: &str) -> std::path::PathBuf {
    write(dir, "floor.obj", "v -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nf 1 2 3\nf 1 3 4\n");
    write(
        dir,
        "quad.obj",
        "v -0.1 0.5 -0.1\nv -0.1 0.5 0.1\nv 0.1 0.5 0.1\nv 0.1 0.5 -0.1\nf 1 2 3\nf 1 3 4\n",
    );
    let text = format!(
        "[camera]\neye = [0.0, 2.0, 0.0]\ntarget = [0.0, 0.0, {target_z}]\nup = [0.0, 0.0, 1.0]\nfov = 0.01\n\n\
         [film]\nwidth = 1\nheight = 1\n\n{environment}\n\
         [[material]]\nname = \"floor\"\ntype = \"diffuse\"\nalbedo = [{ALBEDO}, {ALBEDO}, {ALBEDO}]\n\n\
         [[mesh]]\nfile = \"floor.obj\"\nmaterial = \"floor\"\n\n\
         [[mesh]]\nfile = \"quad.obj\"\nemission = [{RADIANCE}, {RADIANCE}, {RADIANCE}]\n\n\
         [[light]]\ntype = \"point\"\nposition = [1.0, 1.0, 0.0]\nintensity = [{INTENSITY}, {INTENSITY}, {INTENSITY}]\n"
    );
    write(dir, "scene.toml", &text)
}

const SPP: u64 = 4;

/// The pixel's red and the camera rays traced for it.
fn red_and_camera_rays(scene: &std::path::Path, hide_emitters: bool) -> (f32, u64) {
    let overrides =
        RenderSection { hide_emitters: Some(hide_emitters), spp: Some(SPP as u32), ..Default::default() };
    let result = render_with(scene, &overrides, 2);
    (pixel(&result, 0, 0).mean.x, result.rays.camera)
}

fn red(scene: &std::path::Path, hide_emitters: bool) -> f32 {
    red_and_camera_rays(scene, hide_emitters).0
}

#[test]
fn hidden_emitters_let_the_camera_see_what_is_behind_them_and_not_the_environment() {
    let dir = scratch("hidden-emitters");
    let through_quad = scene(&dir, 0.0, "");
    assert_eq!(red(&through_quad, false), RADIANCE, "the quad, seen");
    let expected = ALBEDO / std::f32::consts::PI * INTENSITY * (1.0 / 2f32.sqrt()) / 2.0;
    let (floor, camera_rays) = red_and_camera_rays(&through_quad, true);
    assert_eq!(camera_rays, 2 * SPP, "each sample's ray, and once more past the quad");
    assert!(
        (floor - expected).abs() < 1e-3 * expected,
        "the floor behind the quad: {floor}, expected {expected}"
    );
    // Looking past the floor's edge, at the sky.
    let sky = scene(&dir, 40.0, "[environment]\nradiance = [0.25, 0.25, 0.25]\n");
    assert_eq!(red(&sky, false), 0.25);
    assert_eq!(red(&sky, true), 0.0);
}
