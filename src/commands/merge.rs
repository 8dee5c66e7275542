//! `veach merge`: parts of a frame rendered with `--samples A..B --partial` into one image.

use std::path::PathBuf;

use veach::{merge_parts, read_parts, OutputFiles};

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
    let files = OutputFiles { exr, png, ..Default::default() };
    super::render::check_outputs(&files.all().collect::<Vec<_>>())?;
    veach::check_not_inputs(files.all(), &args.parts, "the merge")?;
    let parts = read_parts(&args.parts)?;
    let count = parts.len();
    let merged = merge_parts(parts)?;
    merged.write(&files, None)?;
    println!(
        "{}: {count} parts, samples 0..{} of {}x{}, {:.2} s of rendering -> {}",
        merged.identity.scene,
        merged.film.samples,
        merged.identity.width,
        merged.identity.height,
        merged.accumulation_seconds,
        files.exr.as_deref().unwrap_or(std::path::Path::new("-")).display()
    );
    Ok(())
}
