//! `-D NAME=VALUE` changes the scene, so it is part of what a render is: parts and checkpoints
//! made under one value are neither merged with nor resumed under another, and a value the scene
//! never reads is refused.

use std::path::{Path, PathBuf};

use crate::support::common::{scratch, stderr, veach, write};

/// An 8 × 8 scene whose rectangle reflects `$c`, lit by a constant environment.
fn scene_with_a_parameter(dir: &Path) -> PathBuf {
    write(
        dir,
        "scene.xml",
        "<scene version=\"3.0.0\">\n<default name=\"c\" value=\"0.5\"/>\n<integrator type=\"direct\"/>\n\
         <sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>\n\
         <transform name=\"to_world\"><lookat origin=\"0, 0, 4\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>\n\
         <sampler type=\"independent\"><integer name=\"sample_count\" value=\"8\"/></sampler>\n\
         <film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/><integer name=\"height\" value=\"8\"/></film>\n\
         </sensor>\n\
         <shape type=\"rectangle\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"$c, $c, $c\"/></bsdf></shape>\n\
         <emitter type=\"constant\"><rgb name=\"radiance\" value=\"1, 1, 1\"/></emitter>\n</scene>\n",
    )
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Renders pixel samples `samples` of the scene under `-D c=VALUE` into the part `part`.
fn render_part(scene: &Path, samples: &str, value: &str, part: &Path) {
    let define = format!("c={value}");
    let run = veach(&[
        "render",
        path(scene),
        "--samples",
        samples,
        "--samples-per-pass",
        "4",
        "--partial",
        path(part),
        "-D",
        &define,
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
}

#[test]
fn parts_rendered_under_other_parameters_are_not_merged() {
    let dir = scratch("xml-parameters-parts");
    let scene = scene_with_a_parameter(&dir);
    let (first, second, other) = (dir.join("a.vpart"), dir.join("b.vpart"), dir.join("c.vpart"));
    render_part(&scene, "0..4", "0.9", &first);
    render_part(&scene, "4..8", "0.9", &second);
    render_part(&scene, "4..8", "0.05", &other);
    let out = dir.join("out.exr");
    let merged = veach(&["merge", path(&first), path(&second), "-o", path(&out)]);
    assert!(merged.status.success(), "parts of one render merge: {}", stderr(&merged));
    std::fs::remove_file(&out).unwrap();
    std::fs::remove_file(dir.join("out.png")).unwrap();

    let refused = veach(&["merge", path(&first), path(&other), "-o", path(&out)]);
    let error = stderr(&refused);
    assert!(!refused.status.success());
    assert!(error.contains("-D c=0.9 then, c=0.05 now"), "{error}");
    assert_eq!(error.lines().count(), 1, "{error}");
    assert!(!out.exists() && !dir.join("out.png").exists());
}

#[test]
fn a_checkpoint_resumes_only_under_its_own_parameters() {
    let dir = scratch("xml-parameters-checkpoint");
    let scene = scene_with_a_parameter(&dir);
    let (part, checkpoint) = (dir.join("p.vpart"), dir.join("c.vckpt"));
    render_part(&scene, "0..4", "0.9", &part);
    // A checkpoint of samples 0..4, as a stopped render leaves it.
    let mut saved = veach::session::saved_render::SavedRender::read(&part).unwrap();
    saved.kind = veach::session::saved_render::SavedKind::Checkpoint;
    saved.write(&checkpoint).unwrap();

    let out = dir.join("o.exr");
    let resume = |defines: &[&str]| {
        veach(
            &[
                &[
                    "render",
                    path(&scene),
                    "-o",
                    path(&out),
                    "--resume",
                    path(&checkpoint),
                    "--samples-per-pass",
                    "4",
                ],
                defines,
            ]
            .concat(),
        )
    };
    let other = resume(&["-D", "c=0.05"]);
    assert!(stderr(&other).ends_with("another render: -D c=0.9 then, c=0.05 now"), "{}", stderr(&other));
    let unset = resume(&[]);
    assert!(stderr(&unset).ends_with("another render: -D c=0.9 then, c unset now"), "{}", stderr(&unset));
    assert!(!out.exists());
    let same = resume(&["-D", "c=0.9"]);
    assert!(same.status.success(), "{}", stderr(&same));
    assert!(out.exists());
}

#[test]
fn a_parameter_the_scene_does_not_read_is_refused() {
    let dir = scratch("xml-parameters-unread");
    let scene = scene_with_a_parameter(&dir);
    let out = dir.join("o.exr");
    let run = veach(&["render", path(&scene), "-o", path(&out), "-D", "c=0.2", "-D", "spp=64"]);
    let expected = format!(
        "veach: {}:1: -D spp=...: the scene reads no $spp, so the value would change nothing",
        scene.display()
    );
    assert_eq!(stderr(&run), expected);
    assert!(!run.status.success() && !out.exists());
    let import = veach(&["import", path(&scene), "-o", path(&dir.join("s.toml")), "-D", "spp=64"]);
    assert!(
        stderr(&import).ends_with("the scene reads no $spp, so the value would change nothing"),
        "{}",
        stderr(&import)
    );
}
