//! Checkpoints and parts of a frame: a render stopped and resumed any number of times, or split
//! into parts and merged, gives the bits of one uninterrupted render.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::support::common::{bundled_scene, scratch, stderr, veach};

fn render(scene: &Path, extra: &[&str]) -> Output {
    veach(&[&["render", scene.to_str().unwrap()], extra].concat())
}

fn same_bytes(a: &Path, b: &Path) -> bool {
    std::fs::read(a).unwrap() == std::fs::read(b).unwrap()
}

/// Starts a render and sends SIGTERM once `file` exists and differs from `before`.
fn stop_after_a_checkpoint(scene: &Path, args: &[&str], file: &Path, before: Option<Vec<u8>>) -> Output {
    let child = Command::new(env!("CARGO_BIN_EXE_veach"))
        .args([&["render", scene.to_str().unwrap()], args].concat())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while std::fs::read(file).ok() == before && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(2));
    }
    let kill = Command::new("sh").args(["-c", &format!("kill -TERM {}", child.id())]).status().unwrap();
    assert!(kill.success());
    child.wait_with_output().unwrap()
}

#[test]
fn a_render_stopped_and_resumed_three_times_gives_the_uninterrupted_bits() {
    for sampler in ["independent", "sobol", "zsobol"] {
        stop_and_resume_three_times(sampler);
    }
}

fn stop_and_resume_three_times(sampler: &str) {
    let dir = scratch(&format!("resume-{sampler}"));
    let scene = bundled_scene("cornell-box", &dir, 64, 64);
    let settings = ["--spp", "1024", "--samples-per-pass", "32", "--sampler", sampler];
    let whole = dir.join("whole.exr");
    let run = render(&scene, &[&settings[..], &["-o", whole.to_str().unwrap()]].concat());
    assert!(run.status.success(), "{}", stderr(&run));

    let (out, checkpoint) = (dir.join("resumed.exr"), dir.join("c.vckpt"));
    let (out, checkpoint) = (out.to_str().unwrap(), checkpoint.to_str().unwrap());
    let mut args = [&settings[..], &["-o", out, "--checkpoint", checkpoint]].concat();
    let mut stops = 0;
    let mut saved_ends = Vec::new();
    for _ in 0..3 {
        let before = std::fs::read(checkpoint).ok();
        let run = stop_after_a_checkpoint(&scene, &args, Path::new(checkpoint), before);
        if run.status.success() {
            break; // it finished before the signal came
        }
        assert_eq!(run.status.code(), Some(130), "{}", stderr(&run));
        assert!(stderr(&run).contains("(continue with --resume)"), "{}", stderr(&run));
        let saved = veach::session::saved_render::SavedRender::read(Path::new(checkpoint)).unwrap();
        saved_ends.push(saved.accumulation.end);
        stops += 1;
        if args.len() == settings.len() + 4 {
            args.extend(["--resume", checkpoint]);
        }
    }
    assert!(stops >= 2, "the render was stopped only {stops} times: {saved_ends:?}");
    assert!(saved_ends.windows(2).all(|w| w[0] < w[1]), "each stop saved more: {saved_ends:?}");
    assert!(saved_ends.iter().all(|&end| end % 32 == 0 && end < 1024), "{saved_ends:?}");
    let run = render(&scene, &[&args[..], &["--threads", "1"]].concat());
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(same_bytes(&whole, Path::new(out)), "the resumed EXR differs from the uninterrupted one");
    assert!(!Path::new(checkpoint).exists(), "a finished render removes its checkpoint");
}

