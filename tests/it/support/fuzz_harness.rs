//! What the fuzz targets do with an input, shared with `fuzz_corpus`, which replays
//! the committed corpus on the stable toolchain. Each function panics only on a real defect:
//! a panic inside veach, an error of more than one line, or a non-finite pixel.

use std::path::PathBuf;

use veach::{
    EnvironmentLight, HeuristicName, Origin, RenderControl, RenderSection, Scene, Session, SessionOptions,
};

/// The two files of an input, split at its first line `----`.
fn split(data: &[u8]) -> (&[u8], &[u8]) {
    let marker = b"\n----\n";
    match data.windows(marker.len()).position(|w| w == marker) {
        Some(at) => (&data[..at + 1], &data[at + marker.len()..]),
        None => (data, &[]),
    }
}

/// A folder of this thread's own for the input's files: the replay tests run side by side in
/// one process, and two targets writing `mesh.obj` into one folder read each other's files.
fn scratch() -> PathBuf {
    static THREADS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    thread_local! {
        static THREAD: usize = THREADS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
    let thread = THREAD.with(|thread| *thread);
    let dir = std::env::temp_dir().join(format!("veach-fuzz-{}-{thread}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("the temporary folder is writable");
    dir
}

fn assert_one_line(error: &impl std::fmt::Display) {
    let text = error.to_string();
    assert!(!text.contains('\n') && !text.is_empty(), "an error is one line: {text:?}");
}

/// A scene file (before `----`) naming `mesh.obj` (after it).
pub fn scene_file(data: &[u8]) {
    let (scene_text, obj) = split(data);
    let dir = scratch();
    std::fs::write(dir.join("mesh.obj"), obj).expect("writable");
    let path = dir.join("scene.toml");
    std::fs::write(&path, scene_text).expect("writable");
    let loaded = match Scene::load(&path) {
        Ok(loaded) => loaded,
        Err(error) => return assert_one_line(&error),
    };
    let settings = match loaded
        .settings
        .resolve(&RenderSection { spp: Some(1), ..Default::default() }, &Origin::CommandLine)
    {
        Ok(settings) => settings,
        Err(error) => return assert_one_line(&error),
    };
    let camera = &loaded.scene.camera;
    let small = camera.width() * camera.height() <= 64 && settings.light_samples + settings.bsdf_samples <= 8;
    if small {
        // Optimal MIS weights may be negative, and so may its pixels; every other estimator's are not.
        let may_be_negative = settings.heuristic == HeuristicName::Optimal;
        let control = RenderControl { threads: 1, ..Default::default() };
        let options = SessionOptions { control, ..Default::default() };
        let session = Session::new(&loaded.scene, settings, options).expect("a fresh session needs no files");
        let result = session.run().expect("one thread starts").result;
        for pixel in result.film.means() {
            assert!(pixel.is_finite(), "pixel {pixel}");
            assert!(may_be_negative || pixel.min_element() >= 0.0, "pixel {pixel}");
        }
    }
}

/// An OBJ file (before `----`) and `m.mtl` (after it).
pub fn obj_mtl(data: &[u8]) {
    let (obj, mtl) = split(data);
    let dir = scratch();
    std::fs::write(dir.join("m.mtl"), mtl).expect("writable");
    let path = dir.join("mesh.obj");
    std::fs::write(&path, obj).expect("writable");
    match veach::mesh::load_mesh_file(&path, &Default::default()) {
        Ok(file) => {
            assert_meshes_valid(&file);
            if !obj.contains(&b'\\') && !obj.contains(&b'#') {
                agrees_with_tobj(&path, &file);
            }
        }
        Err(error) => assert_one_line(&error),
    }
}

fn assert_meshes_valid(file: &veach::mesh::MeshFile) {
    for model in &file.models {
        let count = model.mesh.positions.len();
        assert!(model.mesh.triangles.iter().flatten().all(|&v| (v as usize) < count));
        assert!(model.mesh.positions.iter().all(|p| p.is_finite()));
        assert!(model.mesh.normals.as_ref().is_none_or(|n| n.len() == count));
    }
}

/// Where tobj reads the file too, the triangles' corner positions agree (tobj has no line
/// continuations and reads `#` differently, so those inputs are not compared).
fn agrees_with_tobj(path: &std::path::Path, file: &veach::mesh::MeshFile) {
    let options =
        tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };
    let Ok((models, _)) = tobj::load_obj(path, &options) else { return };
    let corners_of_tobj: Vec<[f32; 3]> = models
        .iter()
        .flat_map(|m| m.mesh.indices.iter().map(|&v| [0, 1, 2].map(|k| m.mesh.positions[3 * v as usize + k])))
        .collect();
    let corners_of_ours: Vec<[f32; 3]> = file
        .models
        .iter()
        .flat_map(|m| m.mesh.triangles.iter().flatten().map(|&v| m.mesh.positions[v as usize].to_array()))
        .collect();
    let bits = |corners: &[[f32; 3]]| corners.iter().map(|c| c.map(f32::to_bits)).collect::<Vec<_>>();
    assert!(bits(&corners_of_ours) == bits(&corners_of_tobj), "the triangles differ from tobj's");
}

/// A PLY file.
pub fn ply(data: &[u8]) {
    let path = scratch().join("mesh.ply");
    std::fs::write(&path, data).expect("writable");
    match veach::mesh::load_mesh_file(&path, &Default::default()) {
        Ok(file) => assert_meshes_valid(&file),
        Err(error) => assert_one_line(&error),
    }
}

/// A Mitsuba `.serialized` mesh, its first and second shapes.
pub fn serialized(data: &[u8]) {
    let path = scratch().join("mesh.serialized");
    std::fs::write(&path, data).expect("writable");
    for index in [0, 1] {
        match veach::mesh::read_serialized(&path, index) {
            Ok(file) => assert_meshes_valid(&file),
            Err(error) => assert_one_line(&error),
        }
    }
}

/// An EXR file read as an environment map and sampled.
pub fn environment_map(data: &[u8]) {
    let path = scratch().join("map.exr");
    std::fs::write(&path, data).expect("writable");
    let (width, height, texels) = match veach::read_exr(&path) {
        Ok(image) => image,
        Err(error) => return assert_one_line(&error),
    };
    let map = match veach::EnvironmentMap::from_texels(width as usize, height as usize, texels) {
        Ok(map) => map,
        Err(error) => return assert_one_line(&error),
    };
    let bilinear = map.clone().interpolated(veach::Interpolation::Bilinear).ok();
    for map in std::iter::once(map).chain(bilinear) {
        let light = EnvironmentLight::new(map, 1.0, 1.0);
        assert!(light.power().is_finite());
        for compensated in [false, true] {
            for u in [glam::Vec2::new(0.1, 0.3), glam::Vec2::new(0.7, 0.9)] {
                if let Some(sample) = light.sample(u, compensated) {
                    assert!(sample.pdf_solid_angle.is_finite() && sample.pdf_solid_angle > 0.0);
                    assert!(sample.radiance.is_finite());
                }
            }
        }
    }
}

/// A checkpoint or part of a frame: refused in one line, or read to what it writes again; also
/// the input with its content hash put right, so that the fuzzer reaches the header and pixels.
pub fn saved_render(data: &[u8]) {
    use veach::SavedRender;
    let body = &data[..data.len().saturating_sub(8)];
    let rehashed = [body, &veach::hash_bytes(body).to_le_bytes()].concat();
    for bytes in [data, &rehashed[..]] {
        match SavedRender::from_bytes(bytes) {
            Err(message) => assert_one_line(&message),
            Ok(file) => {
                let again =
                    SavedRender::from_bytes(&file.to_bytes().expect("serialisable")).expect("readable");
                assert!(again == file, "a file read and written reads the same");
            }
        }
    }
}

/// A job file of `veach batch`: refused in one line, or jobs with folder-safe names.
pub fn job_file(data: &[u8]) {
    let path = scratch().join("jobs.toml");
    std::fs::write(&path, data).expect("writable");
    match veach::batch::read_job_file(&path) {
        Err(error) => assert_one_line(&error),
        Ok(jobs) => {
            assert!(!jobs.is_empty());
            for job in jobs {
                let safe = job.name.split('/').all(|part| !part.is_empty() && !part.starts_with('.'));
                assert!(safe, "job name {:?} leaves the output folder", job.name);
            }
        }
    }
}

/// `results.jsonl` as a killed writer may leave it: every line is a record or counted torn,
/// records read back as they were, and a record appended on a line of its own stays whole.
pub fn results_log(data: &[u8]) {
    use veach::batch::{parse_results_log, ResultLine, Status};
    let log = parse_results_log(data);
    let lines = match data {
        [] => 0,
        [.., b'\n'] => data.iter().filter(|&&b| b == b'\n').count(),
        _ => data.iter().filter(|&&b| b == b'\n').count() + 1,
    };
    assert_eq!(log.records.len() + log.torn_lines.len(), lines);
    for record in &log.records {
        let again = serde_json::to_string(record).expect("serialisable");
        assert_eq!(&parse_results_log(again.as_bytes()).records, std::slice::from_ref(record));
    }
    let appended = ResultLine {
        name: "after".into(),
        hash: "0123456789abcdef".into(),
        status: Status::Rendered,
        settings: serde_json::json!({ "spp": 4 }),
        seconds: 0.25,
        samples_per_second: 1e6,
        error: None,
    };
    let separator: &[u8] = if data.is_empty() || data.ends_with(b"\n") { b"" } else { b"\n" };
    let text =
        [data, separator, serde_json::to_string(&appended).expect("serialisable").as_bytes(), b"\n"].concat();
    assert_eq!(parse_results_log(&text).records.last(), Some(&appended));
}

/// A Mitsuba 3 scene file: refused in one line, or imported to a scene file that loads or is
/// refused in one line.
pub fn mitsuba_xml(data: &[u8]) {
    let dir = scratch();
    let path = dir.join("scene.xml");
    std::fs::write(&path, data).expect("writable");
    import_and_load(&path, &veach::ImportOptions::default(), &dir);
}

/// Files of an include graph at most this many.
const MOST_INCLUDED_FILES: usize = 8;

/// An include graph: the input's parts, split at lines `----`, are `0.xml` (the scene),
/// `1.xml` and so on, which may include each other.
pub fn mitsuba_includes(data: &[u8]) {
    let dir = scratch();
    for index in 0..MOST_INCLUDED_FILES {
        let _ = std::fs::remove_file(dir.join(format!("{index}.xml")));
    }
    let mut rest = data;
    for index in 0..MOST_INCLUDED_FILES {
        let (file, after) = split(rest);
        std::fs::write(dir.join(format!("{index}.xml")), file).expect("writable");
        rest = after;
    }
    import_and_load(&dir.join("0.xml"), &veach::ImportOptions::default(), &dir);
}

/// `-D NAME=VALUE` lines, then a line `----`, then the scene.
pub fn mitsuba_defines(data: &[u8]) {
    let (head, xml) = split(data);
    let defines = String::from_utf8_lossy(head)
        .lines()
        .filter_map(|line| line.split_once('='))
        .map(|(name, value)| (name.to_string(), value.to_string()))
        .collect();
    let dir = scratch();
    let path = dir.join("defined.xml");
    std::fs::write(&path, xml).expect("writable");
    import_and_load(&path, &veach::ImportOptions { defines, direct_only: false }, &dir);
}

fn import_and_load(path: &std::path::Path, options: &veach::ImportOptions, dir: &std::path::Path) {
    let imported = match veach::import_scene(path, options, dir) {
        Ok(imported) => imported,
        Err(error) => return assert_one_line(&error),
    };
    let start = std::time::Instant::now();
    if let Err(error) = Scene::load_text(path, &imported.toml, imported.inputs, &Default::default(), start) {
        assert_one_line(&error);
    }
}
