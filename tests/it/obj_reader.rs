//! veach's OBJ reader against tobj, the reference: the same objects, materials and triangles
//! (each corner's position and normal) on every OBJ in the repository and on files that use
//! each feature real exporters write.

use std::path::{Path, PathBuf};

use veach::mesh::{load_mesh_file, MeshFile};

use crate::support::common::scratch;

/// Each triangle as its corners' positions and normals.
type Corners = Vec<[([f32; 3], Option<[f32; 3]>); 3]>;

/// One object as both readers give it.
type Object = (String, Option<usize>, Corners);

fn ours(file: &MeshFile) -> Vec<Object> {
    file.models
        .iter()
        .map(|model| {
            let mesh = &model.mesh;
            let corner = |v: u32| {
                let normal = mesh.normals.as_ref().map(|n| n[v as usize].to_array());
                (mesh.positions[v as usize].to_array(), normal)
            };
            let corners = mesh.triangles.iter().map(|t| t.map(corner)).collect();
            (model.name.clone(), model.material, corners)
        })
        .collect()
}

fn tobj_reference(path: &Path) -> (Vec<Object>, Vec<String>) {
    let options =
        tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };
    let (models, materials) = tobj::load_obj(path, &options).expect("tobj reads it");
    let models = models
        .into_iter()
        .map(|model| {
            let mesh = &model.mesh;
            let has_normals = !mesh.normals.is_empty() && mesh.normals.len() == mesh.positions.len();
            let corner = |v: u32| {
                let v = v as usize;
                let position = [mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]];
                let normal = has_normals
                    .then(|| [mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]]);
                (position, normal)
            };
            let corners =
                mesh.indices.chunks_exact(3).map(|t| [corner(t[0]), corner(t[1]), corner(t[2])]).collect();
            (model.name, mesh.material_id, corners)
        })
        .filter(|(_, _, corners): &Object| !corners.is_empty())
        .collect();
    let names = materials.expect("tobj reads the MTL").into_iter().map(|m| m.name).collect();
    (models, names)
}

fn assert_agrees(path: &Path) {
    let file = load_mesh_file(path, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
    let (models, material_names) = tobj_reference(path);
    let ours = ours(&file);
    assert_eq!(ours.len(), models.len(), "{}: object count", path.display());
    for (mine, theirs) in ours.iter().zip(&models) {
        assert_eq!(mine.0, theirs.0, "{}: object name", path.display());
        assert_eq!(mine.1, theirs.1, "{}: material of {}", path.display(), mine.0);
        assert!(mine.2 == theirs.2, "{}: triangles of {}", path.display(), mine.0);
    }
    let names: Vec<String> = file.materials.iter().map(|m| m.name.clone()).collect();
    assert_eq!(names, material_names, "{}: materials", path.display());
}

fn obj_files(dir: &Path, found: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            obj_files(&path, found);
        } else if path.extension().is_some_and(|e| e == "obj") {
            found.push(path);
        }
    }
}

#[test]
fn agrees_with_tobj_on_every_obj_in_the_repository() {
    let mut files = Vec::new();
    obj_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes"), &mut files);
    assert!(files.len() >= 15, "{files:?}");
    for file in files {
        assert_agrees(&file);
    }
}

const MTL: &str = "newmtl red\nKd 0.8 0.1 0.1\nnewmtl blue\nKd 0.1 0.1 0.8\n";

/// One file per feature, each readable by tobj.
const FEATURE_FILES: [(&str, &str); 9] = [
    ("positions", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n"),
    ("texture-coordinates", "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3\n"),
    ("normals", "v 0 0 0\nv 1 0 0\nv 1 1 0\nvn 0 0 1\nvn 0 0.6 0.8\nf 1//1 2//2 3//1\n"),
    (
        "all-three",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/1/1 4/2/1\n",
    ),
    ("relative", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -3 -2 -1\nv 0 1 1\nvn 0 0 1\nf -4//-1 -2//-1 -1//-1\n"),
    ("polygons", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 2 0\nv -1 1 0\nf 1 2 3 4 5 6\nf 6 5 4 3\n"),
    (
        "objects-and-materials",
        "mtllib m.mtl\no first\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl red\nf 1 2 3\ns 1\nusemtl blue\nf 1 3 4\n\
         g second group\nusemtl blue\nf 2 3 4\nusemtl nothing\nf 4 3 2\no\nf 1 2 4\n",
    ),
    ("comments-and-blank-lines", "# header\n\nv 0 0 0\n#v 9 9 9\nv 1 0 0\n\n\nv 0 1 0\n# f 1 1 1\nf 1 2 3\n"),
    ("crlf-and-weights", "v 0 0 0\r\nv 2 0 0 2\r\nv 1 1 0 1\r\nv 0 1 0 0.5\r\nf 1 2 3 4\r\n"),
];

#[test]
fn agrees_with_tobj_on_each_feature() {
    let dir = scratch("features");
    std::fs::write(dir.join("m.mtl"), MTL).unwrap();
    for (name, text) in FEATURE_FILES {
        let path = dir.join(format!("{name}.obj"));
        std::fs::write(&path, text).unwrap();
        assert_agrees(&path);
    }
}

/// What tobj cannot read (line continuations, names and comments that are not UTF-8) reads
/// as the same file written the plain way.
#[test]
fn continuations_and_non_utf8_bytes_read_as_their_plain_form() {
    let dir = scratch("plain-forms");
    let pairs: [(&[u8], &[u8]); 2] = [
        (b"v 0 0 \\\n0\nv 1 0 0\nv 1 1 0\r\nf 1 \\\r\n 2 \\\n 3\n", b"v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n"),
        (
            b"# caf\xe9\no caf\xe9\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n",
            b"# cafe\no caf\xef\xbf\xbd\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n",
        ),
    ];
    for (index, (special, plain)) in pairs.iter().enumerate() {
        let (special_path, plain_path) =
            (dir.join(format!("{index}-special.obj")), dir.join(format!("{index}.obj")));
        std::fs::write(&special_path, special).unwrap();
        std::fs::write(&plain_path, plain).unwrap();
        assert_agrees(&plain_path);
        let read = |path: &Path| ours(&load_mesh_file(path, &Default::default()).unwrap());
        assert_eq!(read(&special_path), read(&plain_path), "case {index}");
    }
}
