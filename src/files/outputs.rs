//! Output files, written together: regular files go to temporaries beside their targets and
//! are renamed into place only once all of them are written, so a run's outputs appear all
//! together or not at all. An existing file that is not a regular one (/dev/null, a FIFO) is
//! written in place, never replaced.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::process::interrupt;

/// Outputs being written; dropped before `commit`, it removes its temporaries.
#[derive(Default)]
pub struct Outputs {
    staged: Vec<Staged>,
}

struct Staged {
    temporary: PathBuf,
    target: PathBuf,
}

impl Outputs {
    pub fn new() -> Self {
        Outputs::default()
    }

    pub fn write(&mut self, path: &Path, bytes: &[u8]) -> io::Result<()> {
        self.write_with(path, |out| out.write_all(bytes))
    }

    /// Runs `write` on the file that becomes `path`.
    pub fn write_with(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
    ) -> io::Result<()> {
        if is_special_file(path) {
            let mut out = BufWriter::new(OpenOptions::new().write(true).open(path)?);
            write(&mut out)?;
            return out.into_inner().map_err(|e| e.into_error())?.sync_all().or_else(ignore_unsupported);
        }
        let temporary = temporary_path(path);
        interrupt::register_temporary(&temporary);
        self.staged.push(Staged { temporary: temporary.clone(), target: path.to_path_buf() });
        let mut out = BufWriter::new(File::create(&temporary)?);
        write(&mut out)?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()
    }

    /// Renames every temporary onto its target.
    pub fn commit(mut self) -> io::Result<()> {
        for staged in std::mem::take(&mut self.staged) {
            let renamed = std::fs::rename(&staged.temporary, &staged.target);
            if renamed.is_err() {
                let _ = std::fs::remove_file(&staged.temporary);
            }
            interrupt::unregister_temporary(&staged.temporary);
            renamed?;
        }
        Ok(())
    }
}

impl Drop for Outputs {
    fn drop(&mut self) {
        for staged in &self.staged {
            let _ = std::fs::remove_file(&staged.temporary);
            interrupt::unregister_temporary(&staged.temporary);
        }
    }
}

/// Devices and FIFOs cannot be synced; what was written has reached them.
fn ignore_unsupported(error: io::Error) -> io::Result<()> {
    match error.raw_os_error() {
        Some(22) => Ok(()), // EINVAL: fsync on a special file
        _ => Err(error),
    }
}

/// An existing file that is not a regular file or a directory: a device, a FIFO, a socket.
pub fn is_special_file(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Writes one file as `Outputs` does.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> io::Result<()> {
    let mut outputs = Outputs::new();
    outputs.write_with(path, write)?;
    outputs.commit()
}

/// `dir/.name.tmp` beside `path`, on the same file system so that the rename is atomic.
fn temporary_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp"))
}

/// Why `path` cannot be written, checked before any work: a folder, or a missing folder.
pub fn check_writable(path: &Path) -> Result<(), String> {
    if path.is_dir() {
        return Err("is a directory".into());
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(format!("its folder {} does not exist", parent.display()));
    }
    Ok(())
}

/// Whether two paths name the same file: the same inode if both exist, else the same
/// absolute path once the folder's links are resolved.
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        return ma.dev() == mb.dev() && ma.ino() == mb.ino();
    }
    let resolved = |p: &Path| -> Option<PathBuf> {
        let parent = p.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        Some(std::fs::canonicalize(parent).ok()?.join(p.file_name()?))
    };
    resolved(a).is_some() && resolved(a) == resolved(b)
}

/// Linear RGB as an OpenEXR file of 32-bit float R, G, B channels (row 0 at the top).
pub fn exr_bytes(width: u32, height: u32, pixels: &[glam::Vec3]) -> io::Result<Vec<u8>> {
    use exr::prelude::{Encoding, Image, SpecificChannels, WritableImage};
    let channels = SpecificChannels::rgb(|position: exr::math::Vec2<usize>| {
        let p = pixels[position.y() * width as usize + position.x()];
        (p.x, p.y, p.z)
    });
    let image =
        Image::from_encoded_channels((width as usize, height as usize), Encoding::SMALL_LOSSLESS, channels);
    let mut bytes = io::Cursor::new(Vec::new());
    image.write().to_buffered(&mut bytes).map_err(|e| io::Error::other(e.to_string()))?;
    Ok(bytes.into_inner())
}

