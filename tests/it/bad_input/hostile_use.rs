//! What a hostile user does that a one-line error case cannot show: special files as outputs,
//! Ctrl-C midway, images of the wrong shape, far-away geometry, lights seen from inside,
//! vectors at the limits of f32, and bytes that are not UTF-8.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use glam::Vec3;
use veach::render::RenderResult;
use veach::settings::Method;

use crate::support::common::{assert_lit, bits, render_settings, scratch, stderr, veach};
use veach::scene::Origin;
use veach::scene::Scene;
use veach::settings::RenderSection;

const HEADER: &str =
    "[camera]\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\n[film]\nwidth = 8\nheight = 8\n";
const QUAD: &str = "v -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nf 1 2 3\nf 1 3 4\n";

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A quad under a sphere light and a point light.
fn lit_quad(dir: &Path) -> PathBuf {
    write(dir, "quad.obj", QUAD);
    let lights = "[[light]]\ntype = \"sphere\"\ncenter = [0.0, 1.0, 0.0]\nradius = 0.3\nradiance = [4.0, 4.0, 4.0]\n\n\
                  [[light]]\ntype = \"point\"\nposition = [0.5, 0.8, 0.5]\nintensity = [1.0, 1.0, 1.0]\n";
    write(dir, "scene.toml", &format!("{HEADER}\n[[mesh]]\nfile = \"quad.obj\"\n\n{lights}"))
}

fn render_file(path: &Path, overrides: &RenderSection) -> RenderResult {
    let loaded = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    let settings = loaded.settings.resolve(overrides, &Origin::CommandLine).unwrap();
    render_settings(&loaded.scene, settings, 2)
}

fn is_char_device(path: &str) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::metadata(path).is_ok_and(|m| m.file_type().is_char_device())
}

#[test]
fn device_outputs_are_written_in_place_and_never_replaced() {
    let dir = scratch("devices");
    let scene = lit_quad(&dir);
    let scene = scene.to_str().unwrap();
    let null = veach(&["render", scene, "-o", "/dev/null", "--spp", "1"]);
    assert!(null.status.success(), "{}", stderr(&null));
    assert!(is_char_device("/dev/null") && !Path::new("/dev/null.png").exists());
    let full = veach(&["render", scene, "-o", "/dev/full", "--spp", "1"]);
    assert_eq!(full.status.code(), Some(1));
    // The cause once: a message that names its cause does not also chain it.
    assert_eq!(stderr(&full), "veach: /dev/full: cannot write: No space left on device (os error 28)");
    let part = veach(&["render", scene, "--samples", "0..1", "--partial", "/dev/full", "--spp", "1"]);
    assert_eq!(stderr(&part), "veach: /dev/full: cannot write: No space left on device (os error 28)");
    let part_path = dir.join("p.vpart");
    let args = ["--samples-per-pass", "1", "--samples", "0..1", "--partial", part_path.to_str().unwrap()];
    assert!(veach(&[&["render", scene, "--spp", "1"], &args[..]].concat()).status.success());
    let merge = veach(&["merge", part_path.to_str().unwrap(), "-o", "/dev/full"]);
    assert_eq!(stderr(&merge), "veach: /dev/full: cannot write: No space left on device (os error 28)");
    assert!(is_char_device("/dev/full"));
    let stats = veach(&["render", scene, "-o", "/dev/null", "--stats", "/dev/null", "--spp", "1"]);
    assert!(!stats.status.success(), "the same device twice is a collision");
    let mesh = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cornell-box/cornell-box.obj");
    let cases = [
        ("gen-mesh", "/dev/null"),
        ("gen-sky", "/dev/full"),
        ("convert", "/dev/null"),
        ("convert", "/dev/full"),
    ];
    for (command, output) in cases {
        let args: Vec<&str> = match command {
            "gen-mesh" => vec!["gen-mesh", "terrain", "--triangles", "100", "-o", output],
            "convert" => vec!["convert", mesh, "-o", output],
            _ => vec!["gen-sky", "--width", "16", "-o", output],
        };
        let run = veach(&args);
        assert_eq!(run.status.success(), output == "/dev/null", "{command}: {}", stderr(&run));
        assert!(is_char_device(output));
    }
}

