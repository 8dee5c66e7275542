//! PLY: round trips through `save_mesh` and `veach convert` in every encoding, files written by
//! hand with the property types and layouts other exporters use, and files cut short or wrong.

use std::path::Path;
use std::process::Command;

use glam::Vec3;
use veach::mesh::PlyFormat;
use veach::mesh::{load_mesh, load_mesh_file, save_mesh, MeshFormat, TriangleMesh};
use veach::mesh::{terrain, uv_sphere};

use crate::support::common::scratch;

const FORMATS: [PlyFormat; 3] = [PlyFormat::Ascii, PlyFormat::BinaryLittleEndian, PlyFormat::BinaryBigEndian];

fn assert_same_mesh(a: &TriangleMesh, b: &TriangleMesh, what: &str) {
    let bits = |points: &[Vec3]| points.iter().map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<_>>();
    assert_eq!(a.positions.len(), b.positions.len(), "{what}: vertex count");
    let first_difference = bits(&a.positions).iter().zip(bits(&b.positions)).position(|(x, y)| *x != y);
    assert_eq!(first_difference, None, "{what}: first position that differs");
    assert!(a.triangles[..] == b.triangles[..], "{what}: triangles");
    let normal_bits = |m: &TriangleMesh| m.normals.as_ref().map(|n| bits(n));
    assert!(normal_bits(a) == normal_bits(b), "{what}: normals");
}

#[test]
fn meshes_round_trip_bit_for_bit_in_every_encoding() {
    let dir = scratch("round-trip");
    let meshes = [("terrain", terrain(5000)), ("sphere", uv_sphere(Vec3::new(0.5, -2.0, 1e-3), 0.37, 3000))];
    for (name, mesh) in &meshes {
        for format in FORMATS {
            let path = dir.join(format!("{name}-{format:?}.ply"));
            save_mesh(mesh, &path, MeshFormat::Ply(format), &Default::default()).unwrap();
            assert_same_mesh(
                &load_mesh(&path, &Default::default()).unwrap(),
                mesh,
                &format!("{name} {format:?}"),
            );
        }
    }
}

#[test]
fn convert_turns_obj_into_ply_and_back() {
    let dir = scratch("convert");
    let obj = dir.join("sphere.obj");
    save_mesh(&uv_sphere(Vec3::ZERO, 1.0, 2000), &obj, MeshFormat::Obj, &Default::default()).unwrap();
    let mesh = load_mesh(&obj, &Default::default()).unwrap();
    for flag in ["ascii", "binary-big-endian", "binary-little-endian"] {
        let ply = dir.join(format!("sphere-{flag}.ply"));
        let back = dir.join(format!("back-{flag}.obj"));
        let veach = |args: &[&Path], extra: &[&str]| {
            let output = Command::new(env!("CARGO_BIN_EXE_veach"))
                .arg("convert")
                .arg(args[0])
                .arg("-o")
                .arg(args[1])
                .args(extra)
                .output()
                .unwrap();
            assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        };
        veach(&[&obj, &ply], &["--ply-format", flag]);
        veach(&[&ply, &back], &[]);
        let header = format!("ply\nformat {} 1.0\n", flag.replace('-', "_"));
        assert!(std::fs::read(&ply).unwrap().starts_with(header.as_bytes()), "{flag}");
        assert_same_mesh(&load_mesh(&ply, &Default::default()).unwrap(), &mesh, flag);
        assert_same_mesh(&load_mesh(&back, &Default::default()).unwrap(), &mesh, flag);
    }
}

/// Little-endian bytes of each value, for hand-made binary bodies.
fn le(values: &[Value]) -> Vec<u8> {
    values.iter().flat_map(Value::bytes).collect()
}

enum Value {
    U8(u8),
    U32(u32),
    I32(i32),
    F32(f32),
    F64(f64),
    I16(i16),
}

impl Value {
    fn bytes(&self) -> Vec<u8> {
        match *self {
            Value::U8(v) => vec![v],
            Value::U32(v) => v.to_le_bytes().to_vec(),
            Value::I32(v) => v.to_le_bytes().to_vec(),
            Value::F32(v) => v.to_le_bytes().to_vec(),
            Value::F64(v) => v.to_le_bytes().to_vec(),
            Value::I16(v) => v.to_le_bytes().to_vec(),
        }
    }
}

