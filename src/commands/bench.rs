//! `veach bench-rays`: Embree build time and Mrays/s on a mesh or a scene's meshes.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;

use veach::bench_rays::{self, BenchOptions, BenchReport};
use veach::scene::file::RenderSection;
use veach::scene::{load_obj, Scene};

#[derive(clap::Args)]
pub struct BenchArgs {
    /// An OBJ file, or a scene file (.toml) whose triangle meshes are merged.
    pub mesh: PathBuf,
    /// Threads for the many-thread column (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Side of the primary-ray image; rays per set = side².
    #[arg(long, default_value_t = 1024)]
    pub image_side: u32,
    /// Timed passes per figure (the median is printed).
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
}

pub fn bench_rays(args: BenchArgs) -> anyhow::Result<()> {
    let BenchArgs { mesh, threads, image_side, repeats } = args;
    let start = Instant::now();
    let loaded = benchmark_mesh(&mesh)?;
    let load_seconds = start.elapsed().as_secs_f64();
    let all = threads.unwrap_or_else(rayon::current_num_threads).max(1);
    let mut thread_counts = vec![1];
    if all > 1 {
        thread_counts.push(all);
    }
    let options = BenchOptions { thread_counts, image_side, repeats };
    let report = bench_rays::run(&loaded, &options)
        .with_context(|| format!("{}: cannot build the Embree scene", mesh.display()))?;
    print_report(&mesh, load_seconds, &options, &report);
    Ok(())
}

/// The triangles of an OBJ file, or of every mesh of a scene file.
fn benchmark_mesh(path: &std::path::Path) -> anyhow::Result<veach::scene::TriangleMesh> {
    if path.extension().is_some_and(|e| e == "toml") {
        let scene = Scene::load(path, &RenderSection::default())?;
        return Ok(veach::scene::TriangleMesh::merged(scene.triangle_meshes()));
    }
    Ok(load_obj(path)?)
}

fn print_report(mesh: &std::path::Path, load_seconds: f64, options: &BenchOptions, report: &BenchReport) {
    println!("mesh {}: {} triangles", mesh.display(), report.triangles);
    println!(
        "OBJ load {load_seconds:.2} s, Embree build {:.3} s (Embree {})",
        report.build_seconds,
        veach::embree::sys::EMBREE_MAJOR
    );
    let columns: Vec<String> = options.thread_counts.iter().map(|t| format!("{t} thr Mrays/s")).collect();
    println!("{:<10} {:<9} {:>9} {:>7} {}", "rays", "form", "count", "hit %", columns.join("  "));
    for row in &report.throughputs {
        let figures: Vec<String> = row.mrays_per_second.iter().map(|m| format!("{m:>14.2}")).collect();
        println!(
            "{:<10} {:<9} {:>9} {:>7.1} {}",
            format!("{:?}", row.kind).to_lowercase(),
            format!("{:?}", row.form).to_lowercase(),
            row.rays,
            100.0 * row.answered as f64 / row.rays.max(1) as f64,
            figures.join("  ")
        );
    }
}