#[test]
fn a_checkpoint_of_another_render_is_refused() {
    let dir = scratch("resume-refused");
    let scene = bundled_scene("veach-mis", &dir, 16, 16);
    let checkpoint = dir.join("c.vckpt");
    let partial = dir.join("p.vpart");
    let c = checkpoint.to_str().unwrap();
    // A checkpoint of samples 0..16, as a stopped render leaves it.
    let run =
        render(&scene, &["--samples", "0..16", "--partial", partial.to_str().unwrap(), "--checkpoint", c]);
    assert!(run.status.success(), "{}", stderr(&run));
    let mut part = veach::session::saved_render::SavedRender::read(&partial).unwrap();
    part.kind = veach::session::saved_render::SavedKind::Checkpoint;
    part.write(&checkpoint).unwrap();

    let resume = |extra: &[&str]| {
        render(&scene, &[&["-o", dir.join("o.exr").to_str().unwrap(), "--resume", c], extra].concat())
    };
    let seed = resume(&["--seed", "7"]);
    assert!(
        stderr(&seed).ends_with("cannot resume: it was made from another render: seed = 0, not 7"),
        "{}",
        stderr(&seed)
    );
    // From before a key existed: today's default for it is not what made the samples.
    let mut older = veach::session::saved_render::SavedRender::read(&checkpoint).unwrap();
    older.identity.settings.remove("sampler").expect("the checkpoint records its sampler");
    let older_path = dir.join("older.vckpt");
    older.write(&older_path).unwrap();
    let run = render(
        &scene,
        &["-o", dir.join("o.exr").to_str().unwrap(), "--resume", older_path.to_str().unwrap()],
    );
    assert!(
        stderr(&run)
            .ends_with(r#"cannot resume: it was made from another render: sampler = "not set", not "sobol""#),
        "{}",
        stderr(&run)
    );
    let fewer = resume(&["--spp", "8"]);
    assert!(
        stderr(&fewer).ends_with("it holds 16 samples per pixel, more than the 8 asked for"),
        "{}",
        stderr(&fewer)
    );
    let grown = resume(&["--spp", "32"]);
    assert!(grown.status.success(), "a checkpoint may be continued to more samples: {}", stderr(&grown));

    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, text.replace("radiance = [", "radiance = [1.5, 1.5, 1.5] # [")).unwrap();
    let edited = resume(&[]);
    assert!(
        stderr(&edited).contains("cannot resume: it was made from another render: the scene's files differ"),
        "{}",
        stderr(&edited)
    );
    let not_a_checkpoint = render(&scene, &["--resume", partial.to_str().unwrap()]);
    assert!(
        stderr(&not_a_checkpoint).contains("is a part of a frame, not a checkpoint"),
        "{}",
        stderr(&not_a_checkpoint)
    );
}