#[test]
fn a_fifo_output_gets_the_exr_and_stays_a_fifo() {
    let dir = scratch("fifo");
    let scene = lit_quad(&dir);
    let fifo = dir.join("pipe");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader_path = fifo.clone();
    let reader = std::thread::spawn(move || std::fs::read(reader_path).unwrap());
    let run = veach(&["render", scene.to_str().unwrap(), "-o", fifo.to_str().unwrap(), "--spp", "1"]);
    assert!(run.status.success(), "{}", stderr(&run));
    let bytes = reader.join().unwrap();
    assert_eq!(&bytes[..4], &[0x76, 0x2f, 0x31, 0x01], "EXR magic number");
    let file_type = std::fs::metadata(&fifo).unwrap().file_type();
    assert!(std::os::unix::fs::FileTypeExt::is_fifo(&file_type), "still a FIFO");
}

#[test]
fn output_names_follow_one_rule() {
    let dir = scratch("names");
    let scene = lit_quad(&dir);
    let scene = scene.to_str().unwrap();
    for name in ["a.png", "b.exr", "c.PNG"] {
        let run = veach(&["render", scene, "-o", dir.join(name).to_str().unwrap(), "--spp", "1"]);
        assert!(run.status.success(), "{name}: {}", stderr(&run));
        let stem = &name[..1];
        let exr = std::fs::read(dir.join(format!("{stem}.exr"))).unwrap();
        let png_name = if name == "c.PNG" { "c.PNG".to_string() } else { format!("{stem}.png") };
        let png = std::fs::read(dir.join(png_name)).unwrap();
        assert_eq!(&exr[..4], &[0x76, 0x2f, 0x31, 0x01], "{name}: the .exr is an EXR");
        assert_eq!(&png[1..4], b"PNG", "{name}: the .png is a PNG");
    }
}

#[test]
fn a_failed_stats_write_leaves_no_image() {
    let dir = scratch("partial");
    let scene = lit_quad(&dir);
    let out = dir.join("out.exr");
    let run =
        veach(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--stats", "/dev/full"]);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 2, "only the scene and its mesh: {left:?}");
}

/// Sends SIGINT once `ready` holds, and returns how the process ended and how long it took.
fn interrupt_when(mut child: std::process::Child, ready: impl Fn() -> bool) -> (Output, Duration) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while !ready() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
    let sent = Instant::now();
    // The shell's own kill: a minimal system has no /bin/kill.
    let kill = Command::new("sh").args(["-c", &format!("kill -INT {}", child.id())]).status().unwrap();
    assert!(kill.success());
    let _ = child.stdin.take();
    let output = child.wait_with_output().unwrap();
    (output, sent.elapsed())
}

/// `veach ARGS` started with its output captured.
fn spawn_veach(args: &[&str]) -> std::process::Child {
    let mut command = Command::new(env!("CARGO_BIN_EXE_veach"));
    command.args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap()
}

/// Interrupts `veach ARGS` 0.7 s after its start; it must end with code 130 within 2 s.
fn interrupt_after_start(args: &[&str]) {
    let started = Instant::now();
    let child = spawn_veach(args);
    let (output, took) = interrupt_when(child, || started.elapsed() > Duration::from_millis(700));
    assert_eq!(output.status.code(), Some(130), "{}", stderr(&output));
    assert!(took < Duration::from_secs(2), "stopped {took:?} after the signal");
}

#[test]
fn ctrl_c_stops_a_render_at_once_and_leaves_nothing() {
    let dir = scratch("ctrl-c-render");
    let scene = lit_quad(&dir);
    let out = dir.join("out.exr");
    interrupt_after_start(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--spp",
        "16000000",
    ]);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2, "no image, no temporary");
}

