//! A UV sphere as a triangle mesh with smooth vertex normals.

use glam::Vec3;
use std::f32::consts::{PI, TAU};

use crate::mesh::triangle_mesh::TriangleMesh;

/// At least `min_triangles` triangles, wound counter-clockwise seen from outside.
pub fn uv_sphere(center: Vec3, radius: f32, min_triangles: usize) -> TriangleMesh {
    // 4 · rings · (rings − 1) triangles with segments = 2 · rings (the poles have no quads).
    let rings = (min_triangles.max(8) as f32 / 4.0).sqrt().ceil() as u32 + 1;
    let segments = 2 * rings;
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for ring in 0..=rings {
        let theta = PI * ring as f32 / rings as f32;
        for segment in 0..=segments {
            let phi = TAU * segment as f32 / segments as f32;
            let normal = Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
            normals.push(normal);
            positions.push(center + radius * normal);
        }
    }
    let stride = segments + 1;
    let mut triangles = Vec::new();
    for ring in 0..rings {
        for segment in 0..segments {
            let a = ring * stride + segment;
            let (b, c, d) = (a + 1, a + stride, a + stride + 1);
            if ring != 0 {
                triangles.push([a, c, b]);
            }
            if ring != rings - 1 {
                triangles.push([b, c, d]);
            }
        }
    }
    TriangleMesh {
        positions: positions.into(),
        triangles: triangles.into(),
        normals: Some(normals),
        uvs: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangles_face_outward_and_lie_on_the_sphere() {
        let center = Vec3::new(1.0, 2.0, 3.0);
        let mesh = uv_sphere(center, 0.5, 500);
        assert!(mesh.triangles.len() >= 500);
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            let normal = (b - a).cross(c - a);
            assert!(normal.length() > 0.0, "no degenerate triangles");
            assert!(normal.dot((a + b + c) / 3.0 - center) > 0.0, "faces outward");
        }
        assert!(mesh.positions.iter().all(|p| ((*p - center).length() - 0.5).abs() < 1e-5));
    }
}
