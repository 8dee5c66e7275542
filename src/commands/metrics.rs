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
    Ok(())
}