#[test]
fn ctrl_c_stops_a_comparison_at_once() {
    let dir = scratch("ctrl-c-compare");
    let scene = lit_quad(&dir);
    let report = dir.join("report");
    let (scene, report_dir) = (scene.to_str().unwrap(), report.to_str().unwrap());
    interrupt_after_start(&[
        "compare",
        scene,
        "-o",
        report_dir,
        "--reference-spp",
        "16000000",
        "--runs",
        "1",
        "--spp",
        "1",
    ]);
    assert!(!report.join("reference.exr").exists(), "no reference is cached from a stopped render");
}

#[test]
fn ctrl_c_during_gen_mesh_removes_the_temporary_file() {
    let dir = scratch("ctrl-c-mesh");
    let out = dir.join("m.obj");
    let child = spawn_veach(&["gen-mesh", "terrain", "--triangles", "20000000", "-o", out.to_str().unwrap()]);
    let temporary_grew = || {
        std::fs::read_dir(&dir).unwrap().flatten().any(|entry| {
            let name = entry.file_name().to_string_lossy().into_owned();
            name.starts_with(".m.obj.") && entry.metadata().is_ok_and(|m| m.len() > 1 << 20)
        })
    };
    let (output, _) = interrupt_when(child, temporary_grew);
    assert_eq!(output.status.code(), Some(130), "{}", stderr(&output));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "no mesh, no temporary");
}

#[test]
fn metrics_compares_width_and_height_not_just_pixel_counts() {
    let dir = scratch("metrics-shape");
    let (wide, tall) = (dir.join("wide.exr"), dir.join("tall.exr"));
    let pixels: Vec<Vec3> = (0..64).map(|i| Vec3::splat(i as f32)).collect();
    veach::files::image_file::write_exr(&wide, 64, 1, &pixels).unwrap();
    veach::files::image_file::write_exr(&tall, 1, 64, &pixels).unwrap();
    let run = veach(&["metrics", wide.to_str().unwrap(), "--reference", tall.to_str().unwrap()]);
    assert!(!run.status.success());
    assert!(stderr(&run).contains("64 x 1 does not match the reference's 1 x 64"), "{}", stderr(&run));
}

#[test]
fn a_non_finite_reference_is_rejected_before_ranking() {
    let dir = scratch("nan-reference");
    let scene = lit_quad(&dir);
    let reference = dir.join("nan.exr");
    let mut pixels = vec![Vec3::ONE; 64];
    pixels[9] = Vec3::new(f32::NAN, 1.0, 1.0);
    veach::files::image_file::write_exr(&reference, 8, 8, &pixels).unwrap();
    let report = dir.join("report");
    let args = ["compare", scene.to_str().unwrap(), "-o", report.to_str().unwrap(), "--spp", "1"];
    let run = veach(&[&args[..], &["--reference", reference.to_str().unwrap(), "--runs", "1"]].concat());
    assert!(!run.status.success());
    assert!(
        stderr(&run).ends_with("reference pixel (1, 1) is [NaN, 1, 1], not a finite radiance"),
        "{}",
        stderr(&run)
    );
    assert!(!report.exists(), "no report folder is left behind");
}

#[test]
fn one_far_triangle_does_not_change_a_nearby_image() {
    let dir = scratch("far");
    let base = lit_quad(&dir);
    let near = render_file(&base, &RenderSection { spp: Some(16), ..Default::default() });
    assert_lit(&near, 25, "the quad");
    for far in ["1e6", "1e11"] {
        write(&dir, &format!("far-{far}.obj"), &format!("v {far} 0 0\nv {far} 1 0\nv {far} 0 1\nf 1 2 3\n"));
        let text = std::fs::read_to_string(&base).unwrap();
        let with_far = format!("{text}\n[[mesh]]\nfile = \"far-{far}.obj\"\n");
        let path = write(&dir, &format!("with-{far}.toml"), &with_far);
        let result = render_file(&path, &RenderSection { spp: Some(16), ..Default::default() });
        assert_eq!(bits(&result), bits(&near), "a triangle at x = {far} changed the image");
    }
}

