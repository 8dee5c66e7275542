//! `veach convert`: a mesh file as OBJ or PLY, so that a slow OBJ is read once and then fast.

use std::path::PathBuf;

use anyhow::Context;

use veach::check_not_inputs;
use veach::mesh::PlyFormat;
use veach::mesh::{load_mesh_file, save_mesh, MeshFormat, TriangleMesh};

#[derive(clap::Args)]
pub struct ConvertArgs {
    /// An OBJ or PLY file; all its objects become one mesh.
    pub mesh: PathBuf,
    /// The file to write: PLY if it ends in .ply, else OBJ.
    #[arg(short, long)]
    pub output: PathBuf,
    /// The PLY body's encoding.
    #[arg(long, value_enum, default_value_t = PlyFormat::BinaryLittleEndian)]
    pub ply_format: PlyFormat,
}

pub fn convert(args: ConvertArgs) -> anyhow::Result<()> {
    let ConvertArgs { mesh, output, ply_format } = args;
    let format = MeshFormat::for_path(&output, ply_format);
    veach::check_writable(&output).map_err(|m| anyhow::anyhow!("{}: {m}", output.display()))?;
    let of = "the conversion";
    check_not_inputs([output.as_path()], std::slice::from_ref(&mesh), of)?;
    let file = load_mesh_file(&mesh, &super::progress_bars::terminal())?;
    check_not_inputs([output.as_path()], &file.libraries, of)?;
    let objects = file.models.len();
    let merged = TriangleMesh::merged(file.models.iter().map(|m| &m.mesh));
    save_mesh(&merged, &output, format, &super::interrupt::token())
        .with_context(|| format!("{}: cannot write", output.display()))?;
    let dropped = if objects > 1 || !file.materials.is_empty() {
        format!("; {objects} objects merged into one, their materials not kept")
    } else {
        String::new()
    };
    println!(
        "wrote {} ({} triangles, {} vertices{}{dropped})",
        output.display(),
        merged.triangles.len(),
        merged.positions.len(),
        if merged.normals.is_some() { ", with normals" } else { "" }
    );
    Ok(())
}
