//! The meshes of Mitsuba 3's `rectangle`, `cube` and `disk` shapes, counter-clockwise seen from
//! outside.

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
    TriangleMesh {
        positions: positions.into(),
        triangles: vec![[0, 1, 2], [0, 2, 3]].into(),
        normals: None,
        uvs: None,
    }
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
    TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals: None, uvs: None }
}

/// Rim points of the disk: its polygon then lies within r·π²/(2n²) ≈ 2.9e-7 r of the circle and
/// its area within 4e-7 of π r², the rounding of f32 points on the circle itself.
pub const DISK_SEGMENTS: u32 = 4096;

/// The unit disk at z = 0, facing +z: a fan of `DISK_SEGMENTS` triangles around its centre.
pub fn disk() -> TriangleMesh {
    let rim = (0..DISK_SEGMENTS).map(|i| {
        let (sin, cos) = (std::f64::consts::TAU * i as f64 / DISK_SEGMENTS as f64).sin_cos();
        Vec3::new(cos as f32, sin as f32, 0.0)
    });
    let positions: Vec<Vec3> = std::iter::once(Vec3::ZERO).chain(rim).collect();
    let triangles: Vec<[u32; 3]> =
        (0..DISK_SEGMENTS).map(|i| [0, 1 + i, 1 + (i + 1) % DISK_SEGMENTS]).collect();
    TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals: None, uvs: None }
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

    #[test]
    fn the_disk_faces_plus_z_and_its_area_is_pi_within_float_rounding() {
        let disk = disk();
        let mut area = 0.0f64;
        for t in 0..disk.triangles.len() {
            let [a, b, c] = disk.triangle(t);
            assert!(face_normal(&disk, t).dot(Vec3::Z) > 0.999, "triangle {t} faces +z");
            area += 0.5 * (b - a).cross(c - a).length() as f64;
        }
        assert!((area / std::f64::consts::PI - 1.0).abs() < 1e-6, "area {area}");
        assert!(disk.positions.iter().skip(1).all(|p| (p.length() - 1.0).abs() < 2e-7 && p.z == 0.0));
    }
}
