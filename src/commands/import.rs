//! `veach import`: a Mitsuba 3 scene file as a veach scene file; and the Mitsuba scene that
//! `veach render SCENE.xml` loads through the same import.

use std::path::{Path, PathBuf};

use anyhow::bail;

use veach::{import_scene, load_scene_file, ImportOptions, Imported, LoadOptions, LoadedScene};

#[derive(clap::Args)]
pub struct ImportArgs {
    /// A Mitsuba 3 scene file (.xml)
    pub scene: PathBuf,
    /// The veach scene file to write (.toml); mesh files stay where they are
    #[arg(short, long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub mitsuba: MitsubaArgs,
}

/// What a Mitsuba scene file is imported with.
#[derive(clap::Args, Default, Clone)]
pub struct MitsubaArgs {
    /// A Mitsuba scene's parameter, over its <default>: -D spp=64 (repeatable)
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = parse_define)]
    pub define: Vec<(String, String)>,
    /// Render a path-traced Mitsuba scene (path, max_depth > 2) as its direct illumination
    #[arg(long)]
    pub direct_only: bool,
}

fn parse_define(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((name, value)) if !name.is_empty() => Ok((name.to_string(), value.to_string())),
        _ => Err(format!("{text:?}: expected NAME=VALUE")),
    }
}

impl MitsubaArgs {
    fn options(&self) -> ImportOptions {
        ImportOptions { defines: self.define.clone(), direct_only: self.direct_only }
    }
}

pub fn import(args: ImportArgs) -> anyhow::Result<()> {
    if args.output.extension().is_none_or(|e| e != "toml") {
        bail!("{}: the output must be named .toml", args.output.display());
    }
    veach::check_writable(&args.output).map_err(|m| anyhow::anyhow!("{}: {m}", args.output.display()))?;
    let folder = args.output.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let imported = import_scene(&args.scene, &args.mitsuba.options(), folder)?;
    veach::check_not_inputs([args.output.as_path()], &imported.inputs, "the scene")?;
    print_notes(&imported);
    veach::write_atomically(&args.output, |out| std::io::Write::write_all(out, imported.toml.as_bytes()))
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", args.output.display()))?;
    println!("{} -> {}", args.scene.display(), args.output.display());
    Ok(())
}

pub fn print_notes(imported: &Imported) {
    for note in &imported.notes {
        eprintln!("veach: note: {note}");
    }
}

/// A scene file of either kind, its import's notes printed; whether it renders a path-traced
/// scene's direct illumination.
pub fn load(
    path: &Path,
    mitsuba: &MitsubaArgs,
    options: &LoadOptions,
) -> anyhow::Result<(LoadedScene, bool)> {
    let (loaded, imported) = load_scene_file(path, options, &mitsuba.options())?;
    imported.iter().for_each(print_notes);
    Ok((loaded, imported.is_some_and(|i| i.direct_only)))
}
