//! An environment emitter: a lat-long map (or a constant) of radiance arriving from infinitely
//! far away, importance-sampled by a piecewise-constant distribution of luminance × sin θ.
//!
//! Direction d ↔ (u, v): u = frac(atan2(d.x, −d.z) / 2π), v = acos(d.y) / π; row 0 is +y.

use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

use super::light_sample::LightSample;
use crate::math::color::{luminance, Rgb};
use crate::sampling::Distribution2D;

/// Radiance per texel, row-major, row 0 at the zenith; piecewise constant over each texel.
/// A map that cannot light a scene, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct MapError(pub String);

#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentMap {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<Rgb>,
}

impl EnvironmentMap {
    pub fn constant(radiance: Rgb) -> Self {
        EnvironmentMap { width: 1, height: 1, texels: vec![radiance] }
    }

    /// Checks a map read from a file: it must have texels, all finite; negative components
    /// (left by some filtering tools) are clamped to 0.
    pub fn from_texels(width: usize, height: usize, texels: Vec<Rgb>) -> Result<Self, MapError> {
        if width == 0 || height == 0 || texels.len() != width * height {
            return Err(MapError(format!("the map has no texels ({width} x {height})")));
        }
        if let Some(index) = texels.iter().position(|t| !t.is_finite()) {
            let (x, y) = (index % width, index / width);
            return Err(MapError(format!("texel ({x}, {y}) is {}, not a finite radiance", texels[index])));
        }
        let texels = texels.into_iter().map(|t| t.max(Rgb::ZERO)).collect();
        Ok(EnvironmentMap { width, height, texels })
    }

    fn texel(&self, uv: Vec2) -> Rgb {
        let x = ((uv.x * self.width as f32) as usize).min(self.width - 1);
        let y = ((uv.y * self.height as f32) as usize).min(self.height - 1);
        self.texels[y * self.width + x]
    }

    fn is_constant(&self) -> bool {
        self.texels.iter().all(|t| *t == self.texels[0])
    }

    /// Mean luminance over the sphere of directions (texels weighted by their solid angle).
    fn mean_luminance(&self) -> f64 {
        let (mut sum, mut weight) = (0.0, 0.0);
        for (index, texel) in self.texels.iter().enumerate() {
            let solid_angle = self.row_sin_theta(index / self.width);
            sum += luminance(*texel) as f64 * solid_angle;
            weight += solid_angle;
        }
        sum / weight
    }

    /// sin θ at the centre of a row: the texel's share of solid angle, up to a constant.
    fn row_sin_theta(&self, row: usize) -> f64 {
        ((row as f64 + 0.5) / self.height as f64 * std::f64::consts::PI).sin()
    }
}

pub fn direction_to_uv(direction: Vec3) -> Vec2 {
    let u = (direction.x.atan2(-direction.z) / TAU).rem_euclid(1.0);
    let v = direction.y.clamp(-1.0, 1.0).acos() / PI;
    Vec2::new(u.min(1.0 - f32::EPSILON / 2.0), v)
}

pub fn uv_to_direction(uv: Vec2) -> Vec3 {
    let (sin_phi, cos_phi) = (TAU * uv.x).sin_cos();
    let (sin_theta, cos_theta) = (PI * uv.y).sin_cos();
    Vec3::new(sin_theta * sin_phi, cos_theta, -sin_theta * cos_phi)
}

/// How directions toward the environment are drawn.
#[derive(Debug, Clone, PartialEq)]
enum EnvironmentSampling {
    /// Uniform over the sphere: for constant maps, and when compensation leaves nothing.
    Uniform,
    Map(Distribution2D),
}

