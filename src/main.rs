//! The `veach` command line.
#![forbid(unsafe_code)]

mod commands;

use clap::{Parser, Subcommand};

use commands::{batch, bench_rays, compare, convert, gen_mesh, gen_sky, import, merge, metrics, render};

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
    Render(render::RenderArgs),
    /// Render the jobs of a job file into a folder: resumable, shardable, or as a Slurm job array.
    Batch(batch::BatchArgs),
    /// Merge parts of a frame (render --samples A..B --partial) into OUT.exr and OUT.png.
    Merge(merge::MergeArgs),
    /// Compare configurations on a scene: error against time and spp, charts and an HTML report.
    Compare(compare::CompareArgs),
    /// Print the error of an EXR image against a reference EXR (relMSE with ε = 0.01, RMSE, MAPE).
    Metrics(metrics::MetricsArgs),
    /// Measure Embree build time and ray throughput on a mesh file or a scene's meshes.
    BenchRays(bench_rays::BenchArgs),
    /// Write a generated mesh as OBJ or PLY (PLY for an output ending in .ply).
    GenMesh(gen_mesh::GenMeshArgs),
    /// Convert an OBJ or PLY mesh to OBJ or PLY (PLY for an output ending in .ply).
    Convert(convert::ConvertArgs),
    /// Write a procedural lat-long sky (gradient, ground, small bright sun) as EXR.
    GenSky(gen_sky::GenSkyArgs),
    /// Import a Mitsuba 3 scene file (.xml) as a veach scene file (.toml).
    Import(import::ImportArgs),
}

fn main() {
    commands::interrupt::install();
    let command = Cli::parse().command;
    // A bad level is refused before any work, so that no render falls back to another.
    if let Err(error) = veach::Isa::from_environment() {
        eprintln!("veach: {error}");
        std::process::exit(2);
    }
    let result = match command {
        Command::Render(args) => render::render(args),
        Command::Batch(args) => batch::batch(args),
        Command::Merge(args) => merge::merge(args),
        Command::Compare(args) => compare::compare(args),
        Command::Metrics(args) => metrics::metrics(args),
        Command::BenchRays(args) => bench_rays::bench_rays(args),
        Command::GenMesh(args) => gen_mesh::gen_mesh(args),
        Command::Convert(args) => convert::convert(args),
        Command::GenSky(args) => gen_sky::gen_sky(args),
        Command::Import(args) => import::import(args),
    };
    if let Err(error) = result {
        // One line whatever the message quotes: a newline in a file name is shown as \n.
        eprintln!("veach: {}", veach::one_line(&format!("{error:#}")));
        let interrupted = commands::interrupt::requested();
        std::process::exit(if interrupted { commands::interrupt::EXIT_CODE } else { 1 });
    }
}
