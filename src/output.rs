//! Image and result files: written atomically (to a temporary name beside the target, then
//! renamed), and EXR maps read back.

use std::fs::File;
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};

/// Runs `write` on a temporary file beside `path` and renames it onto `path` when it
/// succeeds; on any error the temporary file is removed and `path` is left untouched.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> io::Result<()> {
    let temporary = temporary_path(path);
    let result = (|| {
        let mut out = BufWriter::new(File::create(&temporary)?);
        write(&mut out)?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}

/// `dir/.name.tmp` beside `path`, on the same file system so that the rename is atomic.
fn temporary_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp"))
}

/// Writes linear RGB as an OpenEXR file of 32-bit float R, G, B channels (row 0 at the top).
pub fn write_exr(path: &Path, width: u32, height: u32, pixels: &[glam::Vec3]) -> io::Result<()> {
    use exr::prelude::{Encoding, Image, SpecificChannels, WritableImage};
    let channels = SpecificChannels::rgb(|position: exr::math::Vec2<usize>| {
        let p = pixels[position.y() * width as usize + position.x()];
        (p.x, p.y, p.z)
    });
    let image =
        Image::from_encoded_channels((width as usize, height as usize), Encoding::SMALL_LOSSLESS, channels);
    write_atomically(path, |out| image.write().to_buffered(out).map_err(|e| io::Error::other(e.to_string())))
}

/// Writes an 8-bit sRGB PNG preview: values clamped to [0, 1], then the sRGB curve.
pub fn write_png(path: &Path, width: u32, height: u32, pixels: &[glam::Vec3]) -> io::Result<()> {
    write_rgb8_png(path, width, height, &srgb8(pixels))
}

/// Linear RGB to 8-bit sRGB bytes, clamped to [0, 1].
pub fn srgb8(pixels: &[glam::Vec3]) -> Vec<u8> {
    pixels
        .iter()
        .flat_map(|p| p.to_array())
        .map(|c| (255.0 * srgb_encode(c.clamp(0.0, 1.0)) + 0.5) as u8)
        .collect()
}

/// Writes 8-bit RGB bytes (already sRGB) as a PNG.
pub fn write_rgb8_png(path: &Path, width: u32, height: u32, bytes: &[u8]) -> io::Result<()> {
    write_atomically(path, |out| {
        let mut encoder = png::Encoder::new(out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header().map_err(io::Error::other)?;
        writer.write_image_data(bytes).map_err(io::Error::other)?;
        writer.finish().map_err(io::Error::other)
    })
}

fn srgb_encode(linear: f32) -> f32 {
    if linear <= 0.0031308 {
        12.92 * linear
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    }
}

/// Reads the R, G, B channels of an EXR file as linear RGB, row 0 at the top.
pub fn read_exr(path: &Path) -> Result<(u32, u32, Vec<glam::Vec3>), String> {
    struct Pixels {
        width: usize,
        data: Vec<glam::Vec3>,
    }
    let image = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |resolution, _| Pixels {
            width: resolution.width(),
            data: vec![glam::Vec3::ZERO; resolution.width() * resolution.height()],
        },
        |pixels: &mut Pixels, position, (r, g, b, _a): (f32, f32, f32, f32)| {
            pixels.data[position.y() * pixels.width + position.x()] = glam::Vec3::new(r, g, b);
        },
    )
    .map_err(|e| format!("{}: cannot read EXR: {e}", path.display()))?;
    let size = image.layer_data.size;
    Ok((size.width() as u32, size.height() as u32, image.layer_data.channel_data.pixels.data))
}
