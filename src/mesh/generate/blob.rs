//! A sphere displaced along its normals by smooth bumps at several scales: a closed, curved
//! large mesh for benchmarks, beside the terrain's open height field.

use glam::Vec3;

use super::sphere_mesh::uv_sphere;
use crate::mesh::triangle_mesh::TriangleMesh;

/// Bumps of up to this fraction of the radius.
const RELIEF: f32 = 0.2;

/// At least `min_triangles` triangles around `center`, of mean radius `radius`, with vertex
/// normals averaged from the displaced faces.
pub fn blob(center: Vec3, radius: f32, min_triangles: usize) -> TriangleMesh {
    let sphere = uv_sphere(Vec3::ZERO, 1.0, min_triangles);
    let positions: Vec<Vec3> =
        sphere.positions.iter().map(|&d| center + radius * (1.0 + RELIEF * bumps(d)) * d).collect();
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for triangle in &sphere.triangles {
        let [a, b, c] = triangle.map(|i| positions[i as usize]);
        let area_weighted = (b - a).cross(c - a);
        triangle.iter().for_each(|&i| normals[i as usize] += area_weighted);
    }
    let normals =
        normals.into_iter().zip(&sphere.positions).map(|(n, &d)| n.try_normalize().unwrap_or(d)).collect();
    TriangleMesh {
        positions: positions.into(),
        triangles: sphere.triangles,
        normals: Some(normals),
        uvs: None,
    }
}

/// Octaves of sine waves along fixed directions, in [-1, 1].
fn bumps(direction: Vec3) -> f32 {
    (0..6)
        .map(|octave| {
            let angle = 2.1 * octave as f32 + 0.3;
            let axis = Vec3::new(angle.cos(), 0.6 * (1.7 * angle).sin(), angle.sin()).normalize();
            let frequency = 2.0 * 2f32.powi(octave);
            0.5f32.powi(octave + 1) * (frequency * axis.dot(direction) + octave as f32).sin()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_outward_and_within_its_relief() {
        let center = Vec3::new(0.5, -1.0, 2.0);
        let mesh = blob(center, 2.0, 20_000);
        assert!(mesh.triangles.len() >= 20_000);
        let normals = mesh.normals.as_ref().unwrap();
        for triangle in &mesh.triangles {
            let [a, b, c] = triangle.map(|i| mesh.positions[i as usize]);
            let face = (b - a).cross(c - a);
            assert!(face.dot((a + b + c) / 3.0 - center) > 0.0, "faces outward");
            assert!(
                triangle.iter().all(|&i| normals[i as usize].dot(face) > 0.0),
                "normals on the face's side"
            );
        }
        for p in &mesh.positions {
            let r = (*p - center).length() / 2.0;
            assert!((1.0 - RELIEF..=1.0 + RELIEF).contains(&r), "{r}");
        }
        let spread = mesh
            .positions
            .iter()
            .map(|p| (*p - center).length())
            .fold((f32::MAX, 0f32), |(lo, hi), r| (lo.min(r), hi.max(r)));
        assert!(spread.1 - spread.0 > 0.2, "displaced: {spread:?}");
    }
}
