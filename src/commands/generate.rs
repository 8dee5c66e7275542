//! `veach gen-mesh` and `veach gen-sky`: test data without downloads.

use std::path::PathBuf;

use anyhow::Context;
use clap::ValueEnum;

use veach::scene::{mesh::save_obj, sphere_mesh::uv_sphere, terrain::terrain};
use veach::sky::SkyOptions;

#[derive(clap::Args)]
pub struct GenMeshArgs {
    pub kind: MeshKind,
    /// Least number of triangles.
    #[arg(long, default_value_t = 1_000_000)]
    pub triangles: usize,
    /// Sphere centre, as x,y,z.
    #[arg(long, value_parser = parse_point, default_value = "0,0,0", allow_hyphen_values = true)]
    pub center: [f32; 3],
    /// Sphere radius.
    #[arg(long, default_value_t = 1.0)]
    pub radius: f32,
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum MeshKind {
    /// A height field over [-1, 1]² with hills and detail at every scale.
    Terrain,
    /// A UV sphere with smooth normals, at --center with --radius.
    Sphere,
}

#[derive(clap::Args)]
pub struct GenSkyArgs {
    #[arg(short, long)]
    pub output: PathBuf,
    /// Width in texels; the height is half of it.
    #[arg(long, default_value_t = 512)]
    pub width: usize,
    /// Sun elevation above the horizon, degrees.
    #[arg(long, default_value_t = 35.0, allow_negative_numbers = true)]
    pub sun_elevation: f32,
    /// Sun azimuth from −z toward +x, degrees.
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub sun_azimuth: f32,
    /// Angular diameter of the sun, degrees.
    #[arg(long, default_value_t = 3.0)]
    pub sun_size: f32,
    /// Radiance of the sun disc (the sky is about 1).
    #[arg(long, default_value_t = 20_000.0)]
    pub sun_radiance: f32,
}

pub fn gen_mesh(args: GenMeshArgs) -> anyhow::Result<()> {
    let GenMeshArgs { kind, triangles, center, radius, output } = args;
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
    Ok(())
}

pub fn gen_sky(args: GenSkyArgs) -> anyhow::Result<()> {
    let GenSkyArgs { output, width, sun_elevation, sun_azimuth, sun_size, sun_radiance } = args;
    if !(2..=1 << 15).contains(&width) {
        anyhow::bail!("--width must be between 2 and 32768, not {width}");
    }
    let options = SkyOptions { width, sun_elevation, sun_azimuth, sun_size, sun_radiance };
    let map = options.map();
    veach::output::write_exr(&output, map.width as u32, map.height as u32, &map.texels)
        .with_context(|| format!("{}: cannot write", output.display()))?;
    println!("wrote {} ({} x {} texels)", output.display(), map.width, map.height);
    Ok(())
}

/// "x,y,z" as three numbers.
fn parse_point(text: &str) -> Result<[f32; 3], String> {
    let numbers: Result<Vec<f32>, _> = text.split(',').map(|part| part.trim().parse::<f32>()).collect();
    match numbers.as_deref() {
        Ok(&[x, y, z]) if [x, y, z].iter().all(|c| c.is_finite()) => Ok([x, y, z]),
        _ => Err(format!("expected three finite numbers x,y,z, not {text:?}")),
    }
}
