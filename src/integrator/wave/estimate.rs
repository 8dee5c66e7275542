//! The MIS flow over a wave, written once: the camera stage, then n_l light stages and n_b
//! BSDF stages (or n_l + n_b one-sample stages). The render weights each stage's results into
//! its lanes' values; the pilot adds them to its lanes' statistics.

use super::stages::Choice;
use super::Wave;
use crate::integrator::adaptive_weights::{PilotStatistics, PixelWeights};
use crate::integrator::ray_counts::RayCounts;
use crate::integrator::technique::{Technique, TechniqueSample, Techniques};
use crate::integrator::{Integrator, Method};
use crate::math::color::Rgb;
use crate::scene::Scene;

impl Integrator {
    /// The radiance of every lane of `wave`.
    #[inline(always)]
    pub fn radiance_wave(&self, scene: &Scene, wave: &mut Wave, rays: &mut RayCounts) {
        rays.camera += wave.lanes.kept.iter().filter(|&&kept| kept).count() as u64;
        wave.trace_camera_rays(scene, self.settings.hide_emitters, rays);
        let estimator = &self.estimator;
        let techniques = self.techniques(scene, estimator.heuristic.is_adaptive());
        match estimator.method {
            Method::OneSample => {
                // 2 and 3 at once: each draw picks its technique with c_l = n_l / (n_l + n_b).
                let choice = Choice::Either { light_fraction: estimator.light_fraction() };
                for _ in 0..estimator.one_sample_count() {
                    wave.sample_stage(&techniques, rays, choice);
                    wave.add_results(|s, _| estimator.one_sample_weighted(s));
                }
                let count = estimator.one_sample_count().max(1) as f32;
                for &lane in &wave.points.lanes {
                    wave.lanes.values[lane as usize] /= count;
                }
            }
            Method::Bsdf | Method::Light | Method::Mis => {
                let bsdf_draws = estimator.bsdf_draws(scene);
                self.mis_stages(wave, &techniques, rays, bsdf_draws, |wave, technique| match technique {
                    Technique::Light => wave.add_results(|s, pixel| estimator.weighted_light(s, pixel)),
                    Technique::Bsdf => wave.add_results(|s, pixel| estimator.weighted_bsdf(s, pixel)),
                });
            }
        }
        // A sample drawn from the pixel filter counts f / p of its value.
        for (value, &weight) in wave.lanes.values.iter_mut().zip(&wave.filter_weights) {
            *value *= weight;
        }
    }

    /// Every pilot sample of `wave` (whose lanes are all kept), into `statistics` lane by lane.
    #[inline(always)]
    pub fn pilot_wave(
        &self,
        scene: &Scene,
        wave: &mut Wave,
        rays: &mut RayCounts,
        statistics: &mut Vec<PilotStatistics>,
    ) {
        rays.camera += wave.lanes.len() as u64;
        wave.trace_camera_rays(scene, self.settings.hide_emitters, rays);
        statistics.clear();
        statistics.resize(wave.lanes.len(), PilotStatistics::default());
        for &lane in &wave.points.lanes {
            statistics[lane as usize].add_shading_point();
        }
        let counts = self.estimator.counts;
        let techniques = self.techniques(scene, true);
        self.mis_stages(wave, &techniques, rays, counts.bsdf, |wave, technique| {
            for (&lane, result) in wave.points.lanes.iter().zip(&wave.results) {
                statistics[lane as usize].add(technique, result.as_ref(), counts);
            }
        });
    }

    fn techniques<'a>(&'a self, scene: &'a Scene, keeps_dark: bool) -> Techniques<'a> {
        Techniques { scene, lights: &self.lights, keeps_dark }
    }

    /// 2. n_l light stages, then 3. `bsdf_draws` BSDF stages, each handed to `take`.
    #[inline(always)]
    fn mis_stages(
        &self,
        wave: &mut Wave,
        techniques: &Techniques,
        rays: &mut RayCounts,
        bsdf_draws: u32,
        mut take: impl FnMut(&mut Wave, Technique),
    ) {
        for _ in 0..self.estimator.counts.light {
            wave.sample_stage(techniques, rays, Choice::Light);
            take(wave, Technique::Light);
        }
        for _ in 0..bsdf_draws {
            wave.sample_stage(techniques, rays, Choice::Bsdf);
            take(wave, Technique::Bsdf);
        }
    }
}

impl Wave {
    /// Adds each shading point's result of this stage, as `weighted` values it, to its lane.
    #[inline(always)]
    fn add_results(&mut self, weighted: impl Fn(&TechniqueSample, &PixelWeights) -> Rgb) {
        let lanes = &mut self.lanes;
        for (&lane, result) in self.points.lanes.iter().zip(&self.results) {
            if let Some(sample) = result {
                let lane = lane as usize;
                lanes.values[lane] += weighted(sample, &lanes.weights[lane]);
            }
        }
    }
}