#[test]
fn inside_a_sphere_light_both_techniques_see_no_emission() {
    let dir = scratch("inside");
    write(&dir, "quad.obj", QUAD);
    let light =
        "[[light]]\ntype = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 5.0\nradiance = [3.0, 3.0, 3.0]\n";
    let path = write(&dir, "scene.toml", &format!("{HEADER}\n[[mesh]]\nfile = \"quad.obj\"\n\n{light}"));
    for method in [Method::Bsdf, Method::Light, Method::Mis] {
        let result =
            render_file(&path, &RenderSection { method: Some(method), spp: Some(8), ..Default::default() });
        let total: f32 = result.film.means().iter().map(|p| p.element_sum()).sum();
        assert_eq!(total, 0.0, "{method:?}: a sphere light emits outward only");
    }
}

#[test]
fn up_vectors_of_any_length_and_tiny_distances_are_valid() {
    let dir = scratch("up");
    let base = lit_quad(&dir);
    let text = std::fs::read_to_string(&base).unwrap();
    let reference = render_file(&base, &RenderSection { spp: Some(4), ..Default::default() });
    assert_lit(&reference, 25, "the quad");
    for up in ["[0.0, 1e30, 0.0]", "[0.0, 1e-30, 0.0]"] {
        let path = write(&dir, "up.toml", &text.replace("fov = 40.0", &format!("up = {up}\nfov = 40.0")));
        let result = render_file(&path, &RenderSection { spp: Some(4), ..Default::default() });
        assert_eq!(bits(&result), bits(&reference), "up = {up} is +y");
    }
    let close = text.replace("target = [0.0, 0.0, 0.0]", "target = [0.0, 1.0, 2.99999]");
    Scene::load(&write(&dir, "close.toml", &close)).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn an_obj_with_latin1_bytes_in_comments_and_names_loads() {
    let dir = scratch("latin1");
    let mut bytes = b"# caf\xe9 cr\xe8me\no plat\xe9\n".to_vec();
    bytes.extend_from_slice(QUAD.as_bytes());
    std::fs::write(dir.join("quad.obj"), bytes).unwrap();
    let path = write(&dir, "scene.toml", &format!("{HEADER}\n[[mesh]]\nfile = \"quad.obj\"\n"));
    let loaded = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.scene.triangle_count, 2);
}

#[test]
fn checkpoints_and_parts_on_special_files() {
    let dir = scratch("checkpoint-special");
    let scene = lit_quad(&dir);
    let scene = scene.to_str().unwrap();
    let out = dir.join("out.exr");
    let full = veach(&["render", scene, "-o", out.to_str().unwrap(), "--checkpoint", "/dev/full"]);
    assert_eq!(full.status.code(), Some(1));
    assert_eq!(
        stderr(&full),
        "veach: /dev/full: cannot write the checkpoint: No space left on device (os error 28)"
    );
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2, "no image, no temporary");
    let part = veach(&["render", scene, "--samples", "0..16", "--partial", "/dev/null"]);
    assert!(part.status.success(), "{}", stderr(&part));
    let folder =
        veach(&["render", scene, "-o", out.to_str().unwrap(), "--checkpoint", dir.to_str().unwrap()]);
    assert!(stderr(&folder).ends_with(": is a directory"), "{}", stderr(&folder));
    let fifo = dir.join("fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let resume = veach(&["render", scene, "-o", out.to_str().unwrap(), "--resume", fifo.to_str().unwrap()]);
    assert!(stderr(&resume).ends_with("fifo: is not a regular file"), "{}", stderr(&resume));
    let merge = veach(&["merge", fifo.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(stderr(&merge).ends_with("fifo: is not a regular file"), "{}", stderr(&merge));
    assert!(!out.exists());
}

#[test]
fn a_device_named_as_the_checkpoint_is_written_and_never_removed() {
    let dir = scratch("checkpoint-device");
    let scene = lit_quad(&dir);
    // A device of our own (the null device's numbers), so that a failure cannot touch /dev/null.
    let device = dir.join("null");
    let made = Command::new("mknod").arg(&device).args(["c", "1", "3"]).status().unwrap();
    assert!(made.success(), "mknod needs root, as the test machines run");
    let out = dir.join("out.exr");
    let run = veach(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--checkpoint",
        device.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(out.exists());
    assert!(is_char_device(device.to_str().unwrap()), "the device is still there");
}
