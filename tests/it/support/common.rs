//! Helpers shared by the renderer's integration tests.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use glam::{DVec3, Vec3};
use std::sync::atomic::{AtomicUsize, Ordering};

use veach::render::{RenderControl, RenderResult};
use veach::sampling::Sampler;
use veach::scene::{LoadedScene, Origin, Scene};
use veach::session::{Session, SessionOptions};
use veach::settings::{HeuristicName, Method};
use veach::settings::{RenderSection, RenderSettings};

/// A fresh folder of its own for each call: every test of the binary shares one process id.
pub fn scratch(name: &str) -> PathBuf {
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("veach-test-{}-{call}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs the `veach` binary of this build.
pub fn veach(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_veach")).args(args).output().expect("veach runs")
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).trim().to_string()
}

pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A bundled scene rewritten with a smaller film and absolute mesh paths, in `dir`.
pub fn bundled_scene(name: &str, dir: &Path, width: u32, height: u32) -> PathBuf {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name);
    let text = std::fs::read_to_string(folder.join("scene.toml")).unwrap();
    let rewritten: Vec<String> = text
        .lines()
        .map(|line| {
            if let Some(file) = line.strip_prefix("file = \"") {
                format!("file = \"{}\"", folder.join(file.trim_end_matches('"')).display())
            } else if line.starts_with("width = ") {
                format!("width = {width}")
            } else if line.starts_with("height = ") {
                format!("height = {height}")
            } else {
                line.to_string()
            }
        })
        .collect();
    write(dir, &format!("{name}.toml"), &rewritten.join("\n"))
}

pub fn render_with(path: &Path, overrides: &RenderSection, threads: usize) -> RenderResult {
    let loaded = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    render_loaded(&loaded, overrides, threads)
}

/// Renders a scene loaded once with the file's settings overridden by `overrides`. A sampler
/// left unset is `independent`: the tests that take a standard error from one run's spread of
/// samples need independent samples, and the others name the sampler they test.
pub fn render_loaded(loaded: &LoadedScene, overrides: &RenderSection, threads: usize) -> RenderResult {
    let overrides = RenderSection { sampler: overrides.sampler.or(Some(Sampler::Independent)), ..*overrides };
    let settings =
        loaded.settings.resolve(&overrides, &Origin::CommandLine).unwrap_or_else(|e| panic!("{e}"));
    render_settings(&loaded.scene, settings, threads)
}

/// One render of `scene` with `settings` through the library's render session.
pub fn render_settings(scene: &Scene, settings: RenderSettings, threads: usize) -> RenderResult {
    let control = RenderControl { threads, ..Default::default() };
    let options = SessionOptions { control, ..Default::default() };
    Session::new(scene, settings, options).unwrap().run().unwrap_or_else(|e| panic!("{e}")).result
}

/// A pixel's mean and the standard error of that mean, per channel.
pub struct PixelEstimate {
    pub mean: Vec3,
    pub standard_error: Vec3,
}

pub fn pixel(result: &RenderResult, x: u32, y: u32) -> PixelEstimate {
    let film = &result.film;
    PixelEstimate {
        mean: film.mean(x, y),
        standard_error: (film.sample_variance(x, y) / film.samples as f32).powf(0.5),
    }
}

/// Every pixel finite and, unless `may_be_negative` (optimal MIS's control variate can take a
/// pixel's mean below zero), not negative.
pub fn assert_all_finite(result: &RenderResult, what: &str, may_be_negative: bool) {
    for (i, p) in result.film.means().iter().enumerate() {
        assert!(p.is_finite() && (may_be_negative || p.min_element() >= 0.0), "{what}: pixel {i} is {p}");
    }
}

/// The red channel of a pixel is within 4 standard errors of `expected`.
pub fn assert_within_four_sigma(estimate: &PixelEstimate, expected: f64, what: &str) {
    let (mean, error) = (estimate.mean.x as f64, estimate.standard_error.x as f64);
    assert!(
        (mean - expected).abs() < 4.0 * error,
        "{what}: {mean} ± {error}, expected {expected} ({:.1} σ)",
        (mean - expected) / error
    );
}

/// Every estimator the renderer offers, at `spp` pixel samples.
pub fn every_method(spp: u32) -> Vec<RenderSection> {
    let base = RenderSection { spp: Some(spp), ..Default::default() };
    let mut all = vec![
        RenderSection { method: Some(Method::Bsdf), ..base },
        RenderSection { method: Some(Method::Light), ..base },
        RenderSection { method: Some(Method::OneSample), ..base },
    ];
    for heuristic in [
        HeuristicName::Balance,
        HeuristicName::Power,
        HeuristicName::Maximum,
        HeuristicName::Cutoff,
        HeuristicName::Average,
        HeuristicName::Optimal,
        HeuristicName::VarianceAware,
    ] {
        all.push(RenderSection { method: Some(Method::Mis), heuristic: Some(heuristic), ..base });
    }
    all
}

pub const BLOCK: u32 = 8;

/// Mean and standard error (per channel) of each block, over the pixels `counted` keeps;
/// `None` for a block without any.
pub fn block_estimates(
    result: &RenderResult,
    counted: &dyn Fn(u32, u32) -> bool,
) -> Vec<Option<(DVec3, DVec3)>> {
    let film = &result.film;
    let mut blocks = Vec::new();
    for by in (0..film.height).step_by(BLOCK as usize) {
        for bx in (0..film.width).step_by(BLOCK as usize) {
            let pixels: Vec<(u32, u32)> = (by..by + BLOCK)
                .flat_map(|y| (bx..bx + BLOCK).map(move |x| (x, y)))
                .filter(|&(x, y)| counted(x, y))
                .collect();
            let n = pixels.len() as f64;
            let mean: DVec3 = pixels.iter().map(|&(x, y)| film.mean(x, y).as_dvec3()).sum::<DVec3>() / n;
            let variance: DVec3 =
                pixels.iter().map(|&(x, y)| film.sample_variance(x, y).as_dvec3()).sum::<DVec3>()
                    / (film.samples as f64 * n * n);
            blocks.push((!pixels.is_empty()).then(|| (mean, variance.powf(0.5))));
        }
    }
    blocks
}

/// Fails unless at least `percent` % of the image's pixels carry light: two black images are
/// bit-identical too, and a comparison of them shows nothing.
pub fn assert_lit(result: &RenderResult, percent: usize, what: &str) {
    let pixels = result.film.means();
    let lit = pixels.iter().filter(|p| p.to_array().iter().any(|&c| c != 0.0)).count();
    assert!(lit * 100 >= percent * pixels.len(), "{what}: only {lit} of {} pixels are lit", pixels.len());
}

/// The image's f32 means as bits, for comparisons that must hold to the last bit.
pub fn bits(result: &RenderResult) -> Vec<u32> {
    result.film.means().iter().flat_map(|p| p.to_array()).map(f32::to_bits).collect()
}
