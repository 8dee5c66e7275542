//! A procedural height-field mesh of any size, for benchmarks that need millions of triangles.

use glam::{Vec2, Vec3};

use crate::mesh::triangle_mesh::TriangleMesh;

/// A terrain over [-1, 1]² in x and z with at least `min_triangles` triangles, facing +y.
pub fn terrain(min_triangles: usize) -> TriangleMesh {
    let cells = ((min_triangles.max(2) as f64 / 2.0).sqrt().ceil()) as u32;
    let side = cells + 1;
    let mut positions = Vec::with_capacity((side * side) as usize);
    for j in 0..side {
        for i in 0..side {
            let xz = Vec2::new(i as f32, j as f32) * (2.0 / cells as f32) - Vec2::ONE;
            positions.push(Vec3::new(xz.x, height(xz), xz.y));
        }
    }
    let mut triangles = Vec::with_capacity((2 * cells * cells) as usize);
    for j in 0..cells {
        for i in 0..cells {
            let corner = j * side + i;
            let (a, b, c, d) = (corner, corner + 1, corner + side, corner + side + 1);
            // Counter-clockwise seen from +y.
            triangles.push([a, c, b]);
            triangles.push([b, c, d]);
        }
    }
    TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals: None, uvs: None }
}

/// Octaves of rotated sine ridges: smooth hills with detail down to small scales.
fn height(xz: Vec2) -> f32 {
    (0..7)
        .map(|octave| {
            let angle = 1.3 * octave as f32 + 0.4;
            let direction = Vec2::new(angle.cos(), angle.sin());
            let frequency = 3.0 * 2f32.powi(octave);
            let amplitude = 0.15 * 0.5f32.powi(octave);
            amplitude * (frequency * direction.dot(xz) + 0.7 * octave as f32).sin()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn has_the_requested_triangles_facing_up() {
        let mesh = terrain(1000);
        assert!(mesh.triangles.len() >= 1000 && mesh.triangles.len() < 1200);
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            assert!((b - a).cross(c - a).y > 0.0);
        }
    }
}
