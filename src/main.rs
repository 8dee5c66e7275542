//! The `veach` command line.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, Subcommand, ValueEnum};

use veach::bench_rays::{self, BenchOptions, BenchReport};
use veach::integrator::{HeuristicName, Method};
use veach::light::{LightSelection, TriangleSampling};
use veach::render::{render as render_scene, RenderControl};
use veach::scene::file::RenderSection;
use veach::scene::Scene;
use veach::scene::{load_obj, mesh::save_obj, sphere_mesh::uv_sphere, terrain::terrain};
use veach::sky::SkyOptions;
use veach::stats::RenderStats;

#[derive(Parser)]
#[command(
    name = "veach",
    version,
    about = "Direct illumination with multiple importance sampling over Embree"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene file to OUT.exr and OUT.png.
    Render(RenderArgs),
    /// Compare configurations on a scene: error against time and spp, charts and an HTML report.
    Compare(CompareArgs),
    /// Measure Embree build time and ray throughput on an OBJ mesh or a scene's meshes.
    BenchRays {
        /// An OBJ file, or a scene file (.toml) whose triangle meshes are merged.
        mesh: PathBuf,
        /// Threads for the many-thread column (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
        /// Side of the primary-ray image; rays per set = side².
        #[arg(long, default_value_t = 1024)]
        image_side: u32,
        /// Timed passes per figure (the median is printed).
        #[arg(long, default_value_t = 3)]
        repeats: usize,
    },
    /// Write a generated mesh as OBJ.
    GenMesh {
        kind: MeshKind,
        /// Least number of triangles.
        #[arg(long, default_value_t = 1_000_000)]
        triangles: usize,
        /// Sphere centre, as x,y,z.
        #[arg(long, value_parser = parse_point, default_value = "0,0,0", allow_hyphen_values = true)]
        center: [f32; 3],
        /// Sphere radius.
        #[arg(long, default_value_t = 1.0)]
        radius: f32,
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Print the error of an EXR image against a reference EXR (relMSE with ε = 0.01, RMSE, MAPE).
    Metrics {
        image: PathBuf,
        #[arg(long)]
        reference: PathBuf,
    },
    /// Write a procedural lat-long sky (gradient, ground, small bright sun) as EXR.
    GenSky {
        #[arg(short, long)]
        output: PathBuf,
        /// Width in texels; the height is half of it.
        #[arg(long, default_value_t = 512)]
        width: usize,
        /// Sun elevation above the horizon, degrees.
        #[arg(long, default_value_t = 35.0, allow_negative_numbers = true)]
        sun_elevation: f32,
        /// Sun azimuth from −z toward +x, degrees.
        #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
        sun_azimuth: f32,
        /// Angular diameter of the sun, degrees.
        #[arg(long, default_value_t = 3.0)]
        sun_size: f32,
        /// Radiance of the sun disc (the sky is about 1).
        #[arg(long, default_value_t = 20_000.0)]
        sun_radiance: f32,
    },
}

