//! `veach batch`, `compare` and `render` used as a hostile user would: material libraries edited
//! between runs, job folders named like scene folders, outputs deleted or damaged by hand, a
//! torn or unwritable results log, odd output names.

use std::path::{Path, PathBuf};

use glam::Vec3;

use crate::support::batch_files::results;
use crate::support::common::{scratch, stderr, veach};

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A quad whose material comes from `m.mtl`, under a quad light.
fn scene_with_mtl(dir: &Path) -> PathBuf {
    std::fs::write(
        dir.join("quad.obj"),
        "mtllib m.mtl\nusemtl paint\nv -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nf 1 2 3\nf 1 3 4\n",
    )
    .unwrap();
    std::fs::write(dir.join("m.mtl"), "newmtl paint\nKd 0.8 0.2 0.2\n").unwrap();
    std::fs::write(dir.join("light.obj"), "v -0.3 1 -0.3\nv 0.3 1 -0.3\nv 0.3 1 0.3\nf 1 2 3\n").unwrap();
    let text = "[camera]\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\n[film]\nwidth = 8\nheight = 6\n\n\
                [render]\nspp = 4\n\n[[mesh]]\nfile = \"quad.obj\"\n\n[[mesh]]\nfile = \"light.obj\"\nemission = [4.0, 4.0, 4.0]\n";
    std::fs::write(dir.join("scene.toml"), text).unwrap();
    dir.join("scene.toml")
}

fn statuses(out: &Path) -> Vec<String> {
    results(out)
        .iter()
        .map(|l| format!("{} {}", l["name"].as_str().unwrap(), l["status"].as_str().unwrap()))
        .collect()
}

#[test]
fn an_mtl_edit_reruns_the_job_and_no_output_may_be_the_mtl() {
    let dir = scratch("mtl-identity");
    let scene = scene_with_mtl(&dir);
    let jobs = dir.join("jobs.toml");
    std::fs::write(&jobs, "[[job]]\nname = \"a\"\nscene = \"scene.toml\"\n").unwrap();
    let out = dir.join("out");
    let batch = || veach(&["batch", path(&jobs), "-o", path(&out)]);
    assert!(batch().status.success());
    let before = std::fs::read(out.join("a/image.exr")).unwrap();
    std::fs::write(dir.join("m.mtl"), "newmtl paint\nKd 0.2 0.8 0.2\n").unwrap();
    assert!(batch().status.success());
    assert_eq!(statuses(&out), ["a rendered", "a rendered"], "the MTL edit reruns the job");
    assert_ne!(std::fs::read(out.join("a/image.exr")).unwrap(), before);

    let mtl = dir.join("m.mtl");
    let mtl_text = std::fs::read(&mtl).unwrap();
    for flag in ["--stats", "--checkpoint"] {
        let run = veach(&["render", path(&scene), "-o", path(&dir.join("o.exr")), flag, path(&mtl)]);
        assert_eq!(
            stderr(&run),
            format!("veach: {}: is an input of the scene, not an output", mtl.display())
        );
    }
    assert_eq!(std::fs::read(&mtl).unwrap(), mtl_text, "the MTL is untouched");
}

