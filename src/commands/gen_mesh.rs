//! `veach gen-mesh`: terrains, spheres and blobs of any size as OBJ or PLY, meshes without downloads.

use std::path::PathBuf;

use anyhow::Context;
use clap::ValueEnum;

use veach::limits;
use veach::mesh::PlyFormat;
use veach::mesh::{blob, terrain, uv_sphere};
use veach::mesh::{save_mesh, MeshFormat};

#[derive(clap::Args)]
pub struct GenMeshArgs {
    pub kind: MeshKind,
    /// Least number of triangles, at most 2^31.
    #[arg(long, default_value_t = 1_000_000, allow_negative_numbers = true)]
    pub triangles: usize,
    /// Sphere centre, as x,y,z.
    #[arg(long, value_parser = parse_point, default_value = "0,0,0", allow_hyphen_values = true)]
    pub center: [f32; 3],
    /// Sphere radius.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub radius: f32,
    /// The file to write: PLY if it ends in .ply, else OBJ.
    #[arg(short, long)]
    pub output: PathBuf,
    /// The PLY body's encoding.
    #[arg(long, value_enum, default_value_t = PlyFormat::BinaryLittleEndian)]
    pub ply_format: PlyFormat,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum MeshKind {
    /// A height field over [-1, 1]² with hills and detail at every scale.
    Terrain,
    /// A UV sphere with smooth normals, at --center with --radius.
    Sphere,
    /// A sphere displaced by bumps at several scales (closed and curved), at --center with --radius.
    Blob,
}

/// Indices are u32, and an OBJ of more triangles would take hundreds of GB.
const MAX_TRIANGLES: usize = 1 << 31;
/// Memory per triangle while the mesh is made: indices, and about half a vertex with its normal.
const BYTES_PER_TRIANGLE: f64 = 24.0;

pub fn gen_mesh(args: GenMeshArgs) -> anyhow::Result<()> {
    let GenMeshArgs { kind, triangles, center, radius, output, ply_format } = args;
    let format = MeshFormat::for_path(&output, ply_format);
    if !(1..=MAX_TRIANGLES).contains(&triangles) {
        anyhow::bail!("--triangles must be between 1 and {MAX_TRIANGLES}, not {triangles}");
    }
    veach::check_fits(triangles as f64 * BYTES_PER_TRIANGLE, &format!("a mesh of {triangles} triangles"))
        .map_err(anyhow::Error::msg)?;
    veach::check_writable(&output).map_err(|m| anyhow::anyhow!("{}: {m}", output.display()))?;
    let placement = || -> anyhow::Result<(glam::Vec3, f32)> {
        let radius = limits::radius(radius).map_err(|m| anyhow::anyhow!("--{m}"))?;
        Ok((limits::point(center, "--center").map_err(anyhow::Error::msg)?, radius))
    };
    let mesh = match kind {
        MeshKind::Terrain => terrain(triangles),
        MeshKind::Sphere => placement().map(|(center, radius)| uv_sphere(center, radius, triangles))?,
        MeshKind::Blob => placement().map(|(center, radius)| blob(center, radius, triangles))?,
    };
    save_mesh(&mesh, &output, format, &super::interrupt::token())
        .with_context(|| format!("{}: cannot write", output.display()))?;
    println!(
        "wrote {} ({} triangles, {} vertices)",
        output.display(),
        mesh.triangles.len(),
        mesh.positions.len()
    );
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
