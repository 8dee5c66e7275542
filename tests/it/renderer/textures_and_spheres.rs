//! Textured colours and reflecting spheres against Lambert's polygon formula: a diffuse
//! floor's pixel is albedo(u, v) / π · E for the albedo its texture gives there (a
//! checkerboard's square, a PNG texel decoded from sRGB), and the top of a diffuse sphere
//! under a quad light sees the quad's full irradiance.

use glam::DVec3;
use veach::files::image_file::rgb8_png_bytes;
use veach::settings::RenderSection;
use veach::texture::srgb_to_linear;

use crate::support::common::{assert_within_four_sigma, pixel, render_with, scratch, write};
use crate::support::lambert::polygon_irradiance;

const RADIANCE: f64 = 2.0;
const LIGHT: [[f64; 3]; 4] = [[-0.5, 1.0, -0.5], [0.5, 1.0, -0.5], [0.5, 1.0, 0.5], [-0.5, 1.0, 0.5]];

fn light_obj() -> String {
    let v: String = LIGHT.iter().map(|p| format!("v {} {} {}\n", p[0], p[1], p[2])).collect();
    v + "f 1 2 3\nf 1 3 4\n"
}

/// The diffuse radiance at `point` (normal +y) for `albedo`, lit by the quad.
fn expected(point: DVec3, albedo: f64) -> f64 {
    let polygon: Vec<DVec3> = LIGHT.iter().map(|p| DVec3::from_array(*p)).collect();
    albedo / std::f64::consts::PI * RADIANCE * polygon_irradiance(point, DVec3::Y, &polygon)
}

fn scene(dir: &std::path::Path, target: [f32; 3], texture: &str, extra: &str) -> std::path::PathBuf {
    write(dir, "light.obj", &light_obj());
    // The floor's barycentric (u, v), as Mitsuba gives a mesh without texture coordinates:
    // u = (z + 1) / 2 and v = (x + 1) / 2 on its one triangle (x + z ≤ 0).
    write(dir, "floor.obj", "v -1 0 -1\nv 1 0 -1\nv -1 0 1\nf 1 3 2\n");
    let text = format!(
        "[camera]\neye = [{}, 0.9, {}]\ntarget = {target:?}\nup = [0.0, 0.0, 1.0]\nfov = 0.01\n\n\
         [film]\nwidth = 1\nheight = 1\n\n{texture}\n\
         [[material]]\nname = \"floor\"\ntype = \"diffuse\"\nalbedo_texture = \"t\"\n\n\
         [[mesh]]\nfile = \"floor.obj\"\nmaterial = \"floor\"\n\n\
         [[mesh]]\nfile = \"light.obj\"\nemission = [{RADIANCE}, {RADIANCE}, {RADIANCE}]\n{extra}",
        target[0] + 0.6,
        target[2] + 0.4
    );
    write(dir, "scene.toml", &text)
}

fn render(scene: &std::path::Path, seed: u64) -> crate::support::common::PixelEstimate {
    let settings = RenderSection { spp: Some(20_000), seed: Some(seed), ..Default::default() };
    pixel(&render_with(scene, &settings, 2), 0, 0)
}

#[test]
fn a_checkerboard_gives_each_square_its_colour() {
    let dir = scratch("texture-checkerboard");
    let texture = "[[texture]]\nname = \"t\"\ntype = \"checkerboard\"\ncolor0 = [0.8, 0.8, 0.8]\n\
                   color1 = [0.2, 0.2, 0.2]\nto_uv = [2.0, 0.0, 0.0, 0.0, 2.0, 0.0]\n";
    // (u, v) doubled by to_uv is (z + 1, x + 1): colour0 where both fractions lie on the same
    // side of one half.
    for (target, albedo) in [([-0.1f32, 0.0, -0.1], 0.8), ([0.1, 0.0, -0.2], 0.2), ([-0.3, 0.0, -0.3], 0.8)] {
        let estimate = render(&scene(&dir, target, texture, ""), 7);
        let point = DVec3::new(target[0] as f64, 0.0, target[2] as f64);
        assert_within_four_sigma(&estimate, expected(point, albedo), &format!("{target:?}"));
    }
}

#[test]
fn a_png_texel_is_decoded_from_srgb_and_looked_up_nearest() {
    let dir = scratch("texture-png");
    // 2 × 1 texels: u < 0.5 (z < 0) reads the first, 64 in sRGB; the second, 200.
    std::fs::write(dir.join("t.png"), rgb8_png_bytes(2, 1, &[64, 64, 64, 200, 200, 200]).unwrap()).unwrap();
    let texture = "[[texture]]\nname = \"t\"\ntype = \"bitmap\"\nfile = \"t.png\"\nfilter = \"nearest\"\n";
    for (target, byte) in [([-0.4f32, 0.0, -0.2], 64.0f32), ([-0.4, 0.0, 0.3], 200.0)] {
        let estimate = render(&scene(&dir, target, texture, ""), 9);
        let point = DVec3::new(target[0] as f64, 0.0, target[2] as f64);
        let albedo = srgb_to_linear(byte / 255.0) as f64;
        assert_within_four_sigma(&estimate, expected(point, albedo), &format!("texel {byte}"));
    }
    // Read raw, the same byte is the albedo itself.
    let raw = texture.replace("filter", "raw = true\nfilter");
    let estimate = render(&scene(&dir, [-0.4, 0.0, -0.2], &raw, ""), 9);
    assert_within_four_sigma(&estimate, expected(DVec3::new(-0.4, 0.0, -0.2), 64.0 / 255.0), "raw");
}

#[test]
fn the_top_of_a_diffuse_sphere_sees_the_whole_light_and_its_shadow_darkens_the_floor() {
    let dir = scratch("sphere-surface");
    let texture = "[[texture]]\nname = \"t\"\ntype = \"checkerboard\"\ncolor0 = [0.5, 0.5, 0.5]\ncolor1 = [0.5, 0.5, 0.5]\n";
    let sphere = "\n[[material]]\nname = \"white\"\ntype = \"diffuse\"\nalbedo = [0.6, 0.6, 0.6]\n\n\
                  [[sphere]]\ncenter = [0.0, 0.3, 0.0]\nradius = 0.2\nmaterial = \"white\"\n";
    let top = DVec3::new(0.0, 0.5, 0.0);
    let estimate = render(&scene(&dir, [0.0, 0.5, 0.0], texture, sphere), 11);
    assert_within_four_sigma(&estimate, expected(top, 0.6), "the sphere's top");
    // Straight below the sphere, the floor sees the light around the sphere's disc only.
    let shadowed = render(&scene(&dir, [0.0, 0.0, 0.0], texture, sphere), 12).mean.x as f64;
    let unshadowed = expected(DVec3::ZERO, 0.5);
    assert!(shadowed < 0.8 * unshadowed && shadowed > 0.0, "{shadowed} vs {unshadowed}");
}
