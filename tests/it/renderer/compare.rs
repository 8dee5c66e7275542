//! `veach compare` as a library and as a command: relMSE falls as 1/spp, each failure regime
//! has the expected winner, and the report folder holds what it promises.

use std::path::Path;

use veach::scene::Scene;

use veach::compare::{
    compare, write_report, Budget, CompareOptions, Comparison, Configuration, ReferenceSource,
};

use crate::support::common::{bundled_scene, scratch};

fn run(
    scene: &str,
    width: u32,
    height: u32,
    methods: &str,
    spp: &[u32],
    reference_spp: u32,
    runs: usize,
) -> Comparison {
    let dir = scratch(&format!("compare-{scene}"));
    let path = bundled_scene(scene, &dir, width, height);
    let options = CompareOptions {
        configurations: Configuration::parse_list(methods).unwrap(),
        budgets: spp.iter().map(|&s| Budget::Spp(s)).collect(),
        runs,
        threads: 2,
        reference: ReferenceSource::Render { spp: reference_spp },
        cancel: Default::default(),
    };
    compare(&Scene::load(&path).unwrap(), &options, &dir).unwrap()
}

/// relMSE (mean over runs) per budget of the configuration named `label`.
fn relmse(comparison: &Comparison, label: &str) -> Vec<f64> {
    let result = comparison.results.iter().find(|r| r.label == label).unwrap();
    result.budgets.iter().map(|b| b.relmse.mean).collect()
}

#[test]
fn relmse_of_mis_power_falls_as_one_over_spp_on_cornell_box() {
    let spp = [2, 4, 8, 16, 32, 64];
    let comparison = run("cornell-box", 64, 64, "mis:power~independent", &spp, 2048, 4);
    let errors = relmse(&comparison, "mis:power~independent");
    // Least-squares slope of log relMSE against log spp.
    let points: Vec<(f64, f64)> = spp.iter().zip(&errors).map(|(&s, &e)| ((s as f64).ln(), e.ln())).collect();
    let n = points.len() as f64;
    let (mx, my) = (points.iter().map(|p| p.0).sum::<f64>() / n, points.iter().map(|p| p.1).sum::<f64>() / n);
    let slope = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / points.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    println!("cornell-box mis:power relMSE {errors:?}, slope {slope:.3}");
    assert!((-1.2..=-0.8).contains(&slope), "slope {slope}");
    let reported = comparison.results[0].error_slope.expect("six budgets have a slope");
    assert!((reported - slope).abs() < 1e-9, "the report's slope {reported}, fitted here {slope}");
}

/// relMSE at the largest budget of bsdf, light and mis:power.
fn winners(scene: &str) -> (f64, f64, f64) {
    let comparison = run(scene, 32, 32, "bsdf,light,mis:power", &[8, 32], 2048, 2);
    let last = |label| *relmse(&comparison, label).last().unwrap();
    let figures = (last("bsdf"), last("light"), last("mis:power"));
    println!("{scene}: relMSE bsdf {:.3e}, light {:.3e}, mis:power {:.3e}", figures.0, figures.1, figures.2);
    figures
}

#[test]
fn light_sampling_wins_under_the_tiny_light_and_mis_stays_close() {
    let (bsdf, light, mis) = winners("tiny-light");
    assert!(bsdf > 100.0 * light, "bsdf {bsdf} vs light {light}");
    assert!(mis < 1.5 * light, "mis {mis} vs light {light}");
}

#[test]
fn bsdf_sampling_wins_under_the_big_light_and_mis_stays_close() {
    let (bsdf, light, mis) = winners("big-light");
    assert!(light > 100.0 * bsdf, "light {light} vs bsdf {bsdf}");
    assert!(mis < 2.5 * bsdf, "mis {mis} vs bsdf {bsdf}");
}

/// The `src` and `href` values of an HTML page.
fn linked_files(html: &str) -> Vec<String> {
    let mut links = Vec::new();
    for attribute in ["src=\"", "href=\""] {
        for (start, _) in html.match_indices(attribute) {
            let rest = &html[start + attribute.len()..];
            links.push(rest[..rest.find('"').unwrap()].to_string());
        }
    }
    links
}

