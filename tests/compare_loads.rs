//! `veach compare` loads its scene, and so builds its Embree scene, once for all of its
//! configurations, budgets and runs. Alone in its test binary so that no other test's loads
//! are counted.

use std::path::Path;

use veach::compare::{compare, Budget, CompareOptions, Configuration, ReferenceSource};
use veach::scene::scene_loads;

#[test]
fn compare_loads_its_scene_once() {
    let dir = std::env::temp_dir().join(format!("veach-loads-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/cornell-box");
    let text = std::fs::read_to_string(folder.join("scene.toml")).unwrap();
    let text = text
        .replace("file = \"", &format!("file = \"{}/", folder.display()))
        .replace("width = 256", "width = 8")
        .replace("height = 256", "height = 8");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, text).unwrap();
    let options = CompareOptions {
        configurations: Configuration::parse_list("bsdf,light,mis:power").unwrap(),
        budgets: vec![Budget::Spp(1), Budget::Spp(2)],
        runs: 2,
        threads: 2,
        reference: ReferenceSource::Render { spp: 4 },
    };
    let before = scene_loads();
    let comparison = compare(&scene, &options, &dir).unwrap();
    assert_eq!(comparison.results.len(), 3);
    assert_eq!(scene_loads() - before, 1, "3 configurations × 2 budgets × 2 runs and a reference");
}
