//! A triangle mesh: positions, triangles and optional shading normals.

use glam::Vec3;

use super::shared_buffer::SharedBuffer;

/// Positions and counter-clockwise triangles, with optional per-vertex shading normals. Embree
/// reads the positions and triangles in place: the renderer and Embree share one copy.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    pub positions: SharedBuffer<Vec3>,
    pub triangles: SharedBuffer<[u32; 3]>,
    pub normals: Option<Vec<Vec3>>,
}

impl TriangleMesh {
    /// Axis-aligned bounds as (min, max); `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))))
    }

    /// One mesh holding all of `meshes`; normals are kept only if every mesh has them.
    pub fn merged<'a>(meshes: impl IntoIterator<Item = &'a TriangleMesh>) -> TriangleMesh {
        let (mut positions, mut triangles) = (Vec::new(), Vec::new());
        let mut normals = Some(Vec::new());
        for mesh in meshes {
            let base = positions.len() as u32;
            positions.extend_from_slice(&mesh.positions);
            triangles.extend(mesh.triangles.iter().map(|t| t.map(|v| v + base)));
            normals = normals.zip(mesh.normals.as_ref()).map(|(mut all, n)| {
                all.extend(n);
                all
            });
        }
        TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals }
    }

    pub fn triangle(&self, index: usize) -> [Vec3; 3] {
        self.triangles[index].map(|v| self.positions[v as usize])
    }
}
