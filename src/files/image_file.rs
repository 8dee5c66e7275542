//! Images as files: linear RGB to EXR, sRGB PNG previews, and EXR maps read back.

use std::io::{self, Write};
use std::path::Path;

use super::input::InputError;
use super::outputs::write_atomically;
use crate::process::memory::TooLarge;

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

/// Why an EXR map cannot be read; callers name the file.
#[derive(Debug, thiserror::Error)]
pub enum ImageReadError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error("cannot read EXR: {0}")]
    Exr(exr::error::Error),
    #[error("the image has {0} pixels, more than the {MAX_READ_PIXELS} veach reads")]
    TooManyPixels(usize),
    #[error("cannot read the image: {0}")]
    Decode(String),
    #[error(transparent)]
    Memory(#[from] TooLarge),
}

impl From<exr::error::Error> for ImageReadError {
    fn from(error: exr::error::Error) -> Self {
        ImageReadError::Exr(error)
    }
}

/// Largest image `read_exr` decodes: 2^28 pixels (16384 × 16384).
pub const MAX_READ_PIXELS: usize = 1 << 28;
/// Memory per pixel while reading a map and building its sampling distributions.
pub const BYTES_PER_READ_PIXEL: f64 = 64.0;

/// An image's size from its header against the pixel budget and the memory free for
/// `bytes_per_pixel` each, before anything is allocated for it.
pub fn check_image_size(width: u32, height: u32, bytes_per_pixel: f64) -> Result<(), ImageReadError> {
    let pixels = width as usize * height as usize;
    if pixels > MAX_READ_PIXELS {
        return Err(ImageReadError::TooManyPixels(pixels));
    }
    if pixels == 0 {
        return Err(ImageReadError::Decode("the image is empty".into()));
    }
    crate::process::memory::check_fits(pixels as f64 * bytes_per_pixel, "the image")?;
    Ok(())
}

/// Reads the R, G, B channels of an EXR file as linear RGB, row 0 at the top.
/// Errors do not repeat the path: callers name it. The header is read first, so that a file
/// that claims a huge size is refused before anything is allocated for it.
pub fn read_exr(path: &Path) -> Result<(u32, u32, Vec<glam::Vec3>), ImageReadError> {
    super::input::check_regular_file(path)?;
    let meta = exr::meta::MetaData::read_from_file(path, false)?;
    let pixels: usize = meta.headers.iter().map(|h| h.layer_size.area()).fold(0, usize::saturating_add);
    if pixels > MAX_READ_PIXELS {
        return Err(ImageReadError::TooManyPixels(pixels));
    }
    let file_bytes = std::fs::metadata(path).map_err(|e| ImageReadError::Decode(e.to_string()))?.len();
    check_exr_fits_its_file(&meta.headers, file_bytes)?;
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
        .from_file(path)?;
    let size = image.layer_data.size;
    Ok((size.width() as u32, size.height() as u32, image.layer_data.channel_data.pixels.data))
}

/// An image's size from its header against the bytes of its file: a compressed image still needs
/// a byte for every `most_pixels_per_byte` of its pixels, so a short file that claims a huge
/// image is refused before the image is allocated.
pub fn check_file_holds(
    path: &Path,
    width: u32,
    height: u32,
    most_pixels_per_byte: u64,
) -> Result<(), ImageReadError> {
    let file_bytes = std::fs::metadata(path).map_err(|e| ImageReadError::Decode(e.to_string()))?.len();
    let least_bytes = (width as u64 * height as u64).div_ceil(most_pixels_per_byte);
    if least_bytes > file_bytes {
        return Err(ImageReadError::Decode(format!(
            "the header claims {width} x {height} pixels, which need at least {least_bytes} bytes, and the file has {file_bytes} (cut short?)"
        )));
    }
    Ok(())
}

/// The most each EXR compression can shrink pixel data (deflate's 1032:1 for the zip family,
/// a 128-byte run in 2 bytes for RLE, a flat 4 × 4 block in 3 bytes for B44A); PIZ, DWA and HTJ2K have
/// no such bound and get 2^16.
fn most_shrinking(compression: exr::compression::Compression) -> u64 {
    use exr::compression::Compression::*;
    match compression {
        Uncompressed => 1,
        RLE => 64,
        ZIP1 | ZIP16 => 1032,
        PXR24 => 1376,
        B44 => 3,
        B44A => 11,
        PIZ | DWAA(_) | DWAB(_) | HTJ2K32 | HTJ2K256 => 1 << 16,
    }
}

/// The bytes of a header's full-resolution pixels, each channel at its subsampling (one of 0 is
/// left for the reader to refuse); mip levels would only add to it.
fn base_level_bytes(header: &exr::meta::header::Header) -> u64 {
    let (width, height) = (header.layer_size.width() as u64, header.layer_size.height() as u64);
    let channel_bytes = |channel: &exr::meta::attribute::ChannelDescription| {
        let (x, y) = (channel.sampling.x() as u64, channel.sampling.y() as u64);
        match x == 0 || y == 0 {
            true => 0,
            false => (width / x) * (height / y) * channel.sample_type.bytes_per_sample() as u64,
        }
    };
    header.channels.list.iter().map(channel_bytes).fold(0u64, u64::saturating_add)
}

/// A header's claims against the file that holds it: each chunk has an 8-byte offset and at
/// least an 8-byte chunk header, and its pixels shrink no more than its compression can.
fn check_exr_fits_its_file(
    headers: &[exr::meta::header::Header],
    file_bytes: u64,
) -> Result<(), ImageReadError> {
    let mut least_bytes = 0u64;
    for header in headers.iter().filter(|h| !h.deep) {
        let pixel_bytes = base_level_bytes(header);
        least_bytes = least_bytes
            .saturating_add(16 * header.chunk_count as u64)
            .saturating_add(pixel_bytes.div_ceil(most_shrinking(header.compression)));
    }
    if least_bytes > file_bytes {
        return Err(ImageReadError::Decode(format!(
            "the header claims pixels that need at least {least_bytes} bytes, and the file has {file_bytes} (cut short?)"
        )));
    }
    Ok(())
}

/// Writes 8-bit RGB bytes (already sRGB) as one PNG file.
pub fn write_rgb8_png(path: &Path, width: u32, height: u32, bytes: &[u8]) -> io::Result<()> {
    let png = rgb8_png_bytes(width, height, bytes)?;
    write_atomically(path, |out| out.write_all(&png))
}
