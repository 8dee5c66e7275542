//! Bad input gives one error line naming the file (and line), a non-zero exit, no panic and
//! no output file. Hostile geometry gives no NaN.

use std::path::Path;
use std::process::Command;

use veach::settings::Method;
use veach::settings::RenderSection;

use crate::support::common::{assert_all_finite, render_with, scratch, write};

const GOOD_HEADER: &str = "[camera]\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\n[film]\nwidth = 8\nheight = 8\n";
const TRIANGLE: &str = "v -1 0 -1\nv -1 0 1\nv 1 0 1\nf 1 2 3\n";

/// Runs `veach render` on `scene` and returns its single stderr line.
fn render_error(scene: &Path) -> String {
    let out = scene.with_extension("exr");
    let run = Command::new(env!("CARGO_BIN_EXE_veach"))
        .args(["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!run.status.success(), "{scene:?} should fail");
    assert!(!out.exists() && !out.with_extension("png").exists(), "no output on failure");
    let stderr = String::from_utf8_lossy(&run.stderr).trim_end().to_string();
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(stderr.starts_with("veach: ") && !stderr.contains("panicked"), "{stderr}");
    stderr
}

#[test]
fn each_kind_of_bad_scene_names_its_file_and_line() {
    let dir = scratch("bad");
    write(&dir, "tri.obj", TRIANGLE);
    write(&dir, "broken.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n");
    write(&dir, "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    let cases: Vec<(&str, String, &str)> = vec![
        ("syntax", format!("{GOOD_HEADER}\n[render\nspp = 4\n"), ":10:"),
        ("unknown-key", format!("{GOOD_HEADER}\n[render]\nspp = 4\nsamples = 3\n"), ":12:"),
        ("bad-value", format!("{GOOD_HEADER}\n[render]\nmethod = \"best\"\n"), ":11:"),
        ("no-material", format!("{GOOD_HEADER}\n[[mesh]]\nfile = \"tri.obj\"\nmaterial = \"gold\"\n"), "gold"),
        ("broken-obj", format!("{GOOD_HEADER}\n[[mesh]]\nfile = \"broken.obj\"\n"), "broken.obj:5:"),
        ("missing-obj", format!("{GOOD_HEADER}\n[[mesh]]\nfile = \"nowhere.obj\"\n"), "nowhere.obj"),
        ("zero-area", format!("{GOOD_HEADER}\n[[mesh]]\nfile = \"flat.obj\"\nemission = [1.0, 1.0, 1.0]\n"), "zero area"),
        (
            "zero-radius",
            format!("{GOOD_HEADER}\n[[mesh]]\nfile = \"tri.obj\"\n\n[[light]]\ntype = \"sphere\"\ncenter = [0.0, 1.0, 0.0]\nradius = 0.0\nradiance = [1.0, 1.0, 1.0]\n"),
            ":16:",
        ),
        ("fov", GOOD_HEADER.replace("fov = 40.0", "fov = 0.0"), ":4:"),
        ("huge-film", GOOD_HEADER.replace("width = 8\nheight = 8", "width = 20000\nheight = 20000"), ":7:"),
    ];
    for (name, text, expected) in cases {
        let path = write(&dir, &format!("{name}.toml"), &text);
        let line = render_error(&path);
        assert!(line.contains(expected), "{name}: {line}");
        let names_file = line.contains(&format!("{name}.toml")) || line.contains(".obj");
        assert!(names_file, "{name}: {line}");
    }
    let missing = render_error(&dir.join("absent.toml"));
    assert!(missing.contains("absent.toml"), "{missing}");
}

#[test]
fn grazing_lights_lights_behind_and_back_faces_give_no_nan() {
    let dir = scratch("hostile");
    write(&dir, "plane.obj", "v -2 0 -2\nv -2 0 2\nv 2 0 2\nv 2 0 -2\nf 1 2 3\nf 1 3 4\n");
    // A plate seen from behind, a quad light below the plane facing away from it.
    write(&dir, "plate.obj", "v -0.5 0.2 0.5\nv 0.5 0.2 0.5\nv 0.5 0.8 0.0\nf 1 2 3\n");
    write(&dir, "under.obj", "v -1 -0.5 -1\nv -1 -0.5 1\nv 1 -0.5 1\nf 1 2 3\n");
    let text = format!(
        "{}\n[[material]]\nname = \"m\"\ntype = \"ward\"\ndiffuse = [0.3, 0.3, 0.3]\nspecular = [0.5, 0.5, 0.5]\nalpha = 0.01\n\n\
         [[material]]\nname = \"g\"\ntype = \"ggx\"\nreflectance = [1.0, 1.0, 1.0]\nalpha = 0.001\n\n\
         [[mesh]]\nfile = \"plane.obj\"\nmaterial = \"m\"\n\n[[mesh]]\nfile = \"plate.obj\"\nmaterial = \"g\"\n\n\
         [[mesh]]\nfile = \"under.obj\"\nemission = [5.0, 5.0, 5.0]\n\n\
         [[light]]\ntype = \"sphere\"\ncenter = [3.0, 0.05, 0.0]\nradius = 0.1\nradiance = [50.0, 50.0, 50.0]\n\n\
         [[light]]\ntype = \"point\"\nposition = [-3.0, 0.0, 0.0]\nintensity = [10.0, 10.0, 10.0]\n",
        GOOD_HEADER.replace("width = 8\nheight = 8", "width = 24\nheight = 24")
    );
    let scene = write(&dir, "hostile.toml", &text);
    for method in [Method::Bsdf, Method::Light, Method::Mis, Method::OneSample] {
        let overrides = RenderSection { method: Some(method), spp: Some(16), ..Default::default() };
        let result = render_with(&scene, &overrides, 2);
        assert_all_finite(&result, &format!("{method:?}"), false);
    }
}
