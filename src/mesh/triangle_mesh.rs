//! A triangle mesh: positions, triangles, and optional shading normals and texture coordinates.

use glam::{Vec2, Vec3};

use super::shared_buffer::SharedBuffer;

/// Positions and counter-clockwise triangles, with optional per-vertex shading normals. Embree
/// reads the positions and triangles in place: the renderer and Embree share one copy.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    pub positions: SharedBuffer<Vec3>,
    pub triangles: SharedBuffer<[u32; 3]>,
    pub normals: Option<Vec<Vec3>>,
    /// Texture coordinates per vertex, v pointing down the image (row 0 at v = 0), as Mitsuba
    /// reads them; `None` for a mesh without them.
    pub uvs: Option<Vec<Vec2>>,
}

impl TriangleMesh {
    /// Axis-aligned bounds as (min, max); `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))))
    }

    /// One mesh holding all of `meshes`; normals and texture coordinates are kept only if
    /// every mesh has them.
    pub fn merged<'a>(meshes: impl IntoIterator<Item = &'a TriangleMesh>) -> TriangleMesh {
        let (mut positions, mut triangles) = (Vec::new(), Vec::new());
        let (mut normals, mut uvs) = (Some(Vec::new()), Some(Vec::new()));
        for mesh in meshes {
            let base = positions.len() as u32;
            positions.extend_from_slice(&mesh.positions);
            triangles.extend(mesh.triangles.iter().map(|t| t.map(|v| v + base)));
            normals = normals.zip(mesh.normals.as_ref()).map(|(mut all, n)| {
                all.extend(n);
                all
            });
            uvs = uvs.zip(mesh.uvs.as_ref()).map(|(mut all, uv)| {
                all.extend(uv);
                all
            });
        }
        TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals, uvs }
    }

    pub fn triangle(&self, index: usize) -> [Vec3; 3] {
        self.triangles[index].map(|v| self.positions[v as usize])
    }
}