impl EnvironmentSampling {
    /// Texels weighted by max(0, luminance − `floor`) × sin θ; uniform for constant maps.
    fn new(map: &EnvironmentMap, floor: f64) -> Self {
        if map.is_constant() {
            return EnvironmentSampling::Uniform;
        }
        let weights: Vec<f64> = map
            .texels
            .iter()
            .enumerate()
            .map(|(i, t)| (luminance(*t) as f64 - floor).max(0.0) * map.row_sin_theta(i / map.width))
            .collect();
        Distribution2D::new(map.width, map.height, &weights)
            .map_or(EnvironmentSampling::Uniform, EnvironmentSampling::Map)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentLight {
    map: EnvironmentMap,
    scale: f32,
    /// ∝ luminance × sin θ.
    plain: EnvironmentSampling,
    /// ∝ max(0, luminance − mean) × sin θ (Karlík et al. 2019), unbiased only together with
    /// BSDF sampling, since it never draws the map's dimmer parts.
    compensated: EnvironmentSampling,
    /// Radius of the scene's bounding sphere, for the emitted power.
    scene_radius: f32,
}

impl EnvironmentLight {
    pub fn new(map: EnvironmentMap, scale: f32, scene_radius: f32) -> Self {
        let plain = EnvironmentSampling::new(&map, 0.0);
        let compensated = EnvironmentSampling::new(&map, map.mean_luminance());
        EnvironmentLight { map, scale, plain, compensated, scene_radius }
    }

    fn sampling(&self, compensated: bool) -> &EnvironmentSampling {
        if compensated {
            &self.compensated
        } else {
            &self.plain
        }
    }

    /// Radiance arriving along −`direction`, i.e. seen looking along `direction`.
    pub fn radiance(&self, direction: Vec3) -> Rgb {
        self.scale * self.map.texel(direction_to_uv(direction))
    }

    pub fn sample(&self, u: Vec2, compensated: bool) -> Option<LightSample> {
        let direction = match self.sampling(compensated) {
            EnvironmentSampling::Uniform => {
                let z = 1.0 - 2.0 * u.y;
                let radius = (1.0 - z * z).max(0.0).sqrt();
                let phi = TAU * u.x;
                Vec3::new(radius * phi.cos(), z, radius * phi.sin())
            }
            EnvironmentSampling::Map(distribution) => uv_to_direction(distribution.sample(u).point),
        };
        let pdf_solid_angle = self.pdf_solid_angle(direction, compensated);
        (pdf_solid_angle > 0.0).then(|| LightSample {
            direction,
            distance: f32::INFINITY,
            radiance: self.radiance(direction),
            pdf_solid_angle,
            is_delta: false,
            point_error: 0.0,
        })
    }

    /// Density per steradian: the planar density over (u, v) divided by 2π² sin θ.
    pub fn pdf_solid_angle(&self, direction: Vec3, compensated: bool) -> f32 {
        match self.sampling(compensated) {
            EnvironmentSampling::Uniform => 1.0 / (4.0 * PI),
            EnvironmentSampling::Map(distribution) => {
                let uv = direction_to_uv(direction);
                let sin_theta = (1.0 - direction.y * direction.y).max(0.0).sqrt();
                if sin_theta <= 0.0 {
                    return 0.0;
                }
                distribution.pdf(uv) / (2.0 * PI * PI * sin_theta)
            }
        }
    }

    /// Power through the scene's bounding disc: π r² · ∫ L dω = 4π² r² · mean luminance.
    pub fn power(&self) -> f32 {
        let mean = self.scale as f64 * self.map.mean_luminance();
        (4.0 * std::f64::consts::PI.powi(2) * (self.scene_radius as f64).powi(2) * mean) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_and_texel_coordinates_round_trip() {
        assert!((uv_to_direction(Vec2::new(0.3, 0.0)) - Vec3::Y).length() < 1e-6, "row 0 is the zenith");
        assert!((uv_to_direction(Vec2::new(0.0, 0.5)) - -Vec3::Z).length() < 1e-6, "u = 0 looks down −z");
        assert!((uv_to_direction(Vec2::new(0.25, 0.5)) - Vec3::X).length() < 1e-6);
        for uv in [Vec2::new(0.1, 0.2), Vec2::new(0.6, 0.7), Vec2::new(0.95, 0.45)] {
            assert!((direction_to_uv(uv_to_direction(uv)) - uv).length() < 1e-5, "{uv}");
        }
    }
}
