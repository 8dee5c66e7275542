//! A lat-long map of radiance and how radiance between its texels is found: constant over each
//! texel (veach's own maps), or bilinear between texel values as Mitsuba 3's `envmap` reads them.

use glam::Vec2;

use crate::math::color::{luminance, Rgb};
use crate::math::limits::MAX_RADIANCE;

/// A map that cannot light a scene, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct MapError(pub String);

/// How radiance is read between texel values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Constant over each texel's square of (u, v).
    #[default]
    Nearest,
    /// Bilinear between values at u = (x + ½) / width (wrapping around) and v = y / (height − 1),
    /// so that row 0 is the zenith itself and the last row the nadir.
    Bilinear,
}

/// Radiance per texel, row-major, row 0 at the zenith.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentMap {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<Rgb>,
    pub interpolation: Interpolation,
}

/// Cells of (u, v) that a sampling distribution draws from, each with a weight that bounds the
/// radiance × sin θ in it; cell column 0 starts at u = `u_offset`.
pub struct SamplingCells {
    pub width: usize,
    pub height: usize,
    pub weights: Vec<f64>,
    pub u_offset: f32,
}

impl EnvironmentMap {
    pub fn constant(radiance: Rgb) -> Self {
        EnvironmentMap { width: 1, height: 1, texels: vec![radiance], interpolation: Interpolation::Nearest }
    }

    /// Checks a map read from a file: it must have texels, all finite and at most
    /// `MAX_RADIANCE`; negative components (left by some filtering tools) are clamped to 0.
    pub fn from_texels(width: usize, height: usize, texels: Vec<Rgb>) -> Result<Self, MapError> {
        if width == 0 || height == 0 || texels.len() != width * height {
            return Err(MapError(format!("the map has no texels ({width} x {height})")));
        }
        if let Some(index) = texels.iter().position(|t| !t.is_finite()) {
            let (x, y) = (index % width, index / width);
            return Err(MapError(format!("texel ({x}, {y}) is {}, not a finite radiance", texels[index])));
        }
        let texels = texels.into_iter().map(|t| t.max(Rgb::ZERO)).collect();
        let map = EnvironmentMap { width, height, texels, interpolation: Interpolation::Nearest };
        map.check_scaled(1.0)?;
        Ok(map)
    }

    /// Every texel times `scale` must be at most `MAX_RADIANCE`: beyond it radiance over a pdf
    /// overflows f32.
    pub fn check_scaled(&self, scale: f32) -> Result<(), MapError> {
        let Some(index) = self.texels.iter().position(|t| t.max_element() * scale > MAX_RADIANCE) else {
            return Ok(());
        };
        let (x, y) = (index % self.width, index / self.width);
        let brightest = self.texels[index].max_element() * scale;
        let scaled = if scale == 1.0 { String::new() } else { format!(" scaled by {scale}") };
        Err(MapError(format!(
            "texel ({x}, {y}){scaled} has radiance {brightest:e}, above the largest, {MAX_RADIANCE:e}"
        )))
    }

    /// The map read with `interpolation`; bilinear needs two rows, the zenith's and the nadir's,
    /// unless the map is constant, which reads alike either way.
    pub fn interpolated(self, interpolation: Interpolation) -> Result<Self, MapError> {
        if self.is_constant() {
            return Ok(self);
        }
        if interpolation == Interpolation::Bilinear && self.height < 2 {
            return Err(MapError(format!(
                "bilinear interpolation needs at least 2 rows, not {}",
                self.height
            )));
        }
        Ok(EnvironmentMap { interpolation, ..self })
    }

    fn texel(&self, x: usize, y: usize) -> Rgb {
        self.texels[y * self.width + x]
    }

    /// The four texel values around the square from value (x, y), wrapping around in u.
    fn corners(&self, x: usize, y: usize) -> [Rgb; 4] {
        let next = (x + 1) % self.width;
        [self.texel(x, y), self.texel(next, y), self.texel(x, y + 1), self.texel(next, y + 1)]
    }

