//! Instancing: a scene that places one mesh three times through `[[instance]]` against the same
//! scene with the three copies written out as meshes of their own. The same rays find the same
//! hits (distance, normals, which copy), the images agree block by block, and a thousand copies
//! cost about the memory of one.

use glam::{Affine3A, Quat, Vec2, Vec3};
use veach::mesh::PlyFormat;
use veach::mesh::{save_mesh, MeshFormat, TriangleMesh};
use veach::mesh::{terrain, uv_sphere};
use veach::scene::Scene;
use veach::settings::RenderSection;

use crate::support::common::{block_estimates, render_loaded, scratch, write};

const HEADER: &str = "[camera]\neye = [0.0, 2.5, 5.0]\ntarget = [0.0, 0.3, 0.0]\nfov = 45.0\n\
[film]\nwidth = 48\nheight = 32\n\
[[material]]\nname = \"metal\"\ntype = \"ggx\"\nreflectance = [0.9, 0.8, 0.7]\nalpha = 0.3\n\
[[mesh]]\nfile = \"floor.obj\"\n\
[[mesh]]\nfile = \"light.obj\"\nemission = [4.0, 4.0, 4.0]\n";

/// Scale, rotate, translate: non-uniform scales and rotations about tilted axes, so that
/// normals must go through the inverse transpose.
fn placements() -> Vec<(Vec3, [f32; 4], Vec3)> {
    vec![
        (Vec3::new(0.6, 1.0, 0.8), [0.0, 1.0, 0.0, 30.0], Vec3::new(-1.2, 0.5, 0.0)),
        (Vec3::new(1.0, 0.5, 1.0), [1.0, 1.0, 0.0, 45.0], Vec3::new(0.3, 0.6, -0.5)),
        (Vec3::splat(0.4), [0.0, 0.0, 1.0, -20.0], Vec3::new(1.3, 0.4, 0.6)),
    ]
}

fn affine((scale, [x, y, z, degrees], translate): (Vec3, [f32; 4], Vec3)) -> Affine3A {
    let rotation = Quat::from_axis_angle(Vec3::new(x, y, z).normalize(), degrees.to_radians());
    Affine3A::from_scale_rotation_translation(scale, rotation, translate)
}

/// The copy written out: positions moved, normals by the inverse transpose, left unnormalised
/// so that interpolating them is the instance's interpolation, transformed.
fn flattened(mesh: &TriangleMesh, transform: &Affine3A) -> TriangleMesh {
    let normal_matrix = transform.matrix3.inverse().transpose();
    TriangleMesh {
        positions: mesh.positions.iter().map(|&p| transform.transform_point3(p)).collect(),
        triangles: mesh.triangles.clone(),
        normals: mesh.normals.as_ref().map(|n| n.iter().map(|&n| normal_matrix.mul_vec3(n)).collect()),
        uvs: mesh.uvs.clone(),
    }
}

fn save_ply(mesh: &TriangleMesh, path: &std::path::Path) {
    save_mesh(mesh, path, MeshFormat::Ply(PlyFormat::BinaryLittleEndian), &Default::default()).unwrap();
}

const LIGHT: &str = "v -0.5 3 -0.5\nv 0.5 3 -0.5\nv 0.5 3 0.5\nv -0.5 3 0.5\nf 1 4 3\nf 1 3 2\n";

