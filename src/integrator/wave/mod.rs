//! The wave: the pixel samples in flight, shaded stage by stage (camera rays, shading points,
//! light samples and their shadow rays, BSDF samples and their rays), each stage's rays traced
//! together in packets, lanes that are done left out. Its home holds the whole hot loop:
//! filling and adding lanes in the order `lane_order.rs` states, the lane arrays, the stages,
//! and the MIS flow that the render and the pilot share (`estimate.rs`).
//!
//! Every lane draws from its own pixel sample's stream in one fixed order (camera, then each
//! stage's draw) and adds its contributions in stage order, so a lane's value does not depend
//! on the other lanes; only a camera ray that ties on a shared edge may find another triangle
//! in a packet than alone.

mod diffuse_draws;
mod estimate;
mod lane_order;
mod lanes;
mod sample_start;
mod stages;

pub use lane_order::{aligned_run, block_side, run_length, PixelBlock, WAVE_LANES, WAVE_RUN};
pub use sample_start::film_sample_start;

use glam::Vec2;

use super::adaptive_weights::PixelWeights;
use super::shading_points::ShadingPoints;
use super::technique::{BsdfTarget, PendingBsdf, TechniqueSample};
use crate::math::color::Rgb;
use crate::math::ray::{Hit, Ray};
use crate::sampling::{PixelSampler, TechniqueValues};
use crate::scene::TriangleHits;
use diffuse_draws::DiffuseDraws;
use lanes::Lanes;

/// The rays of each kind a render traced, kept when asked for (`bench-rays --scene`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RayMix {
    pub camera: Vec<Ray>,
    pub shadow: Vec<Ray>,
    pub bsdf: Vec<Ray>,
}

/// A wave of pixel samples and the buffers its stages trace from, kept by each render thread
/// from tile to tile so that the stages allocate nothing once warm.
#[derive(Default)]
pub struct Wave {
    lanes: Lanes,
    /// The shading points of the lanes that are not done yet.
    points: Box<ShadingPoints>,
    /// The camera hits on plain meshes, gathered to be reconstructed together.
    triangle_hits: Box<TriangleHits>,
    /// A BSDF stage's diffuse draws, gathered to be drawn together.
    diffuse_draws: Box<DiffuseDraws>,
    /// Every lane's camera ray, traced 16 at a time as coherent packets.
    camera_rays: Vec<Ray>,
    /// Each lane's pixel-filter weight; empty for a box filter, whose weights are all one.
    filter_weights: Vec<f32>,
    /// The values each lane drew in this stage, lane by lane.
    pairs: Vec<Vec2>,
    choices: Vec<f32>,
    technique_values: Vec<TechniqueValues>,
    /// This stage's shadow rays: the light samples', then the BSDF samples' that found a target.
    shadow_rays: Vec<Ray>,
    hits: Vec<Option<Hit>>,
    occluded: Vec<bool>,
    /// The shading point of each traced light sample, and what the sample is worth.
    light_entries: Vec<u32>,
    light_samples: Vec<TechniqueSample>,
    bsdf_entries: Vec<u32>,
    bsdf_samples: Vec<PendingBsdf>,
    bsdf_rays: Vec<Ray>,
    /// The BSDF samples (indices into `bsdf_samples`) whose shadow ray follows the light
    /// samples' in `shadow_rays`, and what each would reach.
    target_samples: Vec<u32>,
    targets: Vec<BsdfTarget>,
    /// What this stage's draw gives each shading point: `None` where it failed, was blocked
    /// or reached no emitter.
    results: Vec<Option<TechniqueSample>>,
    recorded: Option<RayMix>,
}

impl Wave {
    pub fn new() -> Self {
        Wave::default()
    }

    /// A wave that keeps a copy of every ray it traces.
    pub fn recording() -> Self {
        Wave { recorded: Some(RayMix::default()), ..Wave::default() }
    }

    /// The rays traced so far, if the wave records them.
    pub fn recorded(&self) -> Option<&RayMix> {
        self.recorded.as_ref()
    }

    pub fn clear(&mut self) {
        self.lanes.clear();
    }

    /// Adds a pixel sample to the wave: its film pixel's corner, its stream (nothing drawn
    /// yet), its pixel's MIS parameters, and whether it is the pass's or fills a packet only.
    #[inline(always)]
    pub fn push(&mut self, film_pixel: Vec2, sampler: PixelSampler, weights: PixelWeights, kept: bool) {
        self.lanes.push(film_pixel, sampler, weights, kept);
    }

    /// Each lane's radiance, in the order the lanes were pushed (zero where it fills a packet).
    pub fn values(&self) -> &[Rgb] {
        &self.lanes.values
    }
}
