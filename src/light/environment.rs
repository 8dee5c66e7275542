//! An environment emitter: a lat-long map (or a constant) of radiance arriving from infinitely
//! far away, possibly turned, importance-sampled by a piecewise-constant distribution of
//! luminance × sin θ over the map's cells.
//!
//! Direction d ↔ (u, v): u = frac(atan2(d.x, −d.z) / 2π), v = acos(d.y) / π; row 0 is +y.

use glam::{Mat3, Vec2, Vec3};
use std::f32::consts::{PI, TAU};

use super::environment_map::EnvironmentMap;
use super::light_sample::LightSample;
use crate::math::color::Rgb;
use crate::sampling::Distribution2D;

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
    /// Over the map's sampling cells, whose column 0 starts at u = `u_offset`.
    Map { cells: Distribution2D, u_offset: f32 },
}

impl EnvironmentSampling {
    /// Cells weighted by max(0, luminance − `floor`) × sin θ; uniform for constant maps.
    fn new(map: &EnvironmentMap, floor: f64) -> Self {
        if map.is_constant() {
            return EnvironmentSampling::Uniform;
        }
        let cells = map.sampling_cells(floor);
        Distribution2D::new(cells.width, cells.height, &cells.weights).map_or(
            EnvironmentSampling::Uniform,
            |d| EnvironmentSampling::Map { cells: d, u_offset: cells.u_offset },
        )
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentLight {
    map: EnvironmentMap,
    scale: f32,
    /// Map directions to world directions; `None` when they are the same.
    rotation: Option<Mat3>,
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
        EnvironmentLight { map, scale, rotation: None, plain, compensated, scene_radius }
    }

    /// The light with its map turned by `rotation` (map directions to world directions).
    pub fn rotated(self, rotation: Mat3) -> Self {
        EnvironmentLight { rotation: Some(rotation), ..self }
    }

    fn sampling(&self, compensated: bool) -> &EnvironmentSampling {
        if compensated {
            &self.compensated
        } else {
            &self.plain
        }
    }

    fn to_map(&self, direction: Vec3) -> Vec3 {
        self.rotation.map_or(direction, |r| (r.transpose() * direction).normalize())
    }

    /// Radiance arriving along −`direction`, i.e. seen looking along `direction`.
    #[inline(always)]
    pub fn radiance(&self, direction: Vec3) -> Rgb {
        self.scale * self.map.radiance(direction_to_uv(self.to_map(direction)))
    }

    #[inline(always)]
    pub fn sample(&self, u: Vec2, compensated: bool) -> Option<LightSample> {
        let in_map = match self.sampling(compensated) {
            EnvironmentSampling::Uniform => {
                let z = 1.0 - 2.0 * u.y;
                let radius = (1.0 - z * z).max(0.0).sqrt();
                let phi = TAU * u.x;
                Vec3::new(radius * phi.cos(), z, radius * phi.sin())
            }
            EnvironmentSampling::Map { cells, u_offset } => {
                let point = cells.sample(u).point;
                uv_to_direction(Vec2::new((point.x + u_offset).rem_euclid(1.0), point.y))
            }
        };
        let direction = self.rotation.map_or(in_map, |r| (r * in_map).normalize());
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
    #[inline(always)]
    pub fn pdf_solid_angle(&self, direction: Vec3, compensated: bool) -> f32 {
        match self.sampling(compensated) {
            EnvironmentSampling::Uniform => 1.0 / (4.0 * PI),
            EnvironmentSampling::Map { cells, u_offset } => {
                let in_map = self.to_map(direction);
                let uv = direction_to_uv(in_map);
                let sin_theta = (1.0 - in_map.y * in_map.y).max(0.0).sqrt();
                if sin_theta <= 0.0 {
                    return 0.0;
                }
                let cell_u = (uv.x - u_offset).rem_euclid(1.0).min(1.0 - f32::EPSILON / 2.0);
                cells.pdf(Vec2::new(cell_u, uv.y)) / (2.0 * PI * PI * sin_theta)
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
