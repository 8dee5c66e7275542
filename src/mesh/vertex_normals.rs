//! Vertex normals for a mesh that has none, as Mitsuba 3 computes them: each vertex's normal is
//! the sum of its triangles' unit normals, each weighted by the triangle's angle at the vertex.

use glam::Vec3;

/// One normal per position; zero where a vertex's triangles are all degenerate or cancel, which
/// shading takes as "no vertex normal" (it falls back on the triangle's own).
pub fn angle_weighted_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for triangle in triangles {
        let [a, b, c] = triangle.map(|i| positions[i as usize]);
        let Some(normal) = (b - a).cross(c - a).try_normalize() else { continue };
        for corner in 0..3 {
            let at = positions[triangle[corner] as usize];
            let next = positions[triangle[(corner + 1) % 3] as usize];
            let previous = positions[triangle[(corner + 2) % 3] as usize];
            let (Some(to_next), Some(to_previous)) =
                ((next - at).try_normalize(), (previous - at).try_normalize())
            else {
                continue;
            };
            sums[triangle[corner] as usize] += normal * unit_angle(to_next, to_previous);
        }
    }
    sums.iter().map(|sum| sum.normalize_or_zero()).collect()
}

/// The angle between two unit vectors, from half the chord between them: accurate near 0 and
/// π, where the arccosine of their dot product is not.
fn unit_angle(a: Vec3, b: Vec3) -> f32 {
    if a.dot(b) < 0.0 {
        std::f32::consts::PI - 2.0 * ((a + b).length() / 2.0).min(1.0).asin()
    } else {
        2.0 * ((a - b).length() / 2.0).min(1.0).asin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mitsuba 3.9.1's vertex normals of this OBJ without normals (`mi.traverse(shape)`):
    /// the three triangles at vertex 0 differ in area and angle, so area weights give another.
    #[test]
    fn normals_are_mitsubas_angle_weighted_ones() {
        let positions = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.0, 0.0, 3.0), Vec3::new(-2.0, 0.5, 0.0)];
        let triangles = [[0, 1, 2], [0, 3, 1], [0, 2, 4]];
        let mitsuba = [
            Vec3::new(0.0, 0.47670475, 0.8790634),
            Vec3::new(0.0, 0.84655, 0.5323093),
            Vec3::Z,
            Vec3::Y,
            Vec3::Z,
        ];
        let normals = angle_weighted_normals(&positions, &triangles);
        for (vertex, (got, expected)) in normals.iter().zip(mitsuba).enumerate() {
            assert!((*got - expected).length() < 1e-6, "vertex {vertex}: {got} against {expected}");
        }
    }

    #[test]
    fn degenerate_triangles_add_nothing() {
        let positions = [Vec3::ZERO, Vec3::X, Vec3::X, Vec3::new(5.0, 5.0, 5.0)];
        let normals = angle_weighted_normals(&positions, &[[0, 1, 2]]);
        assert!(normals.iter().all(|n| *n == Vec3::ZERO), "{normals:?}");
    }
}