/// Double coordinates, an unknown property between them and a list property on vertices, a
/// quad with uint counts under the name `vertex_index`, and an unknown element before the faces.
fn exporter_style_file() -> Vec<u8> {
    use Value::*;
    let mut bytes = b"ply\r\nformat binary_little_endian 1.0\r\ncomment from elsewhere\r\nobj_info x\r\n\
element vertex 4\r\nproperty double x\r\nproperty short confidence\r\nproperty double y\r\nproperty double z\r\n\
property list uchar float extras\r\nproperty float u\r\nproperty float v\r\n\
element material 2\r\nproperty list uchar uchar name\r\nproperty int id\r\n\
element face 2\r\nproperty uchar flags\r\nproperty list uint int vertex_index\r\nend_header\r\n"
        .to_vec();
    for (i, [x, y, z]) in
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.1], [0.0, 1.0, 0.0]].into_iter().enumerate()
    {
        let extras: Vec<Value> = (0..i).map(|k| F32(k as f32)).collect();
        bytes.extend(le(&[F64(x), I16(-7), F64(y), F64(z), U8(i as u8)]));
        bytes.extend(le(&extras));
        bytes.extend(le(&[F32(0.5), F32(0.25)]));
    }
    bytes.extend(le(&[U8(3), U8(b'a'), U8(b'b'), U8(b'c'), I32(1), U8(0), I32(2)]));
    bytes.extend(le(&[U8(9), U32(4), I32(0), I32(1), I32(2), I32(3), U8(1), U32(3), I32(3), I32(2), I32(0)]));
    bytes
}

#[test]
fn reads_what_other_exporters_write() {
    let dir = scratch("exporters");
    let path = dir.join("quad.ply");
    std::fs::write(&path, exporter_style_file()).unwrap();
    let mesh = load_mesh(&path, &Default::default()).unwrap();
    let expected = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.1], [0.0, 1.0, 0.0]];
    assert_eq!(mesh.positions.iter().map(|p| p.to_array()).collect::<Vec<_>>(), expected);
    assert_eq!(&mesh.triangles[..], &[[0, 1, 2], [0, 2, 3], [3, 2, 0]]);
    assert!(mesh.normals.is_none());
    let ascii = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
property float nx\nproperty float ny\nproperty float nz\nelement face 1\nproperty list uchar int vertex_indices\n\
end_header\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1e0 0 0 0.6 0.8\n3 0 1 2\n";
    let path = dir.join("ascii.ply");
    std::fs::write(&path, ascii).unwrap();
    let file = load_mesh_file(&path, &Default::default()).unwrap();
    assert_eq!(file.models.len(), 1);
    assert_eq!(file.models[0].name, "ascii");
    assert_eq!(file.models[0].mesh.normals.as_ref().unwrap()[2], Vec3::new(0.0, 0.6, 0.8));
}

fn load_error(dir: &Path, name: &str, bytes: &[u8]) -> String {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    match load_mesh(&path, &Default::default()) {
        Ok(mesh) => panic!("{name} loaded: {} triangles", mesh.triangles.len()),
        Err(error) => error.to_string(),
    }
}

#[test]
fn a_file_cut_anywhere_is_refused_with_its_name() {
    let dir = scratch("truncated");
    let whole = exporter_style_file();
    let header_end = whole.windows(10).position(|w| w == b"end_header").unwrap();
    for length in 0..whole.len() {
        let message = load_error(&dir, "cut.ply", &whole[..length]);
        assert!(message.starts_with(&format!("{}", dir.join("cut.ply").display())), "{message}");
        if length > header_end + 12 {
            assert!(message.contains("truncated"), "cut at {length}: {message}");
        }
    }
    for format in [PlyFormat::BinaryLittleEndian, PlyFormat::BinaryBigEndian] {
        save_mesh(&terrain(8), &dir.join("binary.ply"), MeshFormat::Ply(format), &Default::default())
            .unwrap();
        let whole = std::fs::read(dir.join("binary.ply")).unwrap();
        for length in 0..whole.len() {
            load_error(&dir, "binary-cut.ply", &whole[..length]);
        }
    }
    let mut ascii = Vec::new();
    save_mesh(&terrain(50), &dir.join("small.ply"), MeshFormat::Ply(PlyFormat::Ascii), &Default::default())
        .unwrap();
    ascii.extend(std::fs::read(dir.join("small.ply")).unwrap());
    let message = load_error(&dir, "ascii-cut.ply", &ascii[..ascii.len() - 4]);
    assert!(message.contains(":") && message.contains("truncated"), "{message}");
}

