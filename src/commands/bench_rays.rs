//! `veach bench-rays`: Embree build time and Mrays/s on a mesh or a scene's meshes.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;

use veach::measure::ray_throughput::Target;
use veach::measure::ray_throughput::{self, BenchOptions, BenchReport};
use veach::mesh::load_mesh;
use veach::{Origin, RenderSection, Scene};

#[derive(clap::Args)]
pub struct BenchArgs {
    /// An OBJ file, or a scene file (.toml) whose triangle meshes are merged.
    pub mesh: PathBuf,
    /// Threads for the many-thread column, at most 4 per core (default: one per core).
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// Side of the primary-ray image, 1 to 4096; rays per set = side².
    #[arg(long, default_value_t = 1024, allow_negative_numbers = true)]
    pub image_side: u32,
    /// MESH is a scene file: measure the rays one 16-spp pass of its render traces (camera, shadow
    /// and BSDF rays, in render order) instead of the synthetic sets.
    #[arg(long)]
    pub scene: bool,
    /// Timed passes per figure (the median is printed), 1 to 1000.
    #[arg(long, default_value_t = 3, allow_negative_numbers = true)]
    pub repeats: usize,
}

pub fn bench_rays(args: BenchArgs) -> anyhow::Result<()> {
    let BenchArgs { mesh, threads, image_side, repeats, scene } = args;
    if !(1..=MAX_IMAGE_SIDE).contains(&image_side) {
        anyhow::bail!("--image-side must be between 1 and {MAX_IMAGE_SIDE}, not {image_side}");
    }
    if !(1..=1000).contains(&repeats) {
        anyhow::bail!("--repeats must be between 1 and 1000, not {repeats}");
    }
    let rays = image_side as f64 * image_side as f64;
    veach::check_fits(rays * ray_throughput::BYTES_PER_RAY, "--image-side").map_err(anyhow::Error::msg)?;
    let all = super::thread_count(threads)?;
    let mut thread_counts = vec![1];
    if all > 1 {
        thread_counts.push(all);
    }
    let options = BenchOptions { thread_counts, image_side, repeats };
    if scene {
        return bench_render_rays(&mesh, &options);
    }
    let start = Instant::now();
    let loaded = benchmark_mesh(&mesh)?;
    let load_seconds = start.elapsed().as_secs_f64();
    let report = ray_throughput::run(&loaded, &options)
        .with_context(|| format!("{}: cannot build the Embree scene", mesh.display()))?;
    print_report(&mesh, load_seconds, &options, &report);
    Ok(())
}

/// The renderer's own rays, in its order: one pass of `WAVE_RUN` samples per pixel (as
/// many as a wave puts side by side) with the scene file's other settings.
fn bench_render_rays(path: &std::path::Path, options: &BenchOptions) -> anyhow::Result<()> {
    use veach::measure::ray_throughput::RayKind;
    let loaded = Scene::load(path)?;
    let one_pass = RenderSection { spp: Some(veach::WAVE_RUN), ..Default::default() };
    let settings = loaded.settings.resolve(&one_pass, &Origin::CommandLine).map_err(anyhow::Error::msg)?;
    let camera = &loaded.scene.camera;
    let rays_per_pixel =
        settings.spp as f64 * (1.0 + settings.light_samples as f64 + settings.bsdf_samples as f64);
    let bytes =
        camera.width() as f64 * camera.height() as f64 * rays_per_pixel * ray_throughput::BYTES_PER_RAY / 3.0;
    veach::check_fits(bytes, "the render's rays").map_err(anyhow::Error::msg)?;
    let mix = veach::record_rays(&loaded.scene, settings);
    // BSDF rays are traced in the emitters' own scene; their shadow rays are among `shadow`.
    // A few emissive triangles are tested outside Embree: nothing of Embree's to time.
    let bsdf_rays = match loaded.scene.tracer.emitters_in_embree() {
        true => mix.bsdf.as_slice(),
        false => &[],
    };
    let sets = [
        (RayKind::Primary, Target::Scene, mix.camera.as_slice()),
        (RayKind::Shadow, Target::Scene, mix.shadow.as_slice()),
        (RayKind::Secondary, Target::Emitters, bsdf_rays),
    ];
    let throughputs = ray_throughput::measure_rays(&loaded.scene.tracer, sets, options);
    println!(
        "scene {}: {} triangles; the rays of one {}-spp pass of its render (primary = camera, secondary = BSDF)",
        path.display(),
        loaded.scene.triangle_count,
        settings.spp
    );
    print_throughputs(options, &throughputs);
    Ok(())
}

/// 16 M rays per set: the three sets then take about 2.5 GB.
const MAX_IMAGE_SIDE: u32 = 4096;

/// The triangles of an OBJ file, or of every mesh of a scene file.
fn benchmark_mesh(path: &std::path::Path) -> anyhow::Result<veach::mesh::TriangleMesh> {
    if path.extension().is_some_and(|e| e == "toml") {
        let loaded = Scene::load(path)?;
        return Ok(veach::mesh::TriangleMesh::merged(loaded.scene.triangle_meshes()));
    }
    Ok(load_mesh(path, &super::progress_bars::terminal())?)
}

fn print_report(mesh: &std::path::Path, load_seconds: f64, options: &BenchOptions, report: &BenchReport) {
    println!("mesh {}: {} triangles", mesh.display(), report.triangles);
    println!(
        "OBJ load {load_seconds:.2} s, Embree build {:.3} s (Embree {})",
        report.build_seconds,
        veach::BACKEND_MAJOR_VERSION
    );
    print_throughputs(options, &report.throughputs);
}

fn print_throughputs(options: &BenchOptions, throughputs: &[veach::measure::ray_throughput::Throughput]) {
    let columns: Vec<String> = options.thread_counts.iter().map(|t| format!("{t} thr Mrays/s")).collect();
    println!("{:<10} {:<10} {:>9} {:>7} {}", "rays", "form", "count", "hit %", columns.join("  "));
    for row in throughputs {
        // No BSDF rays where nothing emits, or where no emitter is in Embree: nothing to time.
        let figure = |m: &f64| if row.rays == 0 { format!("{:>14}", "-") } else { format!("{m:>14.2}") };
        let figures: Vec<String> = row.mrays_per_second.iter().map(figure).collect();
        println!(
            "{:<10} {:<10} {:>9} {:>7.1} {}",
            format!("{:?}", row.kind).to_lowercase(),
            format!("{:?}", row.form).to_lowercase(),
            row.rays,
            100.0 * row.answered as f64 / row.rays.max(1) as f64,
            figures.join("  ")
        );
    }
}