#[test]
fn the_report_folder_holds_every_promised_file_and_the_page_links_only_those() {
    let dir = scratch("report");
    let comparison = run("point-light", 24, 16, "light,mis:balance,one-sample:1+3", &[2, 8], 64, 2);
    let slugs: Vec<String> =
        comparison.results.iter().map(|r| Configuration::parse(&r.label).unwrap().slug()).collect();
    let files = write_report(&comparison, &dir, &slugs).unwrap();
    for file in &files {
        assert!(dir.join(file).is_file(), "{file} was promised");
    }
    for name in
        ["error_vs_time.svg", "error_vs_time.png", "error_vs_spp.svg", "efficiency.png", "contact_sheet.png"]
    {
        assert!(files.iter().any(|f| f == name), "{name} is listed");
    }
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let links = linked_files(&html);
    assert!(links.len() > 3 + 2 * 3, "{links:?}");
    for link in &links {
        assert!(Path::new(&dir.join(link)).is_file(), "index.html links {link}, which does not exist");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    let configurations = json["configurations"].as_array().unwrap();
    assert_eq!(configurations.len(), 3);
    for configuration in configurations {
        let budgets = configuration["budgets"].as_array().unwrap();
        assert_eq!(budgets.len(), 2, "{configuration}");
        for budget in budgets {
            assert_eq!(budget["runs"].as_array().unwrap().len(), 2);
            assert!(budget["relmse"]["mean"].as_f64().unwrap() > 0.0);
            assert!(budget["runs"][0]["pixel_variance"].as_f64().unwrap() >= 0.0);
        }
    }
    assert_eq!(json["reference"]["spp"], 64);
}

#[test]
fn compare_command_makes_a_report_and_reuses_its_reference() {
    let dir = scratch("compare-cli");
    let scene = bundled_scene("cornell-box", &dir, 16, 16);
    let report = dir.join("report");
    let args = [
        "compare",
        scene.to_str().unwrap(),
        "-o",
        report.to_str().unwrap(),
        "--methods",
        "light,mis:power@solid-angle",
        "--time",
        "0.4",
        "--runs",
        "1",
        "--reference-spp",
        "32",
    ];
    let first = std::process::Command::new(env!("CARGO_BIN_EXE_veach")).args(args).output().unwrap();
    assert!(first.status.success(), "{first:?}");
    let stdout = String::from_utf8_lossy(&first.stdout);
    assert!(stdout.contains("mis:power@solid-angle") && stdout.contains("index.html"), "{stdout}");
    let modified = std::fs::metadata(report.join("reference.exr")).unwrap().modified().unwrap();
    let second = std::process::Command::new(env!("CARGO_BIN_EXE_veach")).args(args).output().unwrap();
    assert!(second.status.success());
    assert_eq!(
        std::fs::metadata(report.join("reference.exr")).unwrap().modified().unwrap(),
        modified,
        "cached"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("results.json")).unwrap()).unwrap();
    let budgets = json["configurations"][0]["budgets"].as_array().unwrap();
    let seconds: Vec<f64> = budgets.iter().map(|b| b["budget"]["seconds"].as_f64().unwrap()).collect();
    assert_eq!(seconds, vec![0.05, 0.1, 0.2, 0.4], "the equal-time ladder");
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_veach"))
        .args(["compare", scene.to_str().unwrap(), "-o", report.to_str().unwrap(), "--methods", "mis:strong"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown heuristic"));
}

#[test]
fn a_changed_mesh_makes_a_new_reference() {
    let dir = scratch("reference-key");
    let plane = |y: f32| format!("v -2 {y} -2\nv -2 {y} 2\nv 2 {y} 2\nv 2 {y} -2\nf 1 2 3\nf 1 3 4\n");
    std::fs::write(dir.join("plane.obj"), plane(0.0)).unwrap();
    let scene = crate::support::common::write(
        &dir,
        "scene.toml",
        "[camera]\neye = [0.0, 2.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\n[film]\nwidth = 8\nheight = 8\n\n\
         [[mesh]]\nfile = \"plane.obj\"\n\n[[light]]\ntype = \"point\"\nposition = [0.0, 1.0, 0.0]\nintensity = [1.0, 1.0, 1.0]\n",
    );
    let options = CompareOptions {
        configurations: Configuration::parse_list("light").unwrap(),
        budgets: vec![Budget::Spp(2)],
        runs: 1,
        threads: 1,
        reference: ReferenceSource::Render { spp: 8 },
        cancel: Default::default(),
    };
    let key = || compare(&Scene::load(&scene).unwrap(), &options, &dir).unwrap().reference.info.scene_hash;
    let first = key();
    assert_eq!(key(), first, "an unchanged scene keeps its reference");
    std::fs::write(dir.join("plane.obj"), plane(0.1)).unwrap();
    assert_ne!(key(), first, "a moved plane needs a new reference");
}
