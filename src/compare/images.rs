//! The comparison's pictures: each configuration's image, a false-colour map of its relative
//! error against the reference, and one contact sheet of all of them.

use std::path::Path;

use glam::Vec3;
use plotters::prelude::*;

use super::{CompareError, Comparison};
use crate::files::image_file::{srgb8, write_rgb8_png};
use crate::math::color::luminance;
use crate::measure::RELATIVE_EPSILON;

/// Stops of the error colour map, from no error (black) to 100 % or more (white).
const ERROR_COLOURS: [[f32; 3]; 5] =
    [[0.0, 0.0, 0.0], [0.23, 0.06, 0.50], [0.80, 0.20, 0.35], [0.99, 0.65, 0.04], [1.0, 1.0, 1.0]];

/// |x − r| / (r + ε) of each pixel's luminance, mapped to 8-bit colours (saturating at 1).
pub fn relative_error_colours(image: &[Vec3], reference: &[Vec3]) -> Vec<u8> {
    image
        .iter()
        .zip(reference)
        .flat_map(|(x, r)| {
            let (x, r) = (luminance(*x) as f64, luminance(*r) as f64);
            let t = ((x - r).abs() / (r.abs() + RELATIVE_EPSILON)).min(1.0) as f32
                * (ERROR_COLOURS.len() - 1) as f32;
            let (low, frac) = ((t.floor() as usize).min(ERROR_COLOURS.len() - 2), t - t.floor().min(3.0));
            let (a, b) = (Vec3::from_array(ERROR_COLOURS[low]), Vec3::from_array(ERROR_COLOURS[low + 1]));
            a.lerp(b, frac.min(1.0)).to_array().map(|c| (255.0 * c + 0.5) as u8)
        })
        .collect()
}

/// File names of the pictures written for one configuration.
pub fn picture_names(slug: &str) -> (String, String) {
    (format!("{slug}.png"), format!("{slug}_error.png"))
}

/// Writes `reference.png`, each configuration's image and error map, and `contact_sheet.png`.
pub fn write_images(comparison: &Comparison, dir: &Path, slugs: &[String]) -> Result<(), CompareError> {
    let (w, h) = (comparison.width, comparison.height);
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        write_rgb8_png(&path, w, h, bytes).map_err(|e| CompareError::io(&path, e))
    };
    let reference = srgb8(&comparison.reference.pixels);
    write("reference.png", &reference)?;
    let mut tiles = vec![Tile { label: "reference".into(), image: reference, error: None }];
    for (result, slug) in comparison.results.iter().zip(slugs) {
        let (image_name, error_name) = picture_names(slug);
        let image = srgb8(&result.image);
        let error = relative_error_colours(&result.image, &comparison.reference.pixels);
        write(&image_name, &image)?;
        write(&error_name, &error)?;
        tiles.push(Tile { label: result.label.clone(), image, error: Some(error) });
    }
    write_contact_sheet(dir, w, h, &tiles)
}

const CAPTION: u32 = 28;

/// One column of the contact sheet: sRGB bytes of an image and of its error map.
struct Tile {
    label: String,
    image: Vec<u8>,
    error: Option<Vec<u8>>,
}

/// A grid: one column per picture, the image above its error map, each with a caption.
fn write_contact_sheet(dir: &Path, w: u32, h: u32, tiles: &[Tile]) -> Result<(), CompareError> {
    let (sheet_w, sheet_h) = (w * tiles.len() as u32, 2 * (h + CAPTION));
    let mut canvas = vec![255u8; (sheet_w * sheet_h * 3) as usize];
    let mut blit = |bytes: &[u8], x0: u32, y0: u32| {
        for y in 0..h {
            let row = ((y0 + y) * sheet_w + x0) as usize * 3;
            canvas[row..row + (w * 3) as usize]
                .copy_from_slice(&bytes[(y * w * 3) as usize..((y + 1) * w * 3) as usize]);
        }
    };
    for (column, tile) in tiles.iter().enumerate() {
        let x0 = column as u32 * w;
        blit(&tile.image, x0, CAPTION);
        if let Some(error) = &tile.error {
            blit(error, x0, 2 * CAPTION + h);
        }
    }
    let path = dir.join("contact_sheet.png");
    let text_error = |e: String| CompareError::Message(format!("{}: {e}", path.display()));
    {
        let area = BitMapBackend::with_buffer(&mut canvas, (sheet_w, sheet_h)).into_drawing_area();
        let style = ("sans-serif", 18).into_font().color(&BLACK);
        for (column, tile) in tiles.iter().enumerate() {
            let x = column as i32 * w as i32 + 6;
            area.draw_text(&tile.label, &style, (x, 5)).map_err(|e| text_error(e.to_string()))?;
            let caption =
                if tile.error.is_some() { "relative error" } else { "error: black 0, white ≥ 100 %" };
            area.draw_text(caption, &style, (x, (CAPTION + h) as i32 + 5))
                .map_err(|e| text_error(e.to_string()))?;
        }
        area.present().map_err(|e| text_error(e.to_string()))?;
    }
    write_rgb8_png(&path, sheet_w, sheet_h, &canvas).map_err(|e| CompareError::io(&path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_colours_run_from_black_to_white() {
        let reference = [Vec3::ONE, Vec3::ONE, Vec3::ONE];
        let image = [Vec3::ONE, Vec3::splat(1.5), Vec3::splat(5.0)];
        let colours = relative_error_colours(&image, &reference);
        assert_eq!(&colours[0..3], &[0, 0, 0], "no error is black");
        assert_eq!(&colours[6..9], &[255, 255, 255], "100 % or more is white");
        let middle = &colours[3..6];
        assert!(middle.iter().any(|&c| c > 0) && middle.iter().any(|&c| c < 255), "{middle:?}");
    }
}
