//! The same scene, seed and spp give bit-identical images for any thread count; the command
//! line writes the EXR, the PNG and the stats it promises.

use veach::files::image_file::read_exr;

use crate::support::common::{bundled_scene, scratch, veach};

#[test]
fn one_and_two_threads_give_bit_identical_exr_data() {
    let dir = scratch("threads");
    let scene = bundled_scene("veach-mis", &dir, 64, 40);
    // The pilot's weights too: every thread count and path must find the same ones.
    let runs = [
        ("power", "true", "independent"),
        ("optimal", "true", "sobol"),
        ("variance-aware", "false", "zsobol"),
    ];
    let runs = runs.into_iter().chain([("power", "true", "sobol"), ("power", "false", "zsobol")]);
    for (heuristic, packets, sampler) in runs {
        let mut images = Vec::new();
        for threads in ["1", "2"] {
            let out = dir.join(format!("{heuristic}-{sampler}-{packets}-t{threads}.exr"));
            let run = veach(&[
                "render",
                scene.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--spp",
                "8",
                "--threads",
                threads,
                "--heuristic",
                heuristic,
                "--packets",
                packets,
                "--sampler",
                sampler,
            ]);
            assert!(run.status.success(), "{run:?}");
            let summary = String::from_utf8_lossy(&run.stdout);
            assert!(
                summary.contains(&format!(", 1+1, {sampler}), ")),
                "the summary names the sampler: {summary}"
            );
            assert!(out.with_extension("png").is_file());
            images.push(read_exr(&out).unwrap());
        }
        let (w, h, pixels) = &images[0];
        assert_eq!((*w, *h), (64, 40));
        assert!(
            pixels.iter().any(|p| p.max_element() > 0.0),
            "{heuristic} {sampler}: the image is not black"
        );
        let bits = |pixels: &[glam::Vec3]| {
            pixels.iter().flat_map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<u32>>()
        };
        assert_eq!(bits(pixels), bits(&images[1].2), "{heuristic} {sampler}");
    }
}

#[test]
fn time_budget_renders_whole_passes_and_stats_say_so() {
    let dir = scratch("budget");
    let scene = bundled_scene("cornell-box", &dir, 32, 32);
    let out = dir.join("budget.exr");
    let stats = dir.join("stats.json");
    let run = veach(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--spp",
        "1",
        "--time-budget",
        "0.5",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{run:?}");
    let summary = String::from_utf8_lossy(&run.stdout);
    assert_eq!(summary.lines().count(), 1, "one summary line: {summary}");
    assert!(summary.contains("Msamples/s") && summary.contains("Mrays/s"), "{summary}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    let passes = json["passes"].as_u64().unwrap();
    assert!(passes >= 2, "a 0.5 s budget fits several 1-spp passes of 32 x 32: {json}");
    assert_eq!(json["spp"].as_u64().unwrap(), passes);
    assert!(json["seconds"].as_f64().unwrap() <= 0.5 + 0.25, "{json}");
    let rays = &json["rays"];
    assert_eq!(rays["camera"].as_u64().unwrap(), 32 * 32 * passes);
    assert!(rays["shadow"].as_u64().unwrap() > 0 && rays["bsdf"].as_u64().unwrap() > 0);
    assert_eq!(json["settings"]["method"], "mis");
    assert_eq!(json["settings"]["heuristic"], "power");
}

#[test]
fn metrics_command_compares_an_image_with_its_reference() {
    let dir = scratch("metrics");
    let (a, b, small) = (dir.join("a.exr"), dir.join("b.exr"), dir.join("small.exr"));
    veach::files::image_file::write_exr(&a, 2, 1, &[glam::Vec3::splat(1.0), glam::Vec3::ZERO]).unwrap();
    veach::files::image_file::write_exr(&b, 2, 1, &[glam::Vec3::splat(1.5), glam::Vec3::ZERO]).unwrap();
    veach::files::image_file::write_exr(&small, 1, 1, &[glam::Vec3::ONE]).unwrap();
    let run = veach(&["metrics", b.to_str().unwrap(), "--reference", a.to_str().unwrap()]);
    assert!(run.status.success(), "{run:?}");
    let line = String::from_utf8_lossy(&run.stdout);
    assert!(line.contains("relMSE 0.123762") && line.contains("RMSE 0.353553"), "{line}");
    let mismatch = veach(&["metrics", small.to_str().unwrap(), "--reference", a.to_str().unwrap()]);
    assert!(!mismatch.status.success());
    assert!(String::from_utf8_lossy(&mismatch.stderr).contains("does not match"));
}

#[test]
fn a_cropped_film_renders_exactly_its_window_of_the_whole_film() {
    let dir = scratch("crop");
    let scene = bundled_scene("veach-mis", &dir, 64, 40);
    let text = std::fs::read_to_string(&scene).unwrap();
    let (x0, y0, width, height) = (13usize, 7usize, 30usize, 21usize);
    let cropped =
        text.replace("height = 40", &format!("height = 40\ncrop = [{x0}, {y0}, {width}, {height}]"));
    assert_ne!(cropped, text);
    let cropped = crate::support::common::write(&dir, "cropped.toml", &cropped);
    // The pilot of optimal and variance-aware pools its pixels' neighbours, inside the crop too.
    let runs = [
        ("independent", "power"),
        ("sobol", "power"),
        ("zsobol", "power"),
        ("independent", "optimal"),
        ("zsobol", "optimal"),
        ("sobol", "variance-aware"),
    ];
    for (sampler, heuristic) in runs {
        let render = |scene: &std::path::Path, name: &str| {
            let out = dir.join(format!("{name}-{sampler}-{heuristic}.exr"));
            let args = ["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--spp", "8"];
            let run = veach(&[&args[..], &["--sampler", sampler, "--heuristic", heuristic]].concat());
            assert!(run.status.success(), "{run:?}");
            read_exr(&out).unwrap()
        };
        let (full_width, _, full) = render(&scene, "full");
        let (w, h, window) = render(&cropped, "window");
        assert_eq!((w as usize, h as usize), (width, height));
        for y in 0..height {
            for x in 0..width {
                let (a, b) = (window[y * width + x], full[(y + y0) * full_width as usize + x + x0]);
                assert_eq!(
                    a.to_array().map(f32::to_bits),
                    b.to_array().map(f32::to_bits),
                    "{sampler}, {heuristic}: ({x}, {y})"
                );
            }
        }
    }
}