#[test]
fn batch_and_compare_never_write_over_an_input_of_the_scene() {
    let dir = scratch("inputs-kept");
    let folder = dir.join("a");
    std::fs::create_dir(&folder).unwrap();
    let sky: Vec<Vec3> = (0..32).map(|i| Vec3::splat(0.5 + i as f32 / 64.0)).collect();
    for name in ["image.exr", "reference.exr"] {
        veach::files::image_file::write_exr(&folder.join(name), 8, 4, &sky).unwrap();
    }
    let sky_bytes = std::fs::read(folder.join("image.exr")).unwrap();
    std::fs::write(folder.join("quad.obj"), "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nf 1 2 3\n").unwrap();
    let scene_text = |map: &str| {
        format!(
            "[camera]\neye = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\n[film]\nwidth = 8\nheight = 6\n\n\
             [render]\nspp = 2\n\n[environment]\nfile = \"{map}\"\n\n[[mesh]]\nfile = \"quad.obj\"\n"
        )
    };
    std::fs::write(folder.join("scene.toml"), scene_text("image.exr")).unwrap();
    let jobs = dir.join("jobs.toml");
    std::fs::write(&jobs, "[[job]]\nname = \"a\"\nscene = \"a/scene.toml\"\n").unwrap();
    let run = veach(&["batch", path(&jobs), "-o", path(&dir)]);
    assert_eq!(run.status.code(), Some(1));
    let line = &results(&dir)[0];
    assert_eq!(line["status"], "failed");
    let message = format!("{}: is an input of the job, not an output", folder.join("image.exr").display());
    assert_eq!(line["error"].as_str().unwrap(), message, "{}", stderr(&run));
    assert_eq!(std::fs::read(folder.join("image.exr")).unwrap(), sky_bytes, "the map is untouched");

    std::fs::write(folder.join("scene.toml"), scene_text("reference.exr")).unwrap();
    let compare = veach(&[
        "compare",
        path(&folder.join("scene.toml")),
        "-o",
        path(&folder),
        "--spp",
        "1",
        "--runs",
        "1",
    ]);
    assert_eq!(compare.status.code(), Some(1));
    let expected = format!(
        "veach: {}: is an input of the scene, not an output: the report folder {} is written over",
        folder.join("scene.toml").display(),
        folder.display()
    );
    assert_eq!(stderr(&compare), expected);
    assert_eq!(std::fs::read(folder.join("reference.exr")).unwrap(), sky_bytes);
}

#[test]
fn outputs_deleted_or_damaged_by_hand_are_made_again() {
    let dir = scratch("outputs-checked");
    scene_with_mtl(&dir);
    let jobs = dir.join("jobs.toml");
    std::fs::write(
        &jobs,
        "[[job]]\nname = \"a\"\nscene = \"scene.toml\"\n\n[[job]]\nname = \"split\"\nscene = \"scene.toml\"\nrender = { spp = 48 }\nparts = 3\n",
    )
    .unwrap();
    let out = dir.join("out");
    let batch = || veach(&["batch", path(&jobs), "-o", path(&out)]);
    assert!(batch().status.success());
    let (image, merged) = (
        std::fs::read(out.join("a/image.exr")).unwrap(),
        std::fs::read(out.join("split/image.exr")).unwrap(),
    );
    std::fs::remove_file(out.join("a/image.exr")).unwrap();
    let part = out.join("split/part-1/part.vpart");
    let mut bytes = std::fs::read(&part).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 1;
    std::fs::write(&part, bytes).unwrap();
    std::fs::remove_file(out.join("split/image.png")).unwrap();
    let run = batch();
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(statuses(&out)[5..], ["a rendered", "split/part-1 rendered", "split merged"]);
    assert_eq!(std::fs::read(out.join("a/image.exr")).unwrap(), image);
    assert_eq!(std::fs::read(out.join("split/image.exr")).unwrap(), merged);
    assert!(out.join("split/image.png").exists());
}

#[test]
fn a_torn_log_line_is_ended_and_an_unwritable_log_leaves_the_job_undone() {
    let dir = scratch("log");
    scene_with_mtl(&dir);
    let jobs = dir.join("jobs.toml");
    let job =
        |seed: u32| format!("[[job]]\nname = \"a\"\nscene = \"scene.toml\"\nrender = {{ seed = {seed} }}\n");
    std::fs::write(&jobs, job(0)).unwrap();
    let out = dir.join("out");
    let batch = || veach(&["batch", path(&jobs), "-o", path(&out)]);
    assert!(batch().status.success());
    let log = out.join("results.jsonl");
    let mut text = std::fs::read_to_string(&log).unwrap();
    text.push_str("{\"name\":\"a\",\"ha");
    std::fs::write(&log, &text).unwrap();
    std::fs::write(&jobs, job(1)).unwrap();
    assert!(batch().status.success());
    let lines: Vec<String> = std::fs::read_to_string(&log).unwrap().lines().map(String::from).collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[1], "{\"name\":\"a\",\"ha", "the fragment stays a line of its own");
    let record: serde_json::Value = serde_json::from_str(&lines[2]).expect("the next record is whole");
    assert_eq!(record["status"], "rendered");

    // A log that cannot be appended to: the job fails and is not recorded as done.
    std::fs::remove_file(&log).unwrap();
    std::fs::create_dir(&log).unwrap();
    std::fs::write(&jobs, job(2)).unwrap();
    let run = batch();
    assert_eq!(run.status.code(), Some(1));
    assert!(stderr(&run).contains("results.jsonl: cannot append"), "{}", stderr(&run));
    std::fs::remove_dir(&log).unwrap();
    let again = batch();
    assert!(again.status.success());
    assert_eq!(statuses(&out), ["a rendered"], "the job the log missed is rendered again");
}

