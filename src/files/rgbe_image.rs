//! Radiance RGBE (`.hdr`) images as linear RGB, row 0 at the top. The header's size is checked
//! against the pixel and memory budgets before any pixel is decoded.

use std::io::BufReader;
use std::path::Path;

use image::codecs::hdr::HdrDecoder;

use super::image_file::{check_file_holds, check_image_size, ImageReadError, BYTES_PER_READ_PIXEL};

/// Run-length rows hold at most 127 pixels in 2 bytes per channel (16 a byte); the old format's
/// repeat counts can hold more, so the bound is set far above any photograph's.
const RGBE_PIXELS_PER_BYTE: u64 = 4096;

/// Errors do not repeat the path: callers name it.
pub fn read_rgbe(path: &Path) -> Result<(u32, u32, Vec<glam::Vec3>), ImageReadError> {
    super::input::check_regular_file(path)?;
    let decode = |e: image::ImageError| ImageReadError::Decode(e.to_string());
    let file = std::fs::File::open(path).map_err(|e| ImageReadError::Decode(e.to_string()))?;
    let decoder = HdrDecoder::new(BufReader::new(file)).map_err(decode)?;
    let (width, height) = (decoder.metadata().width, decoder.metadata().height);
    check_image_size(width, height, BYTES_PER_READ_PIXEL)?;
    check_file_holds(path, width, height, RGBE_PIXELS_PER_BYTE)?;
    let texels = decoder.read_image_hdr().map_err(decode)?;
    Ok((width, height, texels.into_iter().map(|pixel| glam::Vec3::from_array(pixel.0)).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat (not run-length encoded) RGBE file of `pixels`, rows top first.
    fn rgbe_file(width: u32, height: u32, pixels: &[[u8; 4]]) -> Vec<u8> {
        let mut bytes =
            format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n").into_bytes();
        pixels.iter().for_each(|p| bytes.extend_from_slice(p));
        bytes
    }

    #[test]
    fn texels_are_mantissa_times_two_to_the_exponent_row_zero_first() {
        let dir = std::env::temp_dir().join(format!("veach-rgbe-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("two.hdr");
        // m / 256 · 2^(e − 128), as Ward's and Mitsuba's readers decode it: 128 at e = 129 is 1.
        std::fs::write(&path, rgbe_file(1, 2, &[[128, 64, 0, 129], [128, 128, 128, 130]])).unwrap();
        let (width, height, texels) = read_rgbe(&path).unwrap();
        assert_eq!((width, height), (1, 2));
        assert_eq!(texels[0], glam::Vec3::new(1.0, 0.5, 0.0));
        assert_eq!(texels[1], glam::Vec3::splat(2.0));
        std::fs::write(&path, rgbe_file(70000, 70000, &[])).unwrap();
        assert!(matches!(read_rgbe(&path), Err(ImageReadError::TooManyPixels(_))), "refused from its header");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
