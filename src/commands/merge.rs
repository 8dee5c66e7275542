//! `veach merge`: parts of a frame rendered with `--samples A..B --partial` into one image.

use std::path::PathBuf;

use anyhow::Context;

use veach::files::outputs::Outputs;
use veach::session::merge::{merge as merge_parts, Part};
use veach::session::saved_render::FilmFile;

#[derive(clap::Args)]
pub struct MergeArgs {
    /// The parts (.vpart), in any order
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Output: NAME.exr (the PNG preview beside it) or NAME.png (the EXR beside it)
    #[arg(short, long)]
    pub output: PathBuf,
}

pub fn merge(args: MergeArgs) -> anyhow::Result<()> {
    let (exr, png) = super::render::image_paths(args.output.clone())?;
    let outputs: Vec<&std::path::Path> = exr.iter().chain(&png).map(PathBuf::as_path).collect();
    super::render::check_outputs(&outputs)?;
    super::render::check_against_inputs(outputs.iter().copied(), &args.parts)?;
    let parts = args
        .parts
        .iter()
        .map(|path| FilmFile::read(path).map(|file| Part { path: path.clone(), file }))
        .collect::<Result<Vec<_>, String>>()
        .map_err(anyhow::Error::msg)?;
    let count = parts.len();
    let merged = merge_parts(parts).map_err(anyhow::Error::msg)?;
    let mut staged = Outputs::new();
    let exr = exr.context("no EXR output")?;
    veach::files::outputs::stage_image(&mut staged, &merged.film, &exr, png.as_deref())
        .with_context(|| super::render::write_error(&exr))?;
    staged.commit().context("cannot move the outputs into place")?;
    println!(
        "{}: {count} parts, samples 0..{} of {}x{}, {:.2} s of rendering -> {}",
        merged.identity.scene,
        merged.film.samples,
        merged.identity.width,
        merged.identity.height,
        merged.accumulation_seconds,
        exr.display()
    );
    Ok(())
}