#[derive(clap::Args)]
struct CompareArgs {
    scene: PathBuf,
    /// Report folder (made if missing); the reference is cached here too.
    #[arg(short, long)]
    output: PathBuf,
    /// Configurations: METHOD[:HEURISTIC][:NL+NB][@TRIANGLE_SAMPLING], comma-separated.
    #[arg(long, default_value = veach::compare::configuration::DEFAULT_CONFIGURATIONS)]
    methods: String,
    /// Equal-time ladder: runs of 1/8, 1/4, 1/2 and all of this many seconds.
    #[arg(long, conflicts_with = "spp")]
    time: Option<f64>,
    /// Equal-sample ladder instead, e.g. 1,4,16,64.
    #[arg(long, value_delimiter = ',')]
    spp: Option<Vec<u32>>,
    /// Independent runs (seeds) per configuration and budget.
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Measure against this EXR instead of rendering a reference.
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Samples per pixel of the rendered reference (mis:power).
    #[arg(long, default_value_t = 4096)]
    reference_spp: u32,
    /// Render threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(clap::Args)]
struct RenderArgs {
    scene: PathBuf,
    /// Output EXR; the PNG preview goes beside it (default: the scene path with .exr).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Pixel samples (per pass, with --time-budget).
    #[arg(long)]
    spp: Option<u32>,
    #[arg(long, value_enum)]
    method: Option<Method>,
    #[arg(long, value_enum)]
    heuristic: Option<HeuristicName>,
    /// Exponent β of the power heuristic.
    #[arg(long)]
    power: Option<f32>,
    /// α of the cutoff heuristic.
    #[arg(long)]
    cutoff: Option<f32>,
    /// Light samples per pixel sample (n_l).
    #[arg(long)]
    light_samples: Option<u32>,
    /// BSDF samples per pixel sample (n_b).
    #[arg(long)]
    bsdf_samples: Option<u32>,
    #[arg(long, value_enum)]
    triangle_sampling: Option<TriangleSampling>,
    #[arg(long, value_enum)]
    light_selection: Option<LightSelection>,
    /// MIS compensation of environment sampling (only applies while BSDF sampling is used).
    #[arg(long)]
    compensation: Option<bool>,
    /// Render threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    #[arg(long)]
    seed: Option<u64>,
    /// Render passes of --spp samples while another fits in this many seconds.
    #[arg(long)]
    time_budget: Option<f64>,
    /// Write a JSON record of the render here.
    #[arg(long)]
    stats: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum MeshKind {
    /// A height field over [-1, 1]² with hills and detail at every scale.
    Terrain,
    /// A UV sphere with smooth normals, at --center with --radius.
    Sphere,
}

fn main() {
    if let Err(error) = run(Cli::parse()) {
        eprintln!("veach: {error:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Render(args) => render(args)?,
        Command::Compare(args) => compare(args)?,
        Command::BenchRays { mesh, threads, image_side, repeats } => {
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
        }
        Command::GenMesh { kind, triangles, center, radius, output } => {
            let mesh = match kind {
                MeshKind::Terrain => terrain(triangles),
                MeshKind::Sphere => {
                    if !(radius.is_finite() && radius > 0.0) {
                        anyhow::bail!("--radius must be positive, not {radius}");
                    }
                    uv_sphere(glam::Vec3::from_array(center), radius, triangles)
                }
            };
            save_obj(&mesh, &output).with_context(|| format!("{}: cannot write", output.display()))?;
            println!(
                "wrote {} ({} triangles, {} vertices)",
                output.display(),
                mesh.triangles.len(),
                mesh.positions.len()
            );
        }
        Command::Metrics { image, reference } => {
            let (width, height, pixels) = veach::output::read_exr(&image).map_err(anyhow::Error::msg)?;
            let (ref_width, ref_height, ref_pixels) =
                veach::output::read_exr(&reference).map_err(anyhow::Error::msg)?;
            let error = veach::metrics::image_error(&pixels, &ref_pixels).ok_or_else(|| {
                anyhow::anyhow!(
                    "{}: {width} x {height} does not match the reference's {ref_width} x {ref_height}",
                    image.display()
                )
            })?;
            println!(
                "{}: relMSE {:.6}  RMSE {:.6}  MAPE {:.6}",
                image.display(),
                error.relmse,
                error.rmse,
                error.mape
            );
        }
        Command::GenSky { output, width, sun_elevation, sun_azimuth, sun_size, sun_radiance } => {
            if !(2..=1 << 15).contains(&width) {
                anyhow::bail!("--width must be between 2 and 32768, not {width}");
            }
            let options = SkyOptions { width, sun_elevation, sun_azimuth, sun_size, sun_radiance };
            let map = options.map();
            veach::output::write_exr(&output, map.width as u32, map.height as u32, &map.texels)
                .with_context(|| format!("{}: cannot write", output.display()))?;
            println!("wrote {} ({} x {} texels)", output.display(), map.width, map.height);
        }
    }
    Ok(())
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

fn render(args: RenderArgs) -> anyhow::Result<()> {
    use std::io::IsTerminal;
    let overrides = RenderSection {
        spp: args.spp,
        light_samples: args.light_samples,
        bsdf_samples: args.bsdf_samples,
        method: args.method,
        heuristic: args.heuristic,
        power: args.power,
        cutoff: args.cutoff,
        seed: args.seed,
        triangle_sampling: args.triangle_sampling,
        light_selection: args.light_selection,
        compensation: args.compensation,
    };
    let scene = Scene::load(&args.scene, &overrides)?;
    let settings = &scene.settings;
    let budget = match args.time_budget {
        Some(seconds) if !(seconds.is_finite() && seconds > 0.0) => {
            anyhow::bail!("--time-budget must be a positive number of seconds, not {seconds}")
        }
        other => other.map(std::time::Duration::from_secs_f64),
    };
    let threads = args.threads.unwrap_or(0);
    let control =
        RenderControl { threads, time_budget: budget, progress_bar: std::io::stderr().is_terminal() };
    let result = render_scene(&scene, settings, &control)?;
    let output = args.output.unwrap_or_else(|| args.scene.with_extension("exr"));
    let pixels = result.film.means();
    let (width, height) = (result.film.width, result.film.height);
    let write_error = |path: &std::path::Path| format!("{}: cannot write", path.display());
    veach::output::write_exr(&output, width, height, &pixels).with_context(|| write_error(&output))?;
    let preview = output.with_extension("png");
    veach::output::write_png(&preview, width, height, &pixels).with_context(|| write_error(&preview))?;
    let used_threads = if threads == 0 { rayon::current_num_threads() } else { threads };
    let stats = RenderStats::new(&scene, settings, used_threads, &result);
    if let Some(path) = &args.stats {
        let json = serde_json::to_string_pretty(&stats)?;
        veach::output::write_atomically(path, |out| std::io::Write::write_all(out, json.as_bytes()))
            .with_context(|| write_error(path))?;
    }
    println!("{}", stats.summary(&output));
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

/// "x,y,z" as three numbers.
fn parse_point(text: &str) -> Result<[f32; 3], String> {
    let numbers: Result<Vec<f32>, _> = text.split(',').map(|part| part.trim().parse::<f32>()).collect();
    match numbers.as_deref() {
        Ok(&[x, y, z]) if [x, y, z].iter().all(|c| c.is_finite()) => Ok([x, y, z]),
        _ => Err(format!("expected three finite numbers x,y,z, not {text:?}")),
    }
}

fn compare(args: CompareArgs) -> anyhow::Result<()> {
    use veach::compare::{self, Budget, CompareOptions, Configuration, ReferenceSource};
    let configurations = Configuration::parse_list(&args.methods).map_err(anyhow::Error::msg)?;
    let budgets = match (args.time, &args.spp) {
        (_, Some(list)) if list.is_empty() || list.contains(&0) => {
            anyhow::bail!("--spp needs counts of at least 1")
        }
        (_, Some(list)) => list.iter().map(|&spp| Budget::Spp(spp)).collect(),
        (Some(seconds), None) if !(seconds.is_finite() && seconds > 0.0) => {
            anyhow::bail!("--time must be a positive number of seconds, not {seconds}")
        }
        (seconds, None) => compare::time_ladder(seconds.unwrap_or(10.0)),
    };
    let reference = match args.reference {
        Some(path) => ReferenceSource::Given(path),
        None => ReferenceSource::Render { spp: args.reference_spp.max(1) },
    };
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("{}: cannot create", args.output.display()))?;
    let options = CompareOptions {
        configurations,
        budgets,
        runs: args.runs.max(1),
        threads: args.threads.unwrap_or(0),
        reference,
    };
    let comparison = compare::compare(&args.scene, &options, &args.output)?;
    let slugs: Vec<String> = options.configurations.iter().map(Configuration::slug).collect();
    compare::report::write_report(&comparison, &args.output, &slugs)?;
    for result in &comparison.results {
        if let Some(last) = result.budgets.last() {
            println!(
                "{:<24} relMSE {:.3e} [{:.2e} – {:.2e}]  {:.2} s  {:.0} spp  efficiency {:.3e}",
                result.label,
                last.relmse.mean,
                last.relmse.min,
                last.relmse.max,
                last.seconds.mean,
                last.spp.mean,
                last.efficiency.mean
            );
        }
    }
    println!("report: {}", args.output.join("index.html").display());
    Ok(())
}
