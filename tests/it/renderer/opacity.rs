//! Opacity (Mitsuba's `mask`) against Lambert's polygon formula: an occluder of opacity α
//! between a floor point and half of a quad light leaves E = E_open + (1 − α) E_covered, with
//! the cut-out decided per ray; exactly at α = 0 and 1, within 4σ between, on the packet and
//! the scalar paths. The camera sees through a cut-out surface to the floor behind it.

use glam::DVec3;
use veach::settings::RenderSection;

use crate::support::common::{assert_within_four_sigma, pixel, render_with, scratch, write};
use crate::support::lambert::polygon_irradiance;

const RADIANCE: f64 = 2.0;
const ALBEDO: f64 = 0.5;

/// The floor's origin under a quad light at y = 1; an occluder at y = 0.5 over x > 0 hides
/// the light's x > 0 half from it.
fn scene(dir: &std::path::Path, opacity: &str, eye: [f32; 3]) -> std::path::PathBuf {
    write(dir, "floor.obj", "v -2 0 -2\nv -2 0 2\nv 2 0 2\nv 2 0 -2\nf 1 2 3\nf 1 3 4\n");
    write(dir, "light.obj", "v -0.5 1 -0.5\nv 0.5 1 -0.5\nv 0.5 1 0.5\nv -0.5 1 0.5\nf 1 2 3\nf 1 3 4\n");
    write(dir, "occluder.obj", "v 0 0.5 -2\nv 0 0.5 2\nv 2 0.5 2\nv 2 0.5 -2\nf 1 2 3\nf 1 3 4\n");
    let text = format!(
        "[camera]\neye = {eye:?}\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nfov = 0.01\n\n\
         [film]\nwidth = 1\nheight = 1\n\n\
         [[material]]\nname = \"floor\"\ntype = \"diffuse\"\nalbedo = [{ALBEDO}, {ALBEDO}, {ALBEDO}]\n\n\
         [[material]]\nname = \"leaf\"\ntype = \"diffuse\"\nalbedo = [0.5, 0.5, 0.5]\n{opacity}\n\n\
         [[mesh]]\nfile = \"floor.obj\"\nmaterial = \"floor\"\n\n\
         [[mesh]]\nfile = \"occluder.obj\"\nmaterial = \"leaf\"\n\n\
         [[mesh]]\nfile = \"light.obj\"\nemission = [{RADIANCE}, {RADIANCE}, {RADIANCE}]\n"
    );
    write(dir, "scene.toml", &text)
}

/// The floor origin's radiance when the light's covered half passes `transmitted` of its light.
fn expected(transmitted: f64) -> f64 {
    let half = |x0: f64, x1: f64| {
        let corners = [[x0, 1.0, -0.5], [x1, 1.0, -0.5], [x1, 1.0, 0.5], [x0, 1.0, 0.5]];
        let polygon: Vec<DVec3> = corners.iter().map(|p| DVec3::from_array(*p)).collect();
        polygon_irradiance(DVec3::ZERO, DVec3::Y, &polygon)
    };
    ALBEDO / std::f64::consts::PI * RADIANCE * (half(-0.5, 0.0) + transmitted * half(0.0, 0.5))
}

#[test]
fn an_occluder_passes_one_minus_its_opacity_of_the_light_on_every_path() {
    let dir = scratch("opacity-occluder");
    // Seen from x < 0, the camera's own ray misses the occluder.
    let eye = [-0.3, 0.9, 0.2];
    for packets in [true, false] {
        for (opacity, spp) in [(0.0f64, 4000), (1.0, 4000), (0.25, 20_000)] {
            let path = scene(&dir, &format!("opacity = {opacity:?}"), eye);
            let settings =
                RenderSection { spp: Some(spp), seed: Some(3), packets: Some(packets), ..Default::default() };
            let estimate = pixel(&render_with(&path, &settings, 2), 0, 0);
            assert_within_four_sigma(
                &estimate,
                expected(1.0 - opacity),
                &format!("opacity {opacity}, packets {packets}"),
            );
        }
    }
}

#[test]
fn the_camera_sees_through_a_cut_out_surface_and_a_texture_sets_the_opacity() {
    let dir = scratch("opacity-camera");
    // Seen from x > 0, the camera's ray crosses the occluder, which a black checkerboard (its
    // luminance 0) cuts out wholly: the floor behind it and its shadow as for opacity 0.
    let texture = "opacity_texture = \"clear\"\n\n[[texture]]\nname = \"clear\"\ntype = \"checkerboard\"\n\
                   color0 = [0.0, 0.0, 0.0]\ncolor1 = [0.0, 0.0, 0.0]\n";
    let path = scene(&dir, texture, [0.3, 0.9, 0.2]);
    let settings = RenderSection { spp: Some(4000), seed: Some(5), ..Default::default() };
    let estimate = pixel(&render_with(&path, &settings, 2), 0, 0);
    assert_within_four_sigma(&estimate, expected(1.0), "through the cut-out occluder");
}
