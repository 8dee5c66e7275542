//! The `veach` command line.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, Subcommand, ValueEnum};

use veach::bench_rays::{self, BenchOptions, BenchReport};
use veach::scene::{load_obj, mesh::save_obj, terrain::terrain};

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
    /// Measure Embree build time and ray throughput on an OBJ mesh.
    BenchRays {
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
        #[arg(short, long)]
        output: PathBuf,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum MeshKind {
    /// A height field over [-1, 1]² with hills and detail at every scale.
    Terrain,
}

fn main() {
    if let Err(error) = run(Cli::parse()) {
        eprintln!("veach: {error:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::BenchRays {
            mesh,
            threads,
            image_side,
            repeats,
        } => {
            let start = Instant::now();
            let loaded = load_obj(&mesh)?;
            let load_seconds = start.elapsed().as_secs_f64();
            let all = threads.unwrap_or_else(rayon::current_num_threads).max(1);
            let mut thread_counts = vec![1];
            if all > 1 {
                thread_counts.push(all);
            }
            let options = BenchOptions {
                thread_counts,
                image_side,
                repeats,
            };
            let report = bench_rays::run(&loaded, &options)
                .with_context(|| format!("{}: cannot build the Embree scene", mesh.display()))?;
            print_report(&mesh, load_seconds, &options, &report);
        }
        Command::GenMesh {
            kind: MeshKind::Terrain,
            triangles,
            output,
        } => {
            let mesh = terrain(triangles);
            save_obj(&mesh, &output)
                .with_context(|| format!("{}: cannot write", output.display()))?;
            println!(
                "wrote {} ({} triangles, {} vertices)",
                output.display(),
                mesh.triangles.len(),
                mesh.positions.len()
            );
        }
    }
    Ok(())
}

fn print_report(
    mesh: &std::path::Path,
    load_seconds: f64,
    options: &BenchOptions,
    report: &BenchReport,
) {
    println!("mesh {}: {} triangles", mesh.display(), report.triangles);
    println!(
        "OBJ load {load_seconds:.2} s, Embree build {:.3} s (Embree {})",
        report.build_seconds,
        veach::embree::sys::EMBREE_MAJOR
    );
    let columns: Vec<String> = options
        .thread_counts
        .iter()
        .map(|t| format!("{t} thr Mrays/s"))
        .collect();
    println!(
        "{:<10} {:<9} {:>9} {:>7} {}",
        "rays",
        "form",
        "count",
        "hit %",
        columns.join("  ")
    );
    for row in &report.throughputs {
        let figures: Vec<String> = row
            .mrays_per_second
            .iter()
            .map(|m| format!("{m:>14.2}"))
            .collect();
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