#[test]
fn malformed_files_say_what_is_wrong() {
    let dir = scratch("malformed");
    let header = |body: &str| {
        format!(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
element face 1\nproperty list uchar int vertex_indices\nend_header\n{body}"
        )
    };
    let cases = [
        ("not-ply.ply", "plx\nformat ascii 1.0\nend_header\n".to_string(), "not a PLY file"),
        ("no-end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n".to_string(), "no end_header"),
        (
            "format.ply",
            "ply\nformat binary_middle_endian 1.0\nend_header\n".to_string(),
            "unknown PLY format",
        ),
        (
            "type.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n".to_string(),
            ":4: unknown property type",
        ),
        (
            "index.ply",
            header("0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
            ":13: face 0 of 1: vertex 3 does not exist (3 vertices)",
        ),
        ("negative.ply", header("0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), "vertex -1 does not exist"),
        ("corners.ply", header("0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), "2 corners, a face needs 3"),
        ("nan.ply", header("0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"), ":11: vertex 1 of 3: position"),
        (
            "word.ply",
            header("0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"),
            ":11: vertex 1 of 3: \"zero\" is not a number",
        ),
        (
            "huge.ply",
            header("0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").replace("face 1", "face 1000000000000"),
            "truncated",
        ),
    ];
    for (name, text, expected) in cases {
        let message = load_error(&dir, name, text.as_bytes());
        assert!(message.contains(expected), "{name}: {message}");
        assert_eq!(message.lines().count(), 1, "{message}");
    }
}

/// Triangles in the common binary layout (read in parallel) are checked like any others.
#[test]
fn binary_indices_out_of_range_are_refused() {
    use Value::*;
    let dir = scratch("binary-range");
    let header =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
    let vertices = [F32(0.0), F32(0.0), F32(0.0), F32(1.0), F32(0.0), F32(0.0), F32(0.0), F32(1.0), F32(0.0)];
    for (bad, shown) in [(I32(3), "vertex 3 does not exist"), (I32(-2), "vertex -2 does not exist")] {
        let mut bytes = header.as_bytes().to_vec();
        bytes.extend(le(&vertices));
        bytes.extend(le(&[U8(3), I32(0), I32(1), I32(2), U8(3), I32(2), bad, I32(0)]));
        let message = load_error(&dir, "range.ply", &bytes);
        assert!(message.contains(&format!("face 1 of 2: {shown} (3 vertices)")), "{message}");
    }
}

/// A scene renders the same from a mesh as OBJ and as binary PLY.
#[test]
fn a_scene_renders_the_same_from_ply_as_from_obj() {
    let dir = scratch("scene");
    let mesh = terrain(2000);
    save_mesh(&mesh, &dir.join("ground.obj"), MeshFormat::Obj, &Default::default()).unwrap();
    save_mesh(
        &mesh,
        &dir.join("ground.ply"),
        MeshFormat::Ply(PlyFormat::BinaryLittleEndian),
        &Default::default(),
    )
    .unwrap();
    let mut images = Vec::new();
    for file in ["ground.obj", "ground.ply"] {
        let scene = format!(
            "[camera]\neye = [0, 1.5, 2]\ntarget = [0, 0, 0]\nfov = 45.0\n[film]\nwidth = 24\nheight = 16\n\
[render]\nspp = 4\n[[mesh]]\nfile = \"{file}\"\n[[light]]\ntype = \"point\"\nposition = [0, 2, 0]\nintensity = [5, 5, 5]\n"
        );
        let path = dir.join(format!("{file}.toml"));
        std::fs::write(&path, scene).unwrap();
        let output = dir.join(format!("{file}.exr"));
        let status = Command::new(env!("CARGO_BIN_EXE_veach"))
            .args(["render"])
            .arg(&path)
            .arg("-o")
            .arg(&output)
            .status()
            .unwrap();
        assert!(status.success());
        images.push(veach::files::image_file::read_exr(&output).unwrap().2);
    }
    assert_eq!(images[0], images[1]);
}

#[test]
fn comments_are_opaque_to_their_line_end_and_faces_may_come_first() {
    let dir = scratch("ply-comments");
    let mesh = terrain(200);
    for format in FORMATS {
        let path = dir.join(format!("plain-{format:?}.ply"));
        save_mesh(&mesh, &path, MeshFormat::Ply(format), &Default::default()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let header_end = bytes.windows(11).position(|w| w == b"end_header\n").unwrap();
        let (header, body) = (&bytes[..header_end], &bytes[header_end..]);
        // Comments naming end_header, and bytes that are not text, before the real end.
        let tricky = [
            &b"comment made by a tool whose last word is end_header\n"[..],
            b"obj_info end_header \xff\xfe\n",
            b"comment\tend_header\n",
        ]
        .concat();
        let split = header.windows(7).position(|w| w == b"element").unwrap();
        let commented = [&header[..split], &tricky, &header[split..], body].concat();
        let path = dir.join(format!("commented-{format:?}.ply"));
        std::fs::write(&path, commented).unwrap();
        assert_same_mesh(
            &load_mesh(&path, &Default::default()).unwrap(),
            &mesh,
            &format!("commented {format:?}"),
        );
    }
    let faces_first = "ply\nformat ascii 1.0\nelement face 2\nproperty list uchar int vertex_indices\n\
element vertex 4\nproperty float x\nproperty float y\nproperty float z\nend_header\n\
3 0 1 2\n3 0 2 3\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    let path = dir.join("faces-first.ply");
    std::fs::write(&path, faces_first).unwrap();
    let mesh = load_mesh(&path, &Default::default()).unwrap();
    assert_eq!(&mesh.triangles[..], &[[0, 1, 2], [0, 2, 3]]);
    assert_eq!(mesh.positions[2], Vec3::new(1.0, 1.0, 0.0));
    let beyond = faces_first.replace("3 0 2 3", "3 0 2 4");
    let message = load_error(&dir, "beyond.ply", beyond.as_bytes());
    assert!(message.ends_with(":11: face 1 of 2: vertex 4 does not exist (4 vertices)"), "{message}");
}

#[test]
fn texture_coordinates_are_read_under_each_name_with_v_flipped_as_mitsuba_reads_them() {
    let dir = scratch("ply-uv");
    for (u, v) in [("u", "v"), ("s", "t"), ("texture_u", "texture_v")] {
        let text = format!(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
             property float {u}\nproperty float {v}\nelement face 1\nproperty list uchar int vertex_indices\n\
             end_header\n0 0 0 0.25 0.5\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n"
        );
        let path = dir.join(format!("{u}.ply"));
        std::fs::write(&path, text).unwrap();
        let uvs = load_mesh(&path, &Default::default()).unwrap().uvs.expect("texture coordinates");
        assert_eq!(
            uvs,
            [glam::Vec2::new(0.25, 0.5), glam::Vec2::new(1.0, 1.0), glam::Vec2::new(0.0, 0.0)],
            "{u}"
        );
    }
    // The binary float fast path reads them alike.
    let mut bytes = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nproperty float s\nproperty float t\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        .to_vec();
    for value in [0.0f32, 0.0, 0.0, 0.25, 0.5, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0] {
        bytes.extend(value.to_le_bytes());
    }
    bytes.push(3);
    for index in [0i32, 1, 2] {
        bytes.extend(index.to_le_bytes());
    }
    let path = dir.join("binary.ply");
    std::fs::write(&path, bytes).unwrap();
    let uvs = load_mesh(&path, &Default::default()).unwrap().uvs.expect("texture coordinates");
    assert_eq!(uvs[0], glam::Vec2::new(0.25, 0.5));
    assert!(load_mesh(&dir.join("binary.ply"), &Default::default()).unwrap().normals.is_none());
}