/// The instanced scene and the flattened one, in `dir`.
fn scenes(dir: &std::path::Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let floor = terrain(200);
    save_mesh(&floor, &dir.join("floor.obj"), MeshFormat::Obj, &Default::default()).unwrap();
    write(dir, "light.obj", LIGHT);
    let blob = uv_sphere(Vec3::ZERO, 0.5, 400);
    save_ply(&blob, &dir.join("blob.ply"));
    let transforms: Vec<String> = placements()
        .iter()
        .map(|(s, r, t)| {
            format!(
                "{{ scale = [{}, {}, {}], rotate = {r:?}, translate = [{}, {}, {}] }}",
                s.x, s.y, s.z, t.x, t.y, t.z
            )
        })
        .collect();
    let instanced = format!(
        "{HEADER}[[mesh]]\nname = \"blob\"\nfile = \"blob.ply\"\nmaterial = \"metal\"\n\
[[instance]]\nmesh = \"blob\"\ntransforms = [{}]\n",
        transforms.join(", ")
    );
    let mut flat = HEADER.to_string();
    for (index, placement) in placements().into_iter().enumerate() {
        save_ply(&flattened(&blob, &affine(placement)), &dir.join(format!("copy{index}.ply")));
        flat.push_str(&format!("[[mesh]]\nfile = \"copy{index}.ply\"\nmaterial = \"metal\"\n"));
    }
    (write(dir, "instanced.toml", &instanced), write(dir, "flat.toml", &flat))
}

fn close(a: Vec3, b: Vec3, tolerance: f32) -> bool {
    (a - b).length() <= tolerance * a.length().max(b.length()).max(1.0)
}

#[test]
fn instanced_hits_match_the_flattened_copies() {
    let dir = scratch("instances-hits");
    let (instanced, flat) = scenes(&dir);
    let instanced = Scene::load(&instanced).unwrap().scene;
    let flat = Scene::load(&flat).unwrap().scene;
    assert_eq!(instanced.prototypes.len(), 1);
    let first_instance = instanced.shapes.len() - 3;
    let first_copy = flat.shapes.len() - 3;
    let mut copies_hit = [0; 3];
    for y in 0..64 {
        for x in 0..96 {
            let ray = instanced.camera.ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5) * 0.5);
            let (a, b) = (instanced.tracer.intersect(&ray), flat.tracer.intersect(&ray));
            let (Some(a), Some(b)) = (a, b) else {
                assert_eq!(a.is_some(), b.is_some(), "pixel {x},{y}: hit in one scene only");
                continue;
            };
            assert!((a.t - b.t).abs() <= 1e-5 * b.t, "pixel {x},{y}: t {} vs {}", a.t, b.t);
            let (pa, pb) = (instanced.surface(&ray, &a), flat.surface(&ray, &b));
            // Each distance is good to 1e-5 of itself, so the points are to 1e-5 of the distance.
            let apart = (pa.position - pb.position).length();
            assert!(apart <= 2e-5 * b.t, "pixel {x},{y}: {} vs {}", pa.position, pb.position);
            assert!(close(pa.geometric_normal, pb.geometric_normal, 1e-5), "pixel {x},{y}: normal");
            // Interpolated at barycentrics that differ by up to ~1e-4 (the points differ as above,
            // more at grazing angles); a normal transformed the wrong way is off by ~0.1.
            assert!(close(pa.shading.normal, pb.shading.normal, 1e-3), "pixel {x},{y}: shading normal");
            match a.instance {
                Some(instance) => {
                    let copy = instance.0 as usize - first_instance;
                    assert_eq!(b.geometry.0 as usize, first_copy + copy, "pixel {x},{y}: which copy");
                    copies_hit[copy] += 1;
                }
                None => assert_eq!(a.geometry, b.geometry, "pixel {x},{y}"),
            }
        }
    }
    assert!(copies_hit.iter().all(|&n| n > 20), "every copy is seen: {copies_hit:?}");
}

