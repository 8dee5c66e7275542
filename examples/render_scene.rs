//! The README's library example as a program: renders a bundled scene to `box.exr` with a
//! progress line on stderr. Run it with `cargo run --release --example render_scene`.

use veach::{Cancel, Origin, OutputFiles, Progress, ProgressReporter, RenderControl, RenderSection, Scene};
use veach::{Session, SessionOptions};

fn main() -> anyhow::Result<()> {
    let loaded = Scene::load("scenes/cornell-box/scene.toml".as_ref())?;
    let overrides = RenderSection { spp: Some(256), ..Default::default() };
    let settings = loaded.settings.resolve(&overrides, &Origin::CommandLine)?;
    let cancel = Cancel::new(); // keep a clone: `cancel.cancel()` from any thread stops this render
    let progress = ProgressReporter::new(|report| {
        if let Progress::Pass { pass, done, tiles } = report {
            eprint!("\rpass {pass}: {done}/{tiles} tiles");
        }
    });
    let control = RenderControl { threads: 2, cancel: cancel.clone(), progress, ..Default::default() };
    let session = Session::new(&loaded.scene, settings, SessionOptions { control, ..Default::default() })?;
    let rendered = session.run()?; // rendered.result.film holds the sums, rendered.stats the record
    rendered.write(&OutputFiles { exr: Some("box.exr".into()), ..Default::default() })?;
    Ok(())
}
