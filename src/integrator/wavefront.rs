//! The packet path: a wave of pixel samples (a square block of a tile's pixels times a run of
//! consecutive samples of each, as `render::tiles` fills it) shaded stage by stage (camera
//! rays, shading points, light samples and their shadow rays, BSDF samples and their rays),
//! each stage's rays traced together in packets, inactive lanes left out.
//!
//! Camera rays are traced 16 lanes at a time, as coherent packets: one pixel's aligned run of
//! samples, or a row of pixels' shorter runs (`render::tiles::aligned_run`), so that a pass
//! split never changes which rays share one.
//! Every lane draws from its own pixel sample's stream in the scalar estimator's order and
//! adds its contributions in the same order, through the same functions; only a camera ray
//! that ties on a shared edge may find another triangle than the scalar path's single ray.

use glam::Vec2;

use super::adaptive_weights::PixelWeights;
use super::direct::{first_hit, FirstHit};
use super::ray_counts::RayCounts;
use super::technique::{BsdfTarget, PendingBsdf, ShadingPoint, TechniqueSample};
use super::{Integrator, Method};
use crate::math::color::Rgb;
use crate::math::ray::{Hit, Ray};
use crate::sampling::{LaneSamplers, PixelSampler, TechniqueValues};
use crate::scene::Scene;

/// The pixel samples in flight, one lane each, field by field: stages read and write the
/// fields they need, and no record of a whole lane is ever moved.
#[derive(Default)]
struct Lanes<'a> {
    samplers: LaneSamplers,
    /// The film pixel's corner, which the first 2D value jitters.
    film_pixels: Vec<Vec2>,
    /// Whether the lane is one of the pass's samples; the others fill a camera packet only.
    kept: Vec<bool>,
    /// The MIS parameters of each lane's pixel.
    weights: Vec<PixelWeights>,
    values: Vec<Rgb>,
    /// Each camera ray's shading point; `None` once the lane's value is final.
    shading: Vec<Option<ShadingPoint<'a>>>,
}

impl Lanes<'_> {
    fn clear(&mut self) {
        self.samplers.clear();
        self.film_pixels.clear();
        self.kept.clear();
        self.weights.clear();
        self.values.clear();
        self.shading.clear();
    }
}

/// The most consecutive samples of one pixel a wave holds: one coherent camera packet, Embree's
/// widest, whose rays start from one pixel and share the BVH nodes they visit (renders of 1 M
/// and 10 M triangles take 0.94 and 0.82 of the time of one sample per pixel per wave).
pub const WAVE_RUN: u32 = 16;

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
pub struct Wave<'a> {
    lanes: Lanes<'a>,
    /// Every lane's camera ray, traced 16 at a time as coherent packets.
    camera_rays: Vec<Ray>,
    /// Each lane's pixel-filter weight; empty for a box filter, whose weights are all one.
    filter_weights: Vec<f32>,
    /// The values each lane drew in this stage, lane by lane.
    pairs: Vec<Vec2>,
    choices: Vec<f32>,
    technique_values: Vec<TechniqueValues>,
    rays: Vec<Ray>,
    hits: Vec<Option<Hit>>,
    occluded: Vec<bool>,
    /// The lane of each traced ray, and what its sample is worth.
    light_lanes: Vec<usize>,
    light_samples: Vec<TechniqueSample>,
    bsdf_lanes: Vec<usize>,
    bsdf_samples: Vec<PendingBsdf>,
    bsdf_rays: Vec<Ray>,
    /// The BSDF samples (indices into `bsdf_samples`) whose shadow ray follows the light
    /// samples' in `rays`, and what each would reach.
    target_samples: Vec<usize>,
    targets: Vec<BsdfTarget>,
    recorded: Option<RayMix>,
}

/// Which technique each shading lane of a stage samples.
#[derive(Clone, Copy)]
enum Choice {
    Light,
    Bsdf,
    /// One-sample MIS: a light with this probability c_l, drawn per lane.
    Either {
        light_fraction: f32,
    },
}