#[test]
fn a_refused_slurm_folder_is_not_made_and_a_newline_in_a_name_stays_on_one_line() {
    let dir = scratch("names");
    let scene = scene_with_mtl(&dir);
    let jobs = dir.join("jobs.toml");
    std::fs::write(&jobs, "[[job]]\nname = \"a\"\nscene = \"scene.toml\"\n").unwrap();
    let spaced = dir.join("o d");
    let run = veach(&["batch", path(&jobs), "-o", path(&spaced), "--slurm-script"]);
    assert!(stderr(&run).ends_with("sbatch cannot take an output folder with white space in its path"));
    assert!(!spaced.exists(), "the refused folder is not made");

    let odd = dir.join("no\nsuch/o.exr");
    let run = veach(&["render", path(&scene), "-o", path(&odd)]);
    assert_eq!(run.status.code(), Some(1));
    let message = stderr(&run);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.contains("no\\nsuch"), "{message}");
}

#[test]
fn a_cached_reference_of_another_size_is_rendered_again_and_a_bad_one_is_named() {
    let dir = scratch("reference-cache");
    let scene = scene_with_mtl(&dir);
    let report = dir.join("report");
    let compare = || {
        veach(&[
            "compare",
            path(&scene),
            "-o",
            path(&report),
            "--spp",
            "1",
            "--runs",
            "1",
            "--reference-spp",
            "4",
        ])
    };
    assert!(compare().status.success());
    let cached = report.join("reference.exr");
    veach::files::image_file::write_exr(&cached, 4, 4, &[Vec3::ONE; 16]).unwrap();
    let run = compare();
    assert!(run.status.success(), "{}", stderr(&run));
    let mut pixels = vec![Vec3::ONE; 48];
    pixels[9] = Vec3::new(f32::INFINITY, 1.0, 1.0);
    veach::files::image_file::write_exr(&cached, 8, 6, &pixels).unwrap();
    let run = compare();
    let expected =
        format!("veach: {}: reference pixel (1, 1) is [inf, 1, 1], not a finite radiance", cached.display());
    assert_eq!(stderr(&run), expected);
}

#[test]
fn a_lock_file_that_is_a_folder_or_a_fifo_is_named_as_the_lock() {
    let dir = scratch("lock-not-a-file");
    scene_with_mtl(&dir);
    let jobs = dir.join("jobs.toml");
    std::fs::write(&jobs, "[[job]]\nname = \"a\"\nscene = \"scene.toml\"\n").unwrap();
    let (out, lock) = (dir.join("out"), dir.join("out/a/job.lock"));
    std::fs::create_dir_all(&lock).unwrap();
    let folder = veach(&["batch", path(&jobs), "-o", path(&out)]);
    let expected = format!("a: failed: {}: cannot lock the job there: Is a directory", lock.display());
    assert!(!folder.status.success() && stderr(&folder).contains(&expected), "{}", stderr(&folder));
    std::fs::remove_dir(&lock).unwrap();
    let made = std::process::Command::new("mkfifo").arg(&lock).status().unwrap();
    assert!(made.success());
    let fifo = veach(&["batch", path(&jobs), "-o", path(&out)]);
    let expected = format!("{}: cannot lock the job there: it is not a regular file", lock.display());
    assert!(!fifo.status.success() && stderr(&fifo).contains(&expected), "{}", stderr(&fifo));
    assert!(!out.join("a/image.exr").exists());
}
