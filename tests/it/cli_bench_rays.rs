//! `veach gen-mesh` and `veach bench-rays` as a user runs them.

use std::process::Output;

use crate::support::common::{scratch, veach};

fn stderr_line(output: &Output) -> String {
    let text = String::from_utf8_lossy(&output.stderr).trim_end().to_string();
    assert_eq!(text.lines().count(), 1, "one error line, got: {text}");
    text
}

#[test]
fn generated_mesh_is_benchmarked_for_every_kind_and_form() {
    let dir = scratch("bench");
    let mesh = dir.join("terrain.obj");
    let made = veach(&["gen-mesh", "terrain", "--triangles", "5000", "-o", mesh.to_str().unwrap()]);
    assert!(made.status.success(), "{made:?}");
    assert!(String::from_utf8_lossy(&made.stdout).contains("5000 triangles"));

    let out = veach(&[
        "bench-rays",
        mesh.to_str().unwrap(),
        "--threads",
        "2",
        "--image-side",
        "32",
        "--repeats",
        "1",
    ]);
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("5000 triangles") && text.contains("Embree build"), "{text}");
    assert!(text.contains("1 thr Mrays/s") && text.contains("2 thr Mrays/s"), "{text}");
    for kind in ["primary", "secondary", "shadow"] {
        for form in ["single", "packet8", "packet16", "coherent8", "coherent16"] {
            let row = text
                .lines()
                .find(|l| l.starts_with(kind) && l.split_whitespace().nth(1) == Some(form))
                .unwrap_or_else(|| panic!("no {kind} {form} row in {text}"));
            let figures: Vec<f64> = row.split_whitespace().skip(4).map(|f| f.parse().unwrap()).collect();
            assert_eq!(figures.len(), 2, "{row}");
            assert!(figures.iter().all(|&m| m > 0.0 && m.is_finite()), "{row}");
        }
    }
    // Embree 3's stream API answers the same rays as single queries do; Embree 4 has none.
    let hit_percent_of = |kind: &str, form: &str| {
        let row = text.lines().find(|l| l.starts_with(kind) && l.split_whitespace().nth(1) == Some(form));
        row.map(|row| row.split_whitespace().nth(3).unwrap().to_string())
    };
    for kind in ["primary", "secondary", "shadow"] {
        let stream = hit_percent_of(kind, "stream");
        match veach::embree::EMBREE_MAJOR {
            "3" => assert_eq!(stream, hit_percent_of(kind, "single"), "{kind} stream row in {text}"),
            _ => assert_eq!(stream, None, "no stream API in Embree 4: {text}"),
        }
    }
    // Primary rays of the framed camera mostly hit the terrain.
    let primary = text.lines().find(|l| l.starts_with("primary")).unwrap();
    let hit_percent: f64 = primary.split_whitespace().nth(3).unwrap().parse().unwrap();
    assert!(hit_percent > 50.0, "{primary}");
}

#[test]
fn bad_meshes_give_one_error_line_naming_the_file() {
    let dir = scratch("bad");
    let missing = dir.join("missing.obj");
    let broken = dir.join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    let empty = dir.join("empty.obj");
    std::fs::write(&empty, "# nothing here\nv 0 0 0\n").unwrap();
    let nan = dir.join("nan.obj");
    std::fs::write(&nan, "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    for path in [&missing, &broken, &empty, &nan] {
        let out = veach(&["bench-rays", path.to_str().unwrap(), "--image-side", "8"]);
        assert!(!out.status.success(), "{path:?} should fail");
        let line = stderr_line(&out);
        assert!(line.starts_with("veach: ") && line.contains(path.to_str().unwrap()), "{line}");
        assert!(!line.contains("panicked"), "{line}");
    }
}

#[test]
fn failed_mesh_write_leaves_no_file() {
    let dir = scratch("nowrite");
    let target = dir.join("no-such-folder").join("mesh.obj");
    let out = veach(&["gen-mesh", "terrain", "--triangles", "100", "-o", target.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(stderr_line(&out).contains("mesh.obj"));
    assert!(!target.exists());
}

#[test]
fn scene_mode_replays_the_rays_of_one_16_spp_render_pass() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/point-light/scene.toml");
    let out = veach(&["bench-rays", scene, "--scene", "--threads", "2", "--repeats", "1"]);
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    let stats_path = scratch("bench-scene").join("stats.json");
    let image = stats_path.with_file_name("out.exr");
    let render = veach(&[
        "render",
        scene,
        "--spp",
        "16",
        "-o",
        image.to_str().unwrap(),
        "--stats",
        stats_path.to_str().unwrap(),
    ]);
    assert!(render.status.success(), "{render:?}");
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats_path).unwrap()).unwrap();
    // The same rays as the render's own: one row per form, with the render's counts.
    for (kind, key) in [("primary", "camera"), ("shadow", "shadow"), ("secondary", "bsdf")] {
        let count = stats["rays"][key].as_u64().unwrap().to_string();
        let rows: Vec<&str> = text.lines().filter(|l| l.starts_with(kind)).collect();
        let forms = if veach::embree::EMBREE_MAJOR == "3" { 6 } else { 5 };
        assert_eq!(rows.len(), forms, "{kind}: {text}");
        assert!(
            rows.iter().all(|row| row.split_whitespace().nth(2) == Some(count.as_str())),
            "{kind} {count}: {text}"
        );
    }
}