impl<'a> Wave<'a> {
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
        let lanes = &mut self.lanes;
        lanes.samplers.push(sampler);
        lanes.film_pixels.push(film_pixel);
        lanes.weights.push(weights);
        lanes.kept.push(kept);
    }

    /// Each lane's radiance, in the order the lanes were pushed (zero where it fills a packet).
    pub fn values(&self) -> &[Rgb] {
        &self.lanes.values
    }

    /// Whether each lane is one of the pass's samples.
    pub fn kept(&self) -> &[bool] {
        &self.lanes.kept
    }

    #[inline(always)]
    fn trace_camera_rays(&mut self, scene: &'a Scene, integrator: &'a Integrator, rays: &mut RayCounts) {
        let lanes = &mut self.lanes;
        lanes.samplers.next_vec2s(&mut self.pairs);
        scene.camera.rays(&lanes.film_pixels, &self.pairs, &mut self.camera_rays, &mut self.filter_weights);
        self.hits.clear();
        self.hits.resize(self.camera_rays.len(), None);
        let packets = self.camera_rays.chunks(WAVE_RUN as usize).zip(self.hits.chunks_mut(WAVE_RUN as usize));
        for (packet, packet_hits) in packets {
            scene.tracer.intersect_run(packet, packet_hits);
        }
        let kept_rays = self.camera_rays.iter().zip(&lanes.kept).filter(|(_, &kept)| kept);
        if let Some(mix) = &mut self.recorded {
            mix.camera.extend(kept_rays.clone().map(|(ray, _)| ray));
        }
        let keeps_dark = integrator.estimator.heuristic.is_adaptive();
        let hide_emitters = integrator.settings.hide_emitters;
        for ((ray, hit), &kept) in self.camera_rays.iter().zip(&self.hits).zip(&lanes.kept) {
            let first = match kept {
                true => first_hit(scene, &integrator.lights, ray, *hit, keeps_dark, hide_emitters, rays),
                false => FirstHit::Done(Rgb::ZERO),
            };
            let (value, shading) = match first {
                FirstHit::Done(radiance) => (radiance, None),
                FirstHit::Shade(shading) => (Rgb::ZERO, Some(shading)),
            };
            lanes.values.push(value);
            lanes.shading.push(shading);
        }
    }

    /// Draws one light sample (or one BSDF sample, or either, as `choice` says) in every shading
    /// lane, traces the rays together and hands each lane's traced sample to `add`.
    #[inline(always)]
    fn sample_stage(
        &mut self,
        scene: &Scene,
        rays: &mut RayCounts,
        choice: Choice,
        add: impl Fn(&mut Rgb, &PixelWeights, &TechniqueSample),
    ) {
        self.light_lanes.clear();
        self.light_samples.clear();
        self.rays.clear();
        self.bsdf_lanes.clear();
        self.bsdf_samples.clear();
        self.bsdf_rays.clear();
        let lanes = &mut self.lanes;
        if let Choice::Either { .. } = choice {
            lanes.samplers.next_f32s(&mut self.choices);
        }
        lanes.samplers.next_technique_values(&mut self.technique_values);
        for (index, (shading, &values)) in lanes.shading.iter().zip(&self.technique_values).enumerate() {
            let Some(shading) = shading else { continue };
            let light = match choice {
                Choice::Light => true,
                Choice::Bsdf => false,
                Choice::Either { light_fraction } => self.choices[index] < light_fraction,
            };
            if light {
                if let Some(pending) = shading.draw_light(values.light()) {
                    self.light_lanes.push(index);
                    self.light_samples.push(pending.sample);
                    self.rays.push(pending.shadow_ray);
                }
            } else if let Some(pending) = shading.draw_bsdf(values.bsdf()) {
                self.bsdf_lanes.push(index);
                self.bsdf_rays.push(pending.ray);
                self.bsdf_samples.push(pending);
            }
        }
        self.aim_bsdf_rays(scene, rays);
        rays.shadow += self.rays.len() as u64;
        if let Some(mix) = &mut self.recorded {
            mix.shadow.extend_from_slice(&self.rays);
        }
        self.occluded.clear();
        self.occluded.resize(self.rays.len(), false);
        scene.occluded_batch(&self.rays, &mut self.occluded);
        let (light_occluded, target_occluded) = self.occluded.split_at(self.light_samples.len());
        let lanes = &mut self.lanes;
        for ((&index, sample), &occluded) in
            self.light_lanes.iter().zip(&self.light_samples).zip(light_occluded)
        {
            if !occluded {
                add(&mut lanes.values[index], &lanes.weights[index], sample);
            }
        }
        for ((&sample, target), &occluded) in
            self.target_samples.iter().zip(&self.targets).zip(target_occluded)
        {
            let index = self.bsdf_lanes[sample];
            if let (false, Some(shading)) = (occluded, &lanes.shading[index]) {
                let finished = shading.finish_bsdf(&self.bsdf_samples[sample], target);
                add(&mut lanes.values[index], &lanes.weights[index], &finished);
            }
        }
    }

    /// Finds the emitter each BSDF ray would reach (in the emitters' own scene) and appends
    /// the shadow rays that decide whether they do to the light samples' in `rays`.
    #[inline(always)]
    fn aim_bsdf_rays(&mut self, scene: &Scene, rays: &mut RayCounts) {
        self.hits.clear();
        self.hits.resize(self.bsdf_rays.len(), None);
        if scene.tracer.has_emitters() {
            rays.bsdf += self.bsdf_rays.len() as u64;
            scene.tracer.intersect_emitters_batch(&self.bsdf_rays, &mut self.hits);
            if let Some(mix) = &mut self.recorded {
                mix.bsdf.extend_from_slice(&self.bsdf_rays);
            }
        }
        self.target_samples.clear();
        self.targets.clear();
        for (sample, (pending, hit)) in self.bsdf_samples.iter().zip(&self.hits).enumerate() {
            let shading = self.lanes.shading[self.bsdf_lanes[sample]].as_ref();
            if let Some(target) = shading.and_then(|shading| shading.bsdf_target(pending, *hit)) {
                self.target_samples.push(sample);
                self.rays.push(target.visibility);
                self.targets.push(target);
            }
        }
    }
}

