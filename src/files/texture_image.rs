//! Images for textures: PNG, JPEG, EXR and RGBE, row 0 at the top, each size checked against the
//! pixel and memory budgets from its header before anything is decoded.

use std::io::BufReader;
use std::path::Path;

use glam::Vec3;

use super::image_file::{check_file_holds, check_image_size, read_exr, ImageReadError};
use super::rgbe_image::read_rgbe;

/// At most deflate's 1032:1 over pixels of 1 bit: what a PNG's bytes can hold.
const PNG_PIXELS_PER_BYTE: u64 = 8 * 1032;
/// A baseline or progressive JPEG spends at least a bit on each 8 × 8 block (its DC term).
const JPEG_PIXELS_PER_BYTE: u64 = 512;

/// Memory per pixel while decoding and converting an 8-bit image.
const BYTES_PER_TEXTURE_PIXEL: f64 = 24.0;

/// An image's colours as stored: `srgb` when they are sRGB-encoded (8 or 16 bits per channel).
#[derive(Debug, Clone, PartialEq)]
pub struct TextureImage {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<Vec3>,
    pub srgb: bool,
}

/// Reads `path` by its extension.
pub fn read_texture_image(path: &Path) -> Result<TextureImage, ImageReadError> {
    super::input::check_regular_file(path)?;
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or_default().to_lowercase();
    match extension.as_str() {
        "png" => read_png(path),
        "jpg" | "jpeg" => read_jpeg(path),
        "exr" | "hdr" => {
            let (width, height, texels) = read_float_image(path)?;
            Ok(TextureImage { width, height, texels, srgb: false })
        }
        other => Err(ImageReadError::Decode(format!(
            "images .{other} are not read (PNG, JPEG, EXR and RGBE .hdr are)"
        ))),
    }
}

/// A linear image by its extension: Radiance RGBE (`.hdr`) or else OpenEXR.
pub fn read_float_image(path: &Path) -> Result<(u32, u32, Vec<Vec3>), ImageReadError> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("hdr") => read_rgbe(path),
        _ => read_exr(path),
    }
}

fn check_size(width: u32, height: u32) -> Result<(), ImageReadError> {
    check_image_size(width, height, BYTES_PER_TEXTURE_PIXEL)
}

/// Grey, grey and alpha, RGB or RGBA samples (alpha dropped) as colours in [0, 1].
fn colours(samples: &[f32], channels: usize) -> Vec<Vec3> {
    samples
        .chunks_exact(channels)
        .map(|c| match channels {
            1 | 2 => Vec3::splat(c[0]),
            _ => Vec3::new(c[0], c[1], c[2]),
        })
        .collect()
}

fn read_png(path: &Path) -> Result<TextureImage, ImageReadError> {
    let decode = |e: png::DecodingError| ImageReadError::Decode(e.to_string());
    let file = std::fs::File::open(path).map_err(|e| ImageReadError::Decode(e.to_string()))?;
    let mut decoder = png::Decoder::new(BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(decode)?;
    let (width, height) = (reader.info().width, reader.info().height);
    check_size(width, height)?;
    check_file_holds(path, width, height, PNG_PIXELS_PER_BYTE)?;
    let mut buffer = vec![0; reader.output_buffer_size().ok_or(ImageReadError::TooManyPixels(usize::MAX))?];
    let frame = reader.next_frame(&mut buffer).map_err(decode)?;
    let bytes = &buffer[..frame.buffer_size()];
    let channels = frame.color_type.samples();
    let samples: Vec<f32> = match frame.bit_depth {
        png::BitDepth::Sixteen => {
            bytes.chunks_exact(2).map(|b| u16::from_be_bytes([b[0], b[1]]) as f32 / 65535.0).collect()
        }
        _ => bytes.iter().map(|&b| b as f32 / 255.0).collect(),
    };
    Ok(TextureImage { width, height, texels: colours(&samples, channels), srgb: true })
}

fn read_jpeg(path: &Path) -> Result<TextureImage, ImageReadError> {
    let decode = |e: jpeg_decoder::Error| ImageReadError::Decode(e.to_string());
    let file = std::fs::File::open(path).map_err(|e| ImageReadError::Decode(e.to_string()))?;
    let mut decoder = jpeg_decoder::Decoder::new(BufReader::new(file));
    decoder.read_info().map_err(decode)?;
    let info = decoder.info().ok_or_else(|| ImageReadError::Decode("no JPEG header".into()))?;
    check_size(info.width as u32, info.height as u32)?;
    check_file_holds(path, info.width as u32, info.height as u32, JPEG_PIXELS_PER_BYTE)?;
    let channels = match info.pixel_format {
        jpeg_decoder::PixelFormat::L8 => 1,
        jpeg_decoder::PixelFormat::RGB24 => 3,
        other => return Err(ImageReadError::Decode(format!("JPEG pixels {other:?} are not read"))),
    };
    let bytes = decoder.decode().map_err(decode)?;
    let samples: Vec<f32> = bytes.iter().map(|&b| b as f32 / 255.0).collect();
    Ok(TextureImage {
        width: info.width as u32,
        height: info.height as u32,
        texels: colours(&samples, channels),
        srgb: true,
    })
}
