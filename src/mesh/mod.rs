//! Triangle meshes: OBJ (with MTL) and PLY reading and writing, and generated meshes.

mod generate;
mod mesh_file;
mod mtl;
mod numbers;
mod obj;
mod obj_chunk;
mod ply;
mod ply_header;
mod ply_write;
mod read;
mod serialized;
mod shared_buffer;
mod triangle_mesh;
mod vertex_normals;
mod write;

pub use generate::{blob::blob, shapes, sphere_mesh::uv_sphere, terrain::terrain};
pub use mesh_file::{MeshError, MeshFile, MeshObject};
pub use ply_write::{save_ply, PlyFormat};
pub use read::{load_mesh, load_mesh_file};
pub use serialized::{parse_serialized, read_serialized};
pub use shared_buffer::SharedBuffer;
pub use triangle_mesh::TriangleMesh;
pub use vertex_normals::angle_weighted_normals;
pub use write::{save_mesh, save_obj, MeshFormat};
