//! `veach metrics`: the error of one EXR against a reference EXR.

use std::path::PathBuf;

#[derive(clap::Args)]
pub struct MetricsArgs {
    pub image: PathBuf,
    #[arg(long)]
    pub reference: PathBuf,
}

pub fn metrics(args: MetricsArgs) -> anyhow::Result<()> {
    let MetricsArgs { image, reference } = args;
    let read = |path: &PathBuf| veach::read_exr(path).map_err(|m| anyhow::anyhow!("{}: {m}", path.display()));
    let (width, height, pixels) = read(&image)?;
    let (ref_width, ref_height, ref_pixels) = read(&reference)?;
    if let Some(index) = ref_pixels.iter().position(|p| !p.is_finite()) {
        let (x, y) = (index % ref_width.max(1) as usize, index / ref_width.max(1) as usize);
        anyhow::bail!(
            "{}: pixel ({x}, {y}) is {}, not a finite radiance",
            reference.display(),
            ref_pixels[index]
        );
    }
    let error = veach::measure::image_error(&pixels, width, &ref_pixels, ref_width).ok_or_else(|| {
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
    Ok(())
}
