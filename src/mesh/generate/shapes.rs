//! The meshes of Mitsuba 3's `rectangle` and `cube` shapes, counter-clockwise seen from outside.

use glam::Vec3;

use crate::mesh::TriangleMesh;

/// [-1, 1]² at z = 0, facing +z.
pub fn rectangle() -> TriangleMesh {
    let positions = vec![
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    TriangleMesh { positions: positions.into(), triangles: vec![[0, 1, 2], [0, 2, 3]].into(), normals: None }
}

/// [-1, 1]³, each face two triangles facing out.
pub fn cube() -> TriangleMesh {
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let normal = Vec3::AXES[axis] * sign;
            // u × v = normal, so the corners below go counter-clockwise seen from outside.
            let u = Vec3::AXES[(axis + 1) % 3] * sign;
            let v = normal.cross(u);
            let base = positions.len() as u32;
            positions.extend([-u - v, u - v, u + v, v - u].map(|corner| normal + corner));
            triangles.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
        }
    }
    TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals: None }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn face_normal(mesh: &TriangleMesh, index: usize) -> Vec3 {
        let [a, b, c] = mesh.triangle(index);
        (b - a).cross(c - a).normalize()
    }

    #[test]
    fn the_rectangle_faces_plus_z_and_the_cube_faces_out() {
        let rectangle = rectangle();
        assert!((0..2).all(|t| face_normal(&rectangle, t) == Vec3::Z));
        let cube = cube();
        assert_eq!(cube.triangles.len(), 12);
        for t in 0..12 {
            let [a, b, c] = cube.triangle(t);
            let center = (a + b + c) / 3.0;
            assert!(face_normal(&cube, t).dot(center) > 0.9, "triangle {t} faces out");
            assert!([a, b, c].iter().all(|p| p.abs().max_element() == 1.0));
        }
    }
}
