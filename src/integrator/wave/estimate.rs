//! The MIS flow over a wave, written once: the camera stage, then n_l light stages and n_b
//! BSDF stages (or n_l + n_b one-sample stages). The render weights each stage's results into
//! its lanes' values; the pilot adds them to its lanes' statistics.

use pulp::Simd;

use super::stages::Choice;
use super::Wave;
use crate::integrator::adaptive_weights::PilotStatistics;
use crate::integrator::direct::Estimator;
use crate::integrator::ray_counts::RayCounts;
use crate::integrator::technique::{Technique, Techniques};
use crate::integrator::{Integrator, Method, SampleCounts};
use crate::scene::Scene;

/// What the flow does with each stage's results.
enum Taking<'s> {
    /// Weighted into each lane's value, as the estimator weights that technique's samples.
    Radiance,
    /// Into each lane's pilot statistics.
    Pilot(&'s mut [PilotStatistics]),
}

impl Integrator {
    /// The radiance of every lane of `wave`, its vector stages in `simd`'s instruction set.
    #[inline(always)]
    pub fn radiance_wave<S: Simd>(&self, simd: S, scene: &Scene, wave: &mut Wave, rays: &mut RayCounts) {
        rays.camera += wave.lanes.kept.iter().filter(|&&kept| kept).count() as u64;
        wave.trace_camera_rays(simd, scene, self.settings.hide_emitters, rays);
        let estimator = &self.estimator;
        let techniques = self.techniques(scene, estimator.heuristic.is_adaptive());
        match estimator.method {
            Method::OneSample => {
                // 2 and 3 at once: each draw picks its technique with c_l = n_l / (n_l + n_b).
                let choice = Choice::Either { light_fraction: estimator.light_fraction() };
                for _ in 0..estimator.one_sample_count() {
                    wave.sample_stage(simd, &techniques, rays, choice);
                    wave.add_results(estimator, None);
                }
                let count = estimator.one_sample_count().max(1) as f32;
                for &lane in wave.points.lanes() {
                    wave.lanes.values[lane as usize] /= count;
                }
            }
            Method::Bsdf | Method::Light | Method::Mis => {
                let bsdf_draws = estimator.bsdf_draws(scene);
                self.mis_stages(simd, wave, &techniques, rays, bsdf_draws, Taking::Radiance);
            }
        }
        // A sample drawn from the pixel filter counts f / p of its value.
        for (value, &weight) in wave.lanes.values.iter_mut().zip(&wave.filter_weights) {
            *value *= weight;
        }
    }

    /// Every pilot sample of `wave` (whose lanes are all kept), into `statistics` lane by lane.
    #[inline(always)]
    pub fn pilot_wave<S: Simd>(
        &self,
        simd: S,
        scene: &Scene,
        wave: &mut Wave,
        rays: &mut RayCounts,
        statistics: &mut Vec<PilotStatistics>,
    ) {
        rays.camera += wave.lanes.len() as u64;
        wave.trace_camera_rays(simd, scene, self.settings.hide_emitters, rays);
        statistics.clear();
        statistics.resize(wave.lanes.len(), PilotStatistics::default());
        for &lane in wave.points.lanes() {
            statistics[lane as usize].add_shading_point();
        }
        let techniques = self.techniques(scene, true);
        let bsdf_draws = self.estimator.counts.bsdf;
        self.mis_stages(simd, wave, &techniques, rays, bsdf_draws, Taking::Pilot(statistics));
    }

    #[inline(always)]
    fn techniques<'a>(&'a self, scene: &'a Scene, keeps_dark: bool) -> Techniques<'a> {
        Techniques { scene, lights: &self.lights, keeps_dark }
    }

    /// The light stages (n_l), then the BSDF stages (`bsdf_draws`), each stage's results
    /// taken as `taking` says.
    #[inline(always)]
    fn mis_stages<S: Simd>(
        &self,
        simd: S,
        wave: &mut Wave,
        techniques: &Techniques,
        rays: &mut RayCounts,
        bsdf_draws: u32,
        mut taking: Taking,
    ) {
        let stages = (0..self.estimator.counts.light).map(|_| Technique::Light);
        for technique in stages.chain((0..bsdf_draws).map(|_| Technique::Bsdf)) {
            let choice = match technique {
                Technique::Light => Choice::Light,
                Technique::Bsdf => Choice::Bsdf,
            };
            wave.sample_stage(simd, techniques, rays, choice);
            match &mut taking {
                Taking::Radiance => wave.add_results(&self.estimator, Some(technique)),
                Taking::Pilot(statistics) => {
                    wave.add_statistics(statistics, technique, self.estimator.counts)
                }
            }
        }
    }
}

impl Wave {
    /// Adds each shading point's result of this stage to its lane: weighted as a sample of
    /// `technique` in multi-sample MIS, or as a one-sample draw (`None`).
    #[inline(always)]
    fn add_results(&mut self, estimator: &Estimator, technique: Option<Technique>) {
        let lanes = &mut self.lanes;
        for (&lane, result) in self.points.lanes().iter().zip(&self.results) {
            let (Some(sample), lane) = (result, lane as usize) else { continue };
            lanes.values[lane] += match technique {
                Some(Technique::Light) => estimator.weighted_light(sample, &lanes.weights[lane]),
                Some(Technique::Bsdf) => estimator.weighted_bsdf(sample, &lanes.weights[lane]),
                None => estimator.one_sample_weighted(sample),
            };
        }
    }

    /// Adds each shading point's result of this stage, a sample of `technique`, to its lane's
    /// pilot statistics.
    #[inline(always)]
    fn add_statistics(&self, statistics: &mut [PilotStatistics], technique: Technique, counts: SampleCounts) {
        for (&lane, result) in self.points.lanes().iter().zip(&self.results) {
            statistics[lane as usize].add(technique, result.as_ref(), counts);
        }
    }
}
