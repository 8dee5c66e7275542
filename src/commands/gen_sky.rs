//! `veach gen-sky`: a procedural lat-long sky as EXR, lighting without downloads.

use std::path::PathBuf;

use anyhow::Context;

use veach::{limits, SkyOptions};

#[derive(clap::Args)]
pub struct GenSkyArgs {
    #[arg(short, long)]
    pub output: PathBuf,
    /// Width in texels, 2 to 32768; the height is half of it.
    #[arg(long, default_value_t = 512, allow_negative_numbers = true)]
    pub width: usize,
    /// Sun elevation above the horizon, degrees in [−90, 90].
    #[arg(long, default_value_t = 35.0, allow_negative_numbers = true)]
    pub sun_elevation: f32,
    /// Sun azimuth from −z toward +x, degrees.
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub sun_azimuth: f32,
    /// Angular diameter of the sun, degrees in (0, 180].
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    pub sun_size: f32,
    /// Radiance of the sun disc (the sky is about 1), in [0, 1e10].
    #[arg(long, default_value_t = 20_000.0, allow_negative_numbers = true)]
    pub sun_radiance: f32,
}

pub fn gen_sky(args: GenSkyArgs) -> anyhow::Result<()> {
    let GenSkyArgs { output, width, sun_elevation, sun_azimuth, sun_size, sun_radiance } = args;
    if !(2..=1 << 15).contains(&width) {
        anyhow::bail!("--width must be between 2 and 32768, not {width}");
    }
    if !(-90.0..=90.0).contains(&sun_elevation) {
        anyhow::bail!("--sun-elevation must be in [-90, 90] degrees, not {sun_elevation}");
    }
    if !sun_azimuth.is_finite() {
        anyhow::bail!("--sun-azimuth must be a finite angle, not {sun_azimuth}");
    }
    if !(sun_size > 0.0 && sun_size <= 180.0) {
        anyhow::bail!("--sun-size must be in (0, 180] degrees, not {sun_size}");
    }
    if !(0.0..=limits::MAX_RADIANCE).contains(&sun_radiance) {
        anyhow::bail!("--sun-radiance must be in [0, {:e}], not {sun_radiance}", limits::MAX_RADIANCE);
    }
    let texels = width as f64 * (width / 2) as f64;
    veach::check_fits(texels * 2.0 * 12.0, &format!("a sky {width} texels wide"))
        .map_err(anyhow::Error::msg)?;
    veach::check_writable(&output).map_err(|m| anyhow::anyhow!("{}: {m}", output.display()))?;
    let options = SkyOptions { width, sun_elevation, sun_azimuth, sun_size, sun_radiance };
    let map = options.map();
    veach::write_exr(&output, map.width as u32, map.height as u32, &map.texels)
        .with_context(|| format!("{}: cannot write", output.display()))?;
    println!("wrote {} ({} x {} texels)", output.display(), map.width, map.height);
    Ok(())
}
