//! `one_sided = true` (Mitsuba's BSDFs outside a `twosided` wrapper): black from behind,
//! unchanged from the front; a dielectric refuses it.

use glam::Vec3;
use veach::scene::Scene;
use veach::settings::RenderSection;

use crate::support::common::{pixel, render_with, scratch, write};

fn scene(dir: &std::path::Path, one_sided: bool, eye_y: f32) -> std::path::PathBuf {
    write(dir, "floor.obj", "v -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nf 1 2 3\nf 1 3 4\n");
    // Lights on both sides of the floor, each facing it.
    write(dir, "above.obj", "v -0.5 1 -0.5\nv 0.5 1 -0.5\nv 0.5 1 0.5\nv -0.5 1 0.5\nf 1 2 3\nf 1 3 4\n");
    write(dir, "below.obj", "v -0.5 -1 -0.5\nv -0.5 -1 0.5\nv 0.5 -1 0.5\nv 0.5 -1 -0.5\nf 1 2 3\nf 1 3 4\n");
    let text = format!(
        "[camera]\neye = [0.3, {eye_y}, 0.4]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nfov = 0.01\n\n\
         [film]\nwidth = 1\nheight = 1\n\n\
         [[material]]\nname = \"white\"\ntype = \"diffuse\"\nalbedo = [0.5, 0.5, 0.5]\none_sided = {one_sided}\n\n\
         [[mesh]]\nfile = \"floor.obj\"\nmaterial = \"white\"\n\n\
         [[mesh]]\nfile = \"above.obj\"\nemission = [1, 1, 1]\n\n\
         [[mesh]]\nfile = \"below.obj\"\nemission = [1, 1, 1]\n"
    );
    write(dir, "scene.toml", &text)
}

#[test]
fn a_one_sided_material_is_black_from_behind_and_unchanged_in_front() {
    let dir = scratch("sidedness");
    let settings = RenderSection { spp: Some(64), seed: Some(3), ..Default::default() };
    let render =
        |one_sided, eye_y| pixel(&render_with(&scene(&dir, one_sided, eye_y), &settings, 2), 0, 0).mean;
    let (front_two, front_one) = (render(false, 0.8), render(true, 0.8));
    assert!(front_two.x > 0.01 && front_two == front_one, "{front_two} vs {front_one}");
    let (back_two, back_one) = (render(false, -0.8), render(true, -0.8));
    assert!(back_two.x > 0.01, "two-sided from behind: {back_two}");
    assert_eq!(back_one, Vec3::ZERO);
}

#[test]
fn a_one_sided_dielectric_is_refused_with_its_line() {
    let dir = scratch("sidedness-glass");
    let path = scene(&dir, true, 0.8);
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("type = \"diffuse\"\nalbedo = [0.5, 0.5, 0.5]", "type = \"dielectric\"");
    std::fs::write(&path, text).unwrap();
    let error = Scene::load(&path).err().expect("refused").to_string();
    assert!(error.contains("scene.toml:14") && error.contains("one_sided"), "{error}");
}