#[test]
fn instanced_and_flattened_images_agree_block_by_block() {
    let dir = scratch("instances-images");
    let (instanced, flat) = scenes(&dir);
    let overrides = |seed| RenderSection { spp: Some(256), seed: Some(seed), ..Default::default() };
    let a = render_loaded(&Scene::load(&instanced).unwrap(), &overrides(1), 2);
    let b = render_loaded(&Scene::load(&flat).unwrap(), &overrides(2), 2);
    let (blocks_a, blocks_b) = (block_estimates(&a, &|_, _| true), block_estimates(&b, &|_, _| true));
    for (index, (a, b)) in blocks_a.iter().zip(&blocks_b).enumerate() {
        let ((mean_a, error_a), (mean_b, error_b)) = (a.unwrap(), b.unwrap());
        let sigma = (error_a * error_a + error_b * error_b).powf(0.5);
        let difference = (mean_a - mean_b).abs();
        assert!(
            difference.cmple(5.0 * sigma + 1e-9).all(),
            "block {index}: {mean_a} vs {mean_b} (σ {sigma})"
        );
    }
}

#[test]
fn a_thousand_copies_cost_about_the_memory_of_one() {
    let dir = scratch("instances-memory");
    save_ply(&uv_sphere(Vec3::ZERO, 0.02, 100_000), &dir.join("tree.ply"));
    write(&dir, "floor.obj", "v -2 0 -2\nv 2 0 -2\nv 2 0 2\nv -2 0 2\nf 1 3 2\nf 1 4 3\n");
    write(&dir, "light.obj", LIGHT);
    let peak = |copies: usize| {
        let transforms: Vec<String> = (0..copies)
            .map(|i| {
                format!(
                    "{{ translate = [{}, 0.05, {}] }}",
                    (i % 32) as f32 * 0.1 - 1.6,
                    (i / 32) as f32 * 0.1 - 1.6
                )
            })
            .collect();
        let scene = format!(
            "{HEADER}[[mesh]]\nname = \"tree\"\nfile = \"tree.ply\"\n[[instance]]\nmesh = \"tree\"\ntransforms = [{}]\n",
            transforms.join(", ")
        );
        let path = write(&dir, &format!("forest-{copies}.toml"), &scene);
        let stats = dir.join(format!("stats-{copies}.json"));
        let output = std::process::Command::new(env!("CARGO_BIN_EXE_veach"))
            .arg("render")
            .arg(&path)
            .args(["--spp", "1", "-o"])
            .arg(dir.join(format!("forest-{copies}.exr")))
            .arg("--stats")
            .arg(&stats)
            .output()
            .unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
        json["peak_memory_bytes"].as_u64().expect("Linux reports the peak")
    };
    let (one, thousand) = (peak(1), peak(1000));
    assert!(thousand as f64 <= 1.3 * one as f64, "1000 copies: {thousand} bytes, one: {one} bytes");
}

#[test]
fn emissive_or_unknown_prototypes_are_refused() {
    let dir = scratch("instances-bad");
    write(&dir, "floor.obj", "v -2 0 -2\nv 2 0 -2\nv 2 0 2\nf 1 3 2\n");
    write(&dir, "light.obj", "v -0.5 3 -0.5\nv 0.5 3 -0.5\nv 0.5 3 0.5\nf 1 3 2\n");
    let cases = [
        (
            "[[mesh]]\nname = \"lamp\"\nfile = \"light.obj\"\nemission = [1, 1, 1]\n[[instance]]\nmesh = \"lamp\"\ntransforms = [{ translate = [0, 1, 0] }]\n",
            "mesh \"lamp\" is emissive and instanced",
        ),
        ("[[instance]]\nmesh = \"nothing\"\ntransforms = [{ translate = [0, 1, 0] }]\n", "no [[mesh]] is named \"nothing\""),
        (
            "[[mesh]]\nname = \"f\"\nfile = \"floor.obj\"\n[[instance]]\nmesh = \"f\"\ntransforms = [{ scale = 0 }]\n",
            "flattens the mesh",
        ),
    ];
    for (index, (tail, expected)) in cases.iter().enumerate() {
        let path = write(&dir, &format!("bad{index}.toml"), &format!("{HEADER}{tail}"));
        let message = Scene::load(&path).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(message.contains(expected) && message.contains(&format!("bad{index}.toml:")), "{message}");
    }
}
