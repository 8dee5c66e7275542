//! Checkpoints (`.vckpt`) and parts of a frame (`.vpart`): a render's identity and its
//! accumulated sums, exactly. Layout: `VEACHFLM`, a u32 format version, a u32 header length, the
//! header as JSON, each layer's pixels row by row as six little-endian f64 (sum and sum of
//! squares of R, G, B), and a u64 content hash of everything before it.

use std::io::Write;
use std::path::{Path, PathBuf};

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::files::content_hash::hash_bytes;
use crate::files::input::one_line;
use crate::integrator::RayCounts;
use crate::render::accumulation::Accumulation;
use crate::render::film::{Film, PixelSums};
use crate::session::identity::RenderIdentity;

const MAGIC: &[u8; 8] = b"VEACHFLM";
const VERSION: u32 = 1;
const PIXEL_BYTES: usize = 6 * 8;

/// A checkpoint or part that cannot be read: the file, and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct SavedRenderError {
    pub path: PathBuf,
    pub message: String,
}

/// What is wrong with bytes that are not a checkpoint or part this veach wrote.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct Damage(pub String);

impl From<&str> for Damage {
    fn from(message: &str) -> Self {
        Damage(message.to_string())
    }
}

impl From<String> for Damage {
    fn from(message: String) -> Self {
        Damage(message)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SavedKind {
    /// A render stopped after a pass, to be resumed.
    Checkpoint,
    /// Samples `start..end` of a frame, finished, to be merged.
    Partial,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Header {
    kind: SavedKind,
    identity: RenderIdentity,
    start: u32,
    end: u32,
    passes: u32,
    seconds: f64,
    rays: RayCounts,
    /// Samples in each layer.
    layer_samples: Vec<u32>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SavedRender {
    pub kind: SavedKind,
    pub identity: RenderIdentity,
    pub accumulation: Accumulation,
}

impl SavedRender {
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let bytes = self.to_bytes()?;
        crate::files::outputs::write_atomically(path, |out| out.write_all(&bytes))
    }

    pub fn to_bytes(&self) -> std::io::Result<Vec<u8>> {
        let a = &self.accumulation;
        let header = Header {
            kind: self.kind,
            identity: self.identity.clone(),
            start: a.start,
            end: a.end,
            passes: a.passes,
            seconds: a.seconds,
            rays: a.rays,
            layer_samples: a.layers.iter().map(|l| l.samples).collect(),
        };
        let json = serde_json::to_vec(&header)?;
        let header_length = u32::try_from(json.len())
            .map_err(|_| std::io::Error::other("the header is longer than the format's 4 GiB"))?;
        let pixels = self.identity.width as usize * self.identity.height as usize;
        let mut bytes = Vec::with_capacity(16 + json.len() + a.layers.len() * pixels * PIXEL_BYTES + 8);
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&VERSION.to_le_bytes());
        bytes.extend_from_slice(&header_length.to_le_bytes());
        bytes.extend_from_slice(&json);
        for pixel in a.layers.iter().flat_map(|layer| layer.pixel_sums()) {
            for value in pixel.sum.to_array().into_iter().chain(pixel.sum_squares.to_array()) {
                bytes.extend_from_slice(&value.to_le_bytes());
            }
        }
        let hash = hash_bytes(&bytes);
        bytes.extend_from_slice(&hash.to_le_bytes());
        Ok(bytes)
    }

    /// Reads a file this module wrote; anything else gets one line naming the file.
    pub fn read(path: &Path) -> Result<SavedRender, SavedRenderError> {
        let error = |message: String| SavedRenderError { path: path.to_path_buf(), message };
        let bytes = crate::files::input::read_regular_file(path).map_err(|e| error(e.to_string()))?;
        Self::from_bytes(&bytes).map_err(|e| error(e.0))
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<SavedRender, Damage> {
        let body_end = bytes.len().checked_sub(8).ok_or("is not a veach checkpoint or part (too short)")?;
        if bytes.len() < 16 || &bytes[..8] != MAGIC {
            return Err("is not a veach checkpoint or part".into());
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != VERSION {
            return Err(Damage(format!(
                "was written in format version {version}; this veach reads version {VERSION}"
            )));
        }
        let stored_hash = u64::from_le_bytes(bytes[body_end..].try_into().expect("8 bytes"));
        if hash_bytes(&bytes[..body_end]) != stored_hash {
            return Err("is damaged or cut short (its content hash does not match)".into());
        }
        let header_length = u32::from_le_bytes(bytes[12..16].try_into().expect("4 bytes")) as usize;
        // As long as the file allows: a part of many passes lists many layers.
        let header_end = 16usize.checked_add(header_length).filter(|&end| end <= body_end);
        let header_end = header_end.ok_or("has a header longer than the file")?;
        let header: Header = serde_json::from_slice(&bytes[16..header_end])
            .map_err(|e| format!("has a bad header: {}", one_line(&e.to_string())))?;
        let accumulation = accumulation(&header, &bytes[header_end..body_end])?;
        Ok(SavedRender { kind: header.kind, identity: header.identity, accumulation })
    }
}

/// The header's layers from the pixel data, checked against the header's counts.
fn accumulation(header: &Header, data: &[u8]) -> Result<Accumulation, Damage> {
    let (width, height) = (header.identity.width, header.identity.height);
    if !(header.seconds.is_finite() && header.seconds >= 0.0) {
        return Err(Damage(format!("says it took {} seconds", header.seconds)));
    }
    if header.layer_samples.is_empty() || header.layer_samples.contains(&0) {
        return Err("holds a layer of no samples".into());
    }
    if width == 0 || height == 0 || width.checked_mul(height).is_none() {
        return Err(Damage(format!("has an image of {width}x{height} pixels")));
    }
    let layer_bytes = (width as usize).checked_mul(height as usize).and_then(|p| p.checked_mul(PIXEL_BYTES));
    let expected = layer_bytes.and_then(|b| b.checked_mul(header.layer_samples.len()));
    if expected != Some(data.len()) {
        return Err(Damage(format!(
            "holds {} bytes of pixels, not what {} layers of {width}x{height} need",
            data.len(),
            header.layer_samples.len()
        )));
    }
    let total: u64 = header.layer_samples.iter().map(|&s| s as u64).sum();
    if header.start > header.end || total != (header.end - header.start) as u64 {
        return Err(Damage(format!(
            "says samples {}..{} but its layers hold {total}",
            header.start, header.end
        )));
    }
    let layer_bytes = layer_bytes.expect("checked with the data length");
    let mut layers = Vec::new();
    for (layer, &samples) in data.chunks_exact(layer_bytes).zip(&header.layer_samples) {
        let pixels = pixel_sums(layer)?;
        layers.push(
            Film::from_pixel_sums(width, height, samples, pixels).ok_or("has layers of the wrong size")?,
        );
    }
    Ok(Accumulation {
        start: header.start,
        end: header.end,
        layers,
        passes: header.passes,
        rays: header.rays,
        seconds: header.seconds,
        pilot: None,
    })
}

/// A layer's pixels: sums are finite and sums of squares not negative (optimal MIS's values
/// can be negative); anything else is damage.
fn pixel_sums(layer: &[u8]) -> Result<Vec<PixelSums>, Damage> {
    let value = |bytes: &[u8]| f64::from_le_bytes(bytes.try_into().expect("8 bytes"));
    let mut pixels = Vec::with_capacity(layer.len() / PIXEL_BYTES);
    for (index, pixel) in layer.chunks_exact(PIXEL_BYTES).enumerate() {
        let v = |i: usize| value(&pixel[8 * i..8 * i + 8]);
        let sums = PixelSums { sum: DVec3::new(v(0), v(1), v(2)), sum_squares: DVec3::new(v(3), v(4), v(5)) };
        let squares_valid = sums.sum_squares.is_finite() && sums.sum_squares.min_element() >= 0.0;
        if !(sums.sum.is_finite() && squares_valid) {
            return Err(Damage(format!(
                "holds a sum that is not finite, or a negative sum of squares, at pixel {index}"
            )));
        }
        pixels.push(sums);
    }
    Ok(pixels)
}