/// Stages a film's means as an EXR and, if asked, a PNG preview.
pub fn stage_image(
    outputs: &mut Outputs,
    film: &crate::render::film::Film,
    exr: &Path,
    png: Option<&Path>,
) -> io::Result<()> {
    let pixels = film.means();
    outputs.write(exr, &exr_bytes(film.width, film.height, &pixels)?)?;
    if let Some(png) = png {
        outputs.write(png, &png_bytes(film.width, film.height, &pixels)?)?;
    }
    Ok(())
}

/// Writes linear RGB as an EXR file (see `exr_bytes`).
pub fn write_exr(path: &Path, width: u32, height: u32, pixels: &[glam::Vec3]) -> io::Result<()> {
    let bytes = exr_bytes(width, height, pixels)?;
    write_atomically(path, |out| out.write_all(&bytes))
}

/// An 8-bit sRGB PNG preview: values clamped to [0, 1], then the sRGB curve.
pub fn png_bytes(width: u32, height: u32, pixels: &[glam::Vec3]) -> io::Result<Vec<u8>> {
    rgb8_png_bytes(width, height, &srgb8(pixels))
}

/// Linear RGB to 8-bit sRGB bytes, clamped to [0, 1].
pub fn srgb8(pixels: &[glam::Vec3]) -> Vec<u8> {
    pixels
        .iter()
        .flat_map(|p| p.to_array())
        .map(|c| (255.0 * srgb_encode(c.clamp(0.0, 1.0)) + 0.5) as u8)
        .collect()
}

/// 8-bit RGB bytes (already sRGB) as a PNG file.
pub fn rgb8_png_bytes(width: u32, height: u32, bytes: &[u8]) -> io::Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let mut writer = encoder.write_header().map_err(io::Error::other)?;
    writer.write_image_data(bytes).map_err(io::Error::other)?;
    writer.finish().map_err(io::Error::other)?;
    Ok(out)
}

fn srgb_encode(linear: f32) -> f32 {
    if linear <= 0.0031308 {
        12.92 * linear
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    }
}

/// Reads the R, G, B channels of an EXR file as linear RGB, row 0 at the top.
/// Largest image `read_exr` decodes: 2^28 pixels (16384 × 16384).
pub const MAX_READ_PIXELS: usize = 1 << 28;
/// Memory per pixel while reading a map and building its sampling distributions.
const BYTES_PER_READ_PIXEL: f64 = 64.0;

/// Errors do not repeat the path: callers name it. The header is read first, so that a file
/// that claims a huge size is refused before anything is allocated for it.
pub fn read_exr(path: &Path) -> Result<(u32, u32, Vec<glam::Vec3>), String> {
    crate::files::input::check_regular_file(path)?;
    let meta =
        exr::meta::MetaData::read_from_file(path, false).map_err(|e| format!("cannot read EXR: {e}"))?;
    let pixels: usize = meta.headers.iter().map(|h| h.layer_size.area()).fold(0, usize::saturating_add);
    if pixels > MAX_READ_PIXELS {
        return Err(format!("the EXR has {pixels} pixels, more than the {MAX_READ_PIXELS} veach reads"));
    }
    crate::process::memory::check_fits(pixels as f64 * BYTES_PER_READ_PIXEL, "the EXR")?;
    struct Pixels {
        width: usize,
        data: Vec<glam::Vec3>,
    }
    use exr::prelude::{ReadChannels, ReadLayers};
    // One thread: a parallel decoder that fails leaves its other blocks decoding in the pool.
    let image = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |resolution, _| Pixels {
                width: resolution.width(),
                data: vec![glam::Vec3::ZERO; resolution.width() * resolution.height()],
            },
            |pixels: &mut Pixels, position, (r, g, b, _a): (f32, f32, f32, f32)| {
                pixels.data[position.y() * pixels.width + position.x()] = glam::Vec3::new(r, g, b);
            },
        )
        .first_valid_layer()
        .all_attributes()
        .non_parallel()
        .from_file(path)
        .map_err(|e| format!("cannot read EXR: {e}"))?;
    let size = image.layer_data.size;
    Ok((size.width() as u32, size.height() as u32, image.layer_data.channel_data.pixels.data))
}

/// Writes 8-bit RGB bytes (already sRGB) as one PNG file.
pub fn write_rgb8_png(path: &Path, width: u32, height: u32, bytes: &[u8]) -> io::Result<()> {
    let png = rgb8_png_bytes(width, height, bytes)?;
    write_atomically(path, |out| out.write_all(&png))
}
