//! The meshes of Mitsuba 3's `rectangle`, `cube` and `disk` shapes, counter-clockwise seen from
//! outside, with Mitsuba's texture coordinates.

use glam::{Vec2, Vec3};

use crate::mesh::TriangleMesh;

/// [-1, 1]² at z = 0, facing +z; (u, v) = ((x + 1) / 2, (y + 1) / 2).
pub fn rectangle() -> TriangleMesh {
    let corners = [Vec2::new(-1.0, -1.0), Vec2::new(1.0, -1.0), Vec2::new(1.0, 1.0), Vec2::new(-1.0, 1.0)];
    TriangleMesh {
        positions: corners.iter().map(|c| c.extend(0.0)).collect(),
        triangles: vec![[0, 1, 2], [0, 2, 3]].into(),
        normals: None,
        uvs: Some(corners.iter().map(|c| (*c + 1.0) / 2.0).collect()),
    }
}

/// [-1, 1]³ as Mitsuba builds it: face s has the corners `CUBE_CORNERS[4s..4s + 4]` (bit k of
/// a corner is the sign of axis k), each face mapped onto [0, 1]² alike.
pub fn cube() -> TriangleMesh {
    const CUBE_CORNERS: [u32; 24] = [1, 5, 4, 0, 3, 2, 6, 7, 1, 3, 7, 5, 5, 7, 6, 4, 4, 6, 2, 0, 3, 1, 0, 2];
    const FACE_UVS: [Vec2; 4] =
        [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)];
    let sign = |corner: u32, axis: u32| if corner >> axis & 1 == 1 { 1.0 } else { -1.0 };
    let positions = CUBE_CORNERS.iter().map(|&c| Vec3::new(sign(c, 0), sign(c, 1), sign(c, 2))).collect();
    let triangles =
        (0..6u32).flat_map(|s| [[4 * s, 4 * s + 1, 4 * s + 2], [4 * s + 3, 4 * s, 4 * s + 2]]).collect();
    TriangleMesh { positions, triangles, normals: None, uvs: Some(FACE_UVS.repeat(6)) }
}

/// Rim points of the disk: its polygon then lies within r·π²/(2n²) ≈ 2.9e-7 r of the circle and
/// its area within 4e-7 of π r², the rounding of f32 points on the circle itself.
pub const DISK_SEGMENTS: u32 = 4096;

/// The unit disk at z = 0, facing +z: a fan of `DISK_SEGMENTS` triangles around its centre,
/// with Mitsuba's polar (u, v) = (r, φ / 2π). Each triangle has a centre of its own at the
/// middle of its angles, and the rim's first point is repeated at v = 1, so that interpolated
/// coordinates stay within 1 / (2 · DISK_SEGMENTS) of the polar ones.
pub fn disk() -> TriangleMesh {
    let n = DISK_SEGMENTS;
    let rim = (0..=n).map(|i| {
        let (sin, cos) = (std::f64::consts::TAU * i as f64 / n as f64).sin_cos();
        let point = if i == n { Vec3::X } else { Vec3::new(cos as f32, sin as f32, 0.0) };
        (point, Vec2::new(1.0, i as f32 / n as f32))
    });
    let centres = (0..n).map(|i| (Vec3::ZERO, Vec2::new(0.0, (i as f32 + 0.5) / n as f32)));
    let (positions, uvs): (Vec<Vec3>, Vec<Vec2>) = rim.chain(centres).unzip();
    let triangles: Vec<[u32; 3]> = (0..n).map(|i| [n + 1 + i, i, i + 1]).collect();
    TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals: None, uvs: Some(uvs) }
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
        let rim = &disk.positions[..=DISK_SEGMENTS as usize];
        assert!(rim.iter().all(|p| (p.length() - 1.0).abs() < 2e-7 && p.z == 0.0));
    }

    #[test]
    fn texture_coordinates_are_mitsubas_rectangle_cube_and_polar_disk() {
        let rectangle = rectangle();
        let uvs = rectangle.uvs.as_ref().unwrap();
        for (p, uv) in rectangle.positions.iter().zip(uvs) {
            assert_eq!(*uv, Vec2::new((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0));
        }
        // Mitsuba's first cube face is y = −1, its first corner (1, −1, −1) at uv (0, 1).
        let cube = cube();
        assert_eq!(cube.positions[0], Vec3::new(1.0, -1.0, -1.0));
        assert_eq!(cube.uvs.as_ref().unwrap()[0], Vec2::new(0.0, 1.0));
        assert!((0..2).all(|t| face_normal(&cube, t) == -Vec3::Y));
        // A point inside a fan triangle: its interpolated (u, v) is its polar (r, φ / 2π).
        let disk = disk();
        let uvs = disk.uvs.as_ref().unwrap();
        for t in [0usize, 1000, 4095] {
            let [a, b, c] = disk.triangles[t].map(|i| i as usize);
            let (weights, corners) = ([0.2f32, 0.5, 0.3], [a, b, c]);
            let point: Vec3 = (0..3).map(|k| weights[k] * disk.positions[corners[k]]).sum();
            let uv: Vec2 = (0..3).map(|k| weights[k] * uvs[corners[k]]).sum();
            let polar = Vec2::new(
                point.length(),
                point.y.atan2(point.x).rem_euclid(std::f32::consts::TAU) / std::f32::consts::TAU,
            );
            assert!(
                (uv - polar).abs().max_element() < 1.0 / DISK_SEGMENTS as f32,
                "triangle {t}: {uv} vs {polar}"
            );
        }
    }
}
