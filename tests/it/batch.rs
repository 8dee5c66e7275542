//! `veach batch`: outputs as `veach render` makes them, skip and rerun by job hash, isolated
//! failures, shards that together render every job once, split frames, stops and resumes, and
//! one scene load for all the jobs of a scene.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::batch_files::{images, results, small_scene};
use crate::support::common::{scratch, stderr, veach};

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A scene of its own: a quad under an area light, its mesh beside it, so that tests may edit it.
fn own_scene(dir: &Path) -> PathBuf {
    std::fs::write(dir.join("quad.obj"), "v -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nf 1 2 3\nf 1 3 4\n")
        .unwrap();
    std::fs::write(dir.join("light.obj"), "v -0.3 1 -0.3\nv 0.3 1 -0.3\nv 0.3 1 0.3\nf 1 2 3\n").unwrap();
    let text = "[camera]\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\n[film]\nwidth = 16\nheight = 12\n\n\
                [[mesh]]\nfile = \"quad.obj\"\n\n[[mesh]]\nfile = \"light.obj\"\nemission = [4.0, 4.0, 4.0]\n";
    std::fs::write(dir.join("own.toml"), text).unwrap();
    dir.join("own.toml")
}

fn rendered_names(out: &Path) -> Vec<String> {
    let lines = results(out);
    lines
        .iter()
        .filter(|l| l["status"] == "rendered")
        .map(|l| l["name"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn a_batch_writes_what_render_writes_and_a_second_run_skips_it_all() {
    let dir = scratch("whole");
    let mis = small_scene("veach-mis", &dir, 24, 16);
    let jobs = dir.join("jobs.toml");
    let text = format!(
        "[defaults]\nspp = 8\n\n[[job]]\nname = \"balance\"\nscene = \"{}\"\nrender = {{ heuristic = \"balance\" }}\n\n\
         [[grid]]\nscenes = {{ mis = \"{}\" }}\nrender = {{ method = [\"bsdf\", \"light\"], seed = [3] }}\n",
        path(&mis),
        path(&mis)
    );
    std::fs::write(&jobs, text).unwrap();
    let out = dir.join("out");
    let run = veach(&["batch", path(&jobs), "-o", path(&out)]);
    assert!(run.status.success(), "{}", stderr(&run));
    let names = ["balance".to_string(), "mis-bsdf".into(), "mis-light".into()];
    assert_eq!(rendered_names(&out), names);
    for (name, flags) in
        names.iter().zip([["--heuristic", "balance"], ["--method", "bsdf"], ["--method", "light"]])
    {
        let alone = dir.join(format!("{name}.exr"));
        let seed = if name == "balance" { "0" } else { "3" };
        let run = veach(&[
            "render",
            path(&mis),
            "--spp",
            "8",
            "--seed",
            seed,
            flags[0],
            flags[1],
            "-o",
            path(&alone),
        ]);
        assert!(run.status.success(), "{}", stderr(&run));
        assert_eq!(std::fs::read(&alone).unwrap(), images(&out, std::slice::from_ref(name))[0], "{name}");
        for file in ["image.png", "stats.json", "job.json"] {
            assert!(out.join(name).join(file).is_file(), "{name}/{file}");
        }
    }
    let line = &results(&out)[0];
    assert_eq!(line["settings"]["heuristic"], "balance");
    assert!(line["seconds"].as_f64().unwrap() > 0.0 && line["samples_per_second"].as_f64().unwrap() > 0.0);
    assert_eq!(line["hash"].as_str().unwrap().len(), 16);

    let again = veach(&["batch", path(&jobs), "-o", path(&out)]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(results(&out).len(), 3, "a second run renders nothing and adds no line");
    assert!(
        String::from_utf8_lossy(&again.stdout).contains("0 rendered, 0 merged, 3 skipped (done)"),
        "{again:?}"
    );
}

#[test]
fn changing_a_job_or_a_scene_file_reruns_only_the_jobs_it_touches() {
    let dir = scratch("rerun");
    let own = own_scene(&dir);
    let mis = small_scene("veach-mis", &dir, 16, 12);
    let jobs = dir.join("jobs.toml");
    let job_text = |seed: u32| {
        format!(
            "[[job]]\nname = \"own\"\nscene = \"own.toml\"\n\n[[job]]\nname = \"mis-a\"\nscene = \"{m}\"\nrender = {{ spp = 4 }}\n\n\
             [[job]]\nname = \"mis-b\"\nscene = \"{m}\"\nrender = {{ spp = 4, seed = {seed} }}\n",
            m = path(&mis)
        )
    };
    std::fs::write(&jobs, job_text(1)).unwrap();
    let out = dir.join("out");
    let batch = || veach(&["batch", path(&jobs), "-o", path(&out), "--threads", "1"]);
    assert!(batch().status.success());
    assert_eq!(rendered_names(&out).len(), 3);

    std::fs::write(&jobs, job_text(2)).unwrap();
    assert!(batch().status.success());
    assert_eq!(rendered_names(&out)[3..], ["mis-b".to_string()], "a changed job reruns alone");

    let mesh = dir.join("quad.obj");
    let text = std::fs::read_to_string(&mesh).unwrap();
    std::fs::write(&mesh, text.replace("v 1 0 -1", "v 1 0 -1.5")).unwrap();
    assert!(batch().status.success());
    assert_eq!(rendered_names(&out)[4..], ["own".to_string()], "a changed mesh reruns its scene's jobs");

    std::fs::write(&own, std::fs::read_to_string(&own).unwrap() + "# edited\n").unwrap();
    assert!(batch().status.success());
    assert_eq!(rendered_names(&out)[5..], ["own".to_string()], "a changed scene file reruns its jobs");
}

#[test]
fn a_bad_scene_fails_its_jobs_and_the_others_still_render() {
    let dir = scratch("failures");
    let mis = small_scene("veach-mis", &dir, 16, 12);
    std::fs::write(dir.join("broken.toml"), "[camera]\neye = [0.0, 1.0]\n").unwrap();
    let jobs = dir.join("jobs.toml");
    let text = format!(
        "[[job]]\nname = \"broken-1\"\nscene = \"broken.toml\"\n\n[[job]]\nname = \"good\"\nscene = \"{}\"\nrender = {{ spp = 4 }}\n\n\
         [[job]]\nname = \"broken-2\"\nscene = \"broken.toml\"\n\n[[job]]\nname = \"bad-setting\"\nscene = \"{}\"\nrender = {{ cutoff = 2.0 }}\n",
        path(&mis),
        path(&mis)
    );
    std::fs::write(&jobs, text).unwrap();
    let out = dir.join("out");
    let run = veach(&["batch", path(&jobs), "-o", path(&out)]);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    assert!(stderr(&run)
        .ends_with(&format!("veach: 3 of 4 jobs failed (see {})", path(&out.join("results.jsonl")))));
    assert_eq!(rendered_names(&out), ["good"]);
    let lines = results(&out);
    let error =
        |name: &str| lines.iter().find(|l| l["name"] == name).unwrap()["error"].as_str().unwrap().to_string();
    let broken = dir.join("broken.toml");
    assert!(error("broken-1").starts_with(&format!("{}:2:", path(&broken))), "{}", error("broken-1"));
    assert_eq!(error("broken-1"), error("broken-2"));
    assert_eq!(
        error("bad-setting"),
        format!("{}:14: job bad-setting: cutoff must be in [0, 1], not 2", path(&jobs))
    );
    assert!(lines.iter().all(|l| l["name"] == "good" || l["status"] == "failed"));
}

#[test]
fn shards_share_one_folder_and_render_every_job_once() {
    let dir = scratch("shards");
    let mis = small_scene("veach-mis", &dir, 16, 12);
    let jobs = dir.join("jobs.toml");
    let text = format!(
        "[defaults]\nspp = 4\n\n[[grid]]\nscenes = {{ mis = \"{}\" }}\nrender = {{ seed = [0, 1, 2, 3, 4, 5, 6] }}\n",
        path(&mis)
    );
    std::fs::write(&jobs, text).unwrap();
    let (whole, shared) = (dir.join("whole"), dir.join("shared"));
    assert!(veach(&["batch", path(&jobs), "-o", path(&whole)]).status.success());
    let mut counts = Vec::new();
    for shard in ["0/3", "1/3", "2/3"] {
        let run = veach(&["batch", path(&jobs), "-o", path(&shared), "--shard", shard]);
        assert!(run.status.success(), "{}", stderr(&run));
        counts.push(rendered_names(&shared).len());
    }
    assert_eq!(counts, [3, 5, 7], "shards of 3, 2 and 2 jobs");
    let mut names = rendered_names(&shared);
    names.sort();
    let all: Vec<String> = (0..7).map(|seed| format!("mis-{seed}")).collect();
    assert_eq!(names, all, "each job once");
    assert_eq!(images(&shared, &all), images(&whole, &all), "shards render what one batch renders");
    let bad = veach(&["batch", path(&jobs), "-o", path(&shared), "--shard", "3/3"]);
    assert!(stderr(&bad).contains("3/3: K must be below N"), "{}", stderr(&bad));
}

#[test]
fn a_frame_split_into_parts_is_merged_to_the_bits_of_one_render() {
    let dir = scratch("split");
    let env = small_scene("env-spheres", &dir, 24, 16);
    let jobs = dir.join("jobs.toml");
    let text = format!(
        "[[job]]\nname = \"frame\"\nscene = \"{}\"\nrender = {{ spp = 80 }}\nparts = 3\n",
        path(&env)
    );
    std::fs::write(&jobs, text).unwrap();
    let out = dir.join("out");
    let shard = |k: &str| veach(&["batch", path(&jobs), "-o", path(&out), "--shard", k]);
    let first = shard("0/2");
    assert!(first.status.success(), "{}", stderr(&first));
    assert!(String::from_utf8_lossy(&first.stdout).contains("1 waiting for parts"), "{first:?}");
    assert!(!out.join("frame/image.exr").exists());
    assert!(shard("1/2").status.success());
    let alone = dir.join("alone.exr");
    assert!(veach(&["render", path(&env), "--spp", "80", "-o", path(&alone)]).status.success());
    assert_eq!(std::fs::read(&alone).unwrap(), std::fs::read(out.join("frame/image.exr")).unwrap());
    let names: Vec<String> = results(&out)
        .iter()
        .map(|l| format!("{} {}", l["name"].as_str().unwrap(), l["status"].as_str().unwrap()))
        .collect();
    assert_eq!(
        names,
        ["frame/part-0 rendered", "frame/part-2 rendered", "frame/part-1 rendered", "frame merged"]
    );
    let parts: Vec<u64> = (0..3)
        .map(|k| {
            let stats: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(out.join(format!("frame/part-{k}/stats.json"))).unwrap(),
            )
            .unwrap();
            stats["spp"].as_u64().unwrap()
        })
        .collect();
    assert_eq!(parts, [16, 32, 32], "5 passes of 16 split 1, 2, 2");
}

#[test]
fn a_stopped_batch_saves_its_checkpoint_and_the_same_command_finishes_it_exactly() {
    let dir = scratch("stopped");
    let cornell = small_scene("cornell-box", &dir, 64, 64);
    let jobs = dir.join("jobs.toml");
    let text = format!(
        "[[job]]\nname = \"long\"\nscene = \"{}\"\nrender = {{ spp = 2048, samples_per_pass = 32 }}\n",
        path(&cornell)
    );
    std::fs::write(&jobs, text).unwrap();
    let out = dir.join("out");
    let args = ["batch", path(&jobs), "-o", path(&out), "--checkpoint-every", "0.05"];
    let child = Command::new(env!("CARGO_BIN_EXE_veach"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let checkpoint = out.join("long/checkpoint.vckpt");
    let deadline = Instant::now() + Duration::from_secs(60);
    while !checkpoint.exists() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    let kill = Command::new("sh").args(["-c", &format!("kill -TERM {}", child.id())]).status().unwrap();
    assert!(kill.success());
    let stopped = child.wait_with_output().unwrap();
    assert_eq!(stopped.status.code(), Some(130), "{}", stderr(&stopped));
    assert!(checkpoint.exists(), "the checkpoint stays for the next run");
    assert_eq!(results(&out).last().unwrap()["status"], "interrupted");
    let run = veach(&args);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(!checkpoint.exists(), "a finished job removes its checkpoint");
    let alone = dir.join("alone.exr");
    assert!(veach(&[
        "render",
        path(&cornell),
        "--spp",
        "2048",
        "--samples-per-pass",
        "32",
        "-o",
        path(&alone)
    ])
    .status
    .success());
    assert_eq!(std::fs::read(&alone).unwrap(), std::fs::read(out.join("long/image.exr")).unwrap());
}

#[test]
fn jobs_of_one_scene_share_one_load() {
    let dir = scratch("shared-load");
    let mis = small_scene("veach-mis", &dir, 8, 8);
    let own = own_scene(&dir);
    let jobs = dir.join("jobs.toml");
    let text = format!(
        "[defaults]\nspp = 1\n\n[[grid]]\nscenes = {{ mis = \"{}\", own = \"{}\" }}\nrender = {{ seed = [0, 1, 2], heuristic = [\"balance\", \"power\"] }}\n",
        path(&mis),
        path(&own)
    );
    std::fs::write(&jobs, text).unwrap();
    let parsed = veach::batch::read_job_file(&jobs).unwrap();
    assert_eq!(parsed.len(), 12);
    let options = veach::batch::BatchOptions {
        out_dir: dir.join("out"),
        shard: veach::batch::Shard::WHOLE,
        threads: 1,
        checkpoint_every: Duration::from_secs(60),
        cancel: Default::default(),
    };
    std::fs::create_dir_all(&options.out_dir).unwrap();
    let report = veach::batch::run(&parsed, &jobs, &options, &mut |_, _, _| {});
    assert_eq!(report.scene_loads, 2, "12 jobs over 2 scenes load each scene once");
    let outcomes = &report.outcomes;
    assert_eq!(outcomes.len(), 12);
    assert!(outcomes.iter().all(|o| matches!(o.status, veach::batch::Outcome::Done(..))), "{outcomes:?}");
}