/// Z-ordered points are laid out for the spp: a zsobol checkpoint grows only within its layout.
#[test]
fn a_zsobol_checkpoint_grows_only_within_its_layout() {
    let dir = scratch("resume-zsobol");
    let scene = bundled_scene("veach-mis", &dir, 16, 16);
    let (partial, checkpoint) = (dir.join("z.vpart"), dir.join("z.vckpt"));
    let zsobol = |extra: &[&str]| {
        render(&scene, &[&["--sampler", "zsobol", "--samples-per-pass", "4"], extra].concat())
    };
    let run = zsobol(&["--samples", "0..8", "--spp", "12", "--partial", partial.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let mut part = veach::session::saved_render::SavedRender::read(&partial).unwrap();
    part.kind = veach::session::saved_render::SavedKind::Checkpoint;
    let (out, fresh) = (dir.join("grown.exr"), dir.join("fresh.exr"));
    let resumed_to = |spp: &str| {
        part.write(&checkpoint).unwrap();
        zsobol(&["--spp", spp, "--resume", checkpoint.to_str().unwrap(), "-o", out.to_str().unwrap()])
    };
    let grown = resumed_to("16");
    assert!(grown.status.success(), "12 and 16 spp share a layout: {}", stderr(&grown));
    let run = zsobol(&["--spp", "16", "-o", fresh.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(same_bytes(&out, &fresh), "the grown zsobol checkpoint differs from a fresh render");
    let outgrown = resumed_to("32");
    assert!(
        stderr(&outgrown)
            .ends_with("cannot resume: it was made from another render: zsobol_layout_spp = 16, not 32"),
        "{}",
        stderr(&outgrown)
    );
}

#[test]
fn parts_merged_in_any_order_give_the_bits_of_one_render() {
    let dir = scratch("merge");
    let scene = bundled_scene("env-spheres", &dir, 48, 32);
    let whole = dir.join("whole.exr");
    let run = render(&scene, &["--spp", "64", "-o", whole.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let part = |range: &str, threads: &str| {
        let path = dir.join(format!("{}.vpart", range.replace("..", "-")));
        let run =
            render(&scene, &["--samples", range, "--partial", path.to_str().unwrap(), "--threads", threads]);
        assert!(run.status.success(), "{}", stderr(&run));
        path.to_str().unwrap().to_string()
    };
    // Parts of one, two and one passes of the default 16 samples.
    let (a, b, c) = (part("0..16", "2"), part("16..48", "1"), part("48..64", "2"));
    let merged = dir.join("merged.exr");
    let run = veach(&["merge", &c, &a, &b, "-o", merged.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(same_bytes(&whole, &merged), "the merged EXR differs from one render of 64 spp");
    assert!(merged.with_extension("png").is_file());

    let out = dir.join("bad.exr");
    let out = out.to_str().unwrap();
    let gap = veach(&["merge", &a, &c, "-o", out]);
    assert!(
        stderr(&gap).ends_with(&format!("samples 16..48 are in no part (the next part is {c})")),
        "{}",
        stderr(&gap)
    );
    let overlap = veach(&["merge", &a, &b, &part("32..64", "2"), "-o", out]);
    assert!(stderr(&overlap).contains("both hold samples 32..48"), "{}", stderr(&overlap));
    let late = veach(&["merge", &b, &c, "-o", out]);
    assert!(
        stderr(&late).ends_with(&format!("samples 0..16 are in no part (the next part is {b})")),
        "{}",
        stderr(&late)
    );
    let misaligned =
        render(&scene, &["--samples", "8..16", "--partial", dir.join("x.vpart").to_str().unwrap()]);
    assert!(
        stderr(&misaligned)
            .ends_with("A must be a multiple of samples_per_pass (16), so that the parts merge exactly"),
        "{}",
        stderr(&misaligned)
    );
    let other_pass = dir.join("p32.vpart");
    let run = render(
        &scene,
        &["--samples", "16..64", "--samples-per-pass", "48", "--partial", other_pass.to_str().unwrap()],
    );
    assert!(!run.status.success(), "16 is not a multiple of 48");
    let run = render(
        &scene,
        &["--samples", "16..64", "--samples-per-pass", "8", "--partial", other_pass.to_str().unwrap()],
    );
    assert!(run.status.success(), "{}", stderr(&run));
    let mixed = veach(&["merge", &a, other_pass.to_str().unwrap(), "-o", out]);
    assert!(
        stderr(&mixed).contains("is a part of another render than")
            && stderr(&mixed).contains("samples_per_pass = 16, not 8"),
        "{}",
        stderr(&mixed)
    );
    assert!(!Path::new(out).exists());
}

#[test]
fn a_damaged_or_cut_part_is_refused_with_one_line() {
    let dir = scratch("merge-damaged");
    let scene = bundled_scene("veach-mis", &dir, 8, 8);
    let part = dir.join("p.vpart");
    let run = render(&scene, &["--samples", "0..16", "--partial", part.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let bytes = std::fs::read(&part).unwrap();
    let out = dir.join("m.exr");
    for (name, damaged) in [
        ("cut", bytes[..bytes.len() - 100].to_vec()),
        ("flipped", {
            let mut b = bytes.clone();
            b[bytes.len() / 2] ^= 4;
            b
        }),
    ] {
        let path = dir.join(format!("{name}.vpart"));
        std::fs::write(&path, damaged).unwrap();
        let run = veach(&["merge", path.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(run.status.code(), Some(1));
        let expected =
            format!("veach: {}: is damaged or cut short (its content hash does not match)", path.display());
        assert_eq!(stderr(&run), expected);
    }
    for length in 0..bytes.len().min(300) {
        assert!(
            veach::session::saved_render::SavedRender::from_bytes(&bytes[..length]).is_err(),
            "cut at {length}"
        );
    }
    assert_eq!(
        veach::session::saved_render::SavedRender::from_bytes(&bytes).unwrap().to_bytes().unwrap(),
        bytes,
        "a round trip is exact"
    );
    assert!(!out.exists());
}

/// The film's sums themselves, f64 bit for bit: the EXR's f32 means would hide a wrongly
/// ordered sum, which changes the last bits of a few sums of squares only.
#[test]
fn merged_parts_have_the_sums_of_one_render_to_the_last_bit() {
    use veach::render::{RenderControl, SamplePlan};
    use veach::scene::{Origin, Scene};
    use veach::session::{Session, SessionOptions};

    let dir = scratch("merge-sums");
    let path = bundled_scene("tiny-light", &dir, 24, 16);
    let loaded = Scene::load(&path).unwrap();
    for &sampler in <veach::sampling::Sampler as clap::ValueEnum>::value_variants() {
        let overrides = veach::settings::RenderSection {
            spp: Some(96),
            samples_per_pass: Some(8),
            sampler: Some(sampler),
            ..Default::default()
        };
        let settings = loaded.settings.resolve(&overrides, &Origin::CommandLine).unwrap();
        let whole = crate::support::common::render_settings(&loaded.scene, settings, 2).film;
        let parts = [0..24, 24..40, 40..96].map(|range| {
            let options = SessionOptions {
                plan: Some(SamplePlan::samples(&settings, range.clone()).unwrap()),
                control: RenderControl { threads: 2, ..Default::default() },
                part: true,
                ..Default::default()
            };
            let rendered = Session::new(&loaded.scene, settings, options).unwrap().run().unwrap();
            let file = rendered.part.expect("a part was asked for");
            veach::session::merge::Part { path: dir.join(format!("{}.vpart", range.start)), file }
        });
        assert_eq!(
            parts[2].file.accumulation.layers.len(),
            7,
            "a part from sample 40 keeps its 7 passes apart"
        );
        let merged = veach::merge_parts(parts.into_iter().rev().collect()).unwrap();
        assert!(merged.film == whole, "{sampler:?}: the merged sums differ from one render's");
    }
}

#[test]
fn parts_with_pilot_weights_merge_to_the_bits_of_one_render() {
    let dir = scratch("merge-pilot");
    let scene = bundled_scene("veach-mis", &dir, 40, 24);
    for heuristic in ["optimal", "variance-aware"] {
        let common = ["--heuristic", heuristic, "--pilot-spp", "8"];
        let whole = dir.join(format!("{heuristic}.exr"));
        let run = render(&scene, &[&common[..], &["--spp", "48", "-o", whole.to_str().unwrap()]].concat());
        assert!(run.status.success(), "{}", stderr(&run));
        // Each part runs the same pilot: later parts weight their samples as one render would.
        let part = |range: &str| {
            let path = dir.join(format!("{heuristic}-{}.vpart", range.replace("..", "-")));
            let args = [&common[..], &["--samples", range, "--partial", path.to_str().unwrap()]].concat();
            let run = render(&scene, &args);
            assert!(run.status.success(), "{}", stderr(&run));
            path.to_str().unwrap().to_string()
        };
        let parts = [part("0..16"), part("16..48")];
        let merged = dir.join(format!("{heuristic}-merged.exr"));
        let run = veach(&["merge", &parts[1], &parts[0], "-o", merged.to_str().unwrap()]);
        assert!(run.status.success(), "{}", stderr(&run));
        assert!(same_bytes(&whole, &merged), "{heuristic}: the merged EXR differs from one render");
    }
}

#[test]
fn a_part_of_more_passes_than_a_megabyte_of_header_lists_is_merged() {
    use veach::render::film::{Film, PixelSums};
    let dir = scratch("many-passes");
    let scene = bundled_scene("veach-mis", &dir, 1, 1);
    let first = dir.join("first.vpart");
    assert!(render(
        &scene,
        &["--samples", "0..1", "--samples-per-pass", "1", "--partial", first.to_str().unwrap()]
    )
    .status
    .success());
    // What `--samples 1..600001 --samples-per-pass 1` writes: one layer per pass, each listed in the header.
    let mut many = veach::session::saved_render::SavedRender::read(&first).unwrap();
    let passes = 600_000;
    let zero = PixelSums { sum: glam::DVec3::ZERO, sum_squares: glam::DVec3::ZERO };
    let layer = Film::from_pixel_sums(1, 1, 1, vec![zero]).unwrap();
    let accumulation = &mut many.accumulation;
    (accumulation.start, accumulation.end, accumulation.passes) = (1, 1 + passes, passes);
    accumulation.layers = vec![layer; passes as usize];
    let rest = dir.join("rest.vpart");
    many.write(&rest).unwrap();
    let out = dir.join("merged.exr");
    let merge =
        veach(&["merge", first.to_str().unwrap(), rest.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(merge.status.success(), "{}", stderr(&merge));
    assert!(out.exists());
}

#[test]
fn the_next_run_removes_what_a_killed_run_left_and_only_that() {
    let dir = scratch("resume-stale-temporaries");
    let scene = bundled_scene("veach-mis", &dir, 16, 16);
    let (checkpoint, out) = (dir.join("c.vckpt"), dir.join("o.exr"));
    let partial = dir.join("p.vpart");
    let run = render(&scene, &["--samples", "0..16", "--partial", partial.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let mut saved = veach::session::saved_render::SavedRender::read(&partial).unwrap();
    saved.kind = veach::session::saved_render::SavedKind::Checkpoint;
    saved.write(&checkpoint).unwrap();
    // A process that has exited: what SIGKILL leaves, named by its PID.
    let mut gone = Command::new("true").spawn().unwrap();
    let gone_pid = gone.id();
    gone.wait().unwrap();
    let live_pid = std::process::id();
    let left = [format!(".c.vckpt.{gone_pid}.0.tmp"), format!(".o.exr.{gone_pid}.7.tmp")];
    let kept =
        [format!(".c.vckpt.{live_pid}.0.tmp"), format!(".c.vckpt.{gone_pid}.tmp"), "c.vckpt.tmp".into()];
    for name in left.iter().chain(&kept) {
        std::fs::write(dir.join(name), b"partly written").unwrap();
    }
    let (c, o) = (checkpoint.to_str().unwrap(), out.to_str().unwrap());
    let run = render(&scene, &["--resume", c, "--checkpoint", c, "-o", o, "--spp", "32"]);
    assert!(run.status.success(), "{}", stderr(&run));
    for name in &left {
        assert!(!dir.join(name).exists(), "{name} is left");
    }
    for name in &kept {
        assert!(dir.join(name).exists(), "{name}, not a dead process's temporary, is removed");
    }
}