impl Integrator {
    /// The radiance of every lane of `wave`, as `radiance` gives it for each camera ray alone.
    #[inline(always)]
    pub fn radiance_wave<'a>(&'a self, scene: &'a Scene, wave: &mut Wave<'a>, rays: &mut RayCounts) {
        rays.camera += wave.lanes.kept.iter().filter(|&&kept| kept).count() as u64;
        wave.trace_camera_rays(scene, self, rays);
        let estimator = &self.estimator;
        match estimator.method {
            Method::OneSample => {
                // 2 and 3 at once: each draw picks its technique with c_l = n_l / (n_l + n_b).
                let light_fraction = estimator.light_fraction();
                for _ in 0..estimator.one_sample_count() {
                    let choice = Choice::Either { light_fraction };
                    wave.sample_stage(scene, rays, choice, |value, _, s| {
                        *value += estimator.one_sample_weighted(s)
                    });
                }
                let count = estimator.one_sample_count().max(1) as f32;
                let lanes = &mut wave.lanes;
                for (value, _) in lanes.values.iter_mut().zip(&lanes.shading).filter(|(_, s)| s.is_some()) {
                    *value /= count;
                }
            }
            Method::Bsdf | Method::Light | Method::Mis => {
                // 2. Light sampling.
                for _ in 0..estimator.counts.light {
                    wave.sample_stage(scene, rays, Choice::Light, |value, pixel, s| {
                        *value += estimator.weighted_light(s, pixel)
                    });
                }
                // 3. BSDF sampling.
                for _ in 0..estimator.bsdf_draws(scene) {
                    wave.sample_stage(scene, rays, Choice::Bsdf, |value, pixel, s| {
                        *value += estimator.weighted_bsdf(s, pixel)
                    });
                }
            }
        }
        // A sample drawn from the pixel filter counts f / p of its value.
        for (value, &weight) in wave.lanes.values.iter_mut().zip(&wave.filter_weights) {
            *value *= weight;
        }
    }
}