    /// Radiance at texture coordinates `uv` of [0, 1]².
    #[inline(always)]
    pub fn radiance(&self, uv: Vec2) -> Rgb {
        match self.interpolation {
            Interpolation::Nearest => {
                let x = ((uv.x * self.width as f32) as usize).min(self.width - 1);
                let y = ((uv.y * self.height as f32) as usize).min(self.height - 1);
                self.texel(x, y)
            }
            Interpolation::Bilinear => {
                let s = (uv.x - self.half_texel()).rem_euclid(1.0) * self.width as f32;
                let t = uv.y * (self.height - 1) as f32;
                let (x, y) = ((s as usize).min(self.width - 1), (t as usize).min(self.height - 2));
                let (fx, fy) = (s - x as f32, t - y as f32);
                let next = (x + 1) % self.width;
                let top = self.texel(x, y) * (1.0 - fx) + self.texel(next, y) * fx;
                let bottom = self.texel(x, y + 1) * (1.0 - fx) + self.texel(next, y + 1) * fx;
                top * (1.0 - fy) + bottom * fy
            }
        }
    }

    fn half_texel(&self) -> f32 {
        0.5 / self.width as f32
    }

    pub fn is_constant(&self) -> bool {
        self.texels.iter().all(|t| *t == self.texels[0])
    }

    /// Mean luminance over the sphere of directions: texels (nearest) or squares between four
    /// texel values (bilinear, by their average) weighted by sin θ at their centre.
    pub fn mean_luminance(&self) -> f64 {
        let (mut sum, mut weight) = (0.0, 0.0);
        match self.interpolation {
            Interpolation::Nearest => {
                for (index, texel) in self.texels.iter().enumerate() {
                    let solid_angle = self.row_sin_theta(index / self.width);
                    sum += luminance(*texel) as f64 * solid_angle;
                    weight += solid_angle;
                }
            }
            Interpolation::Bilinear => {
                let rows = self.height - 1;
                for y in 0..rows {
                    let solid_angle = ((y as f64 + 0.5) / rows as f64 * std::f64::consts::PI).sin();
                    for x in 0..self.width {
                        let average =
                            self.corners(x, y).map(|c| luminance(c) as f64).iter().sum::<f64>() / 4.0;
                        sum += average * solid_angle;
                        weight += solid_angle;
                    }
                }
            }
        }
        sum / weight
    }

    /// sin θ at the centre of a row of texels: the texel's share of solid angle, up to a constant.
    fn row_sin_theta(&self, row: usize) -> f64 {
        ((row as f64 + 0.5) / self.height as f64 * std::f64::consts::PI).sin()
    }

    /// Cells weighted by max(0, luminance − `floor`) × sin θ: per texel when nearest; per square
    /// between four texel values when bilinear, by the largest of them and the largest sin θ
    /// there, so that every direction with radiance has density.
    pub fn sampling_cells(&self, floor: f64) -> SamplingCells {
        let weight = |texel: Rgb| (luminance(texel) as f64 - floor).max(0.0);
        match self.interpolation {
            Interpolation::Nearest => SamplingCells {
                width: self.width,
                height: self.height,
                weights: (0..self.texels.len())
                    .map(|i| weight(self.texels[i]) * self.row_sin_theta(i / self.width))
                    .collect(),
                u_offset: 0.0,
            },
            Interpolation::Bilinear => {
                let (width, height) = (self.width, self.height - 1);
                let mut weights = Vec::with_capacity(width * height);
                for y in 0..height {
                    let sin_theta = max_sin_theta(y as f64 / height as f64, (y + 1) as f64 / height as f64);
                    for x in 0..width {
                        let largest = self.corners(x, y).map(weight).into_iter().fold(0.0, f64::max);
                        weights.push(largest * sin_theta);
                    }
                }
                SamplingCells { width, height, weights, u_offset: self.half_texel() }
            }
        }
    }
}

/// The largest sin θ for v = θ / π in [v0, v1].
fn max_sin_theta(v0: f64, v1: f64) -> f64 {
    (0.5f64.clamp(v0, v1) * std::f64::consts::PI).sin()
}
