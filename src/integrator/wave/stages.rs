//! The wave's stages: camera rays to shading points, and one draw of a technique at every
//! shading point with its rays traced together. A stage leaves one result per shading point
//! in `results`; what the result adds up to is the caller's (`estimate.rs`).

use pulp::Simd;

use super::Wave;
use crate::bsdf::DIFFUSE_KIND;
use crate::integrator::direct::{first_hit, shade_visible, FirstHit};
use crate::integrator::ray_counts::RayCounts;
use crate::integrator::technique::Techniques;
use crate::math::color::Rgb;
use crate::scene::Scene;

/// Which technique each shading point of a stage samples.
#[derive(Clone, Copy)]
pub enum Choice {
    Light,
    Bsdf,
    /// One-sample MIS: a light with this probability c_l, drawn per lane.
    Either {
        light_fraction: f32,
    },
}

impl Wave {
    /// Draws every lane's camera ray, traces them in packets of `WAVE_RUN`, and turns each
    /// kept lane's first hit into its value (an emitter, the environment) or a shading point:
    /// hits on plain meshes are gathered and reconstructed as vectors, the others lane by lane.
    #[inline(always)]
    pub(super) fn trace_camera_rays<S: Simd>(
        &mut self,
        simd: S,
        scene: &Scene,
        hide_emitters: bool,
        rays: &mut RayCounts,
    ) {
        let lanes = &mut self.lanes;
        lanes.samplers.next_vec2s(&mut self.pairs);
        scene.camera.rays(&lanes.film_pixels, &self.pairs, &mut self.camera_rays, &mut self.filter_weights);
        self.hits.clear();
        self.hits.resize(self.camera_rays.len(), None);
        let run = super::WAVE_RUN as usize;
        for (packet, packet_hits) in self.camera_rays.chunks(run).zip(self.hits.chunks_mut(run)) {
            scene.tracer.intersect_run(simd, packet, packet_hits);
        }
        if let Some(mix) = &mut self.recorded {
            let kept_rays = self.camera_rays.iter().zip(&lanes.kept).filter(|(_, &kept)| kept);
            mix.camera.extend(kept_rays.map(|(ray, _)| ray));
        }
        self.points.clear();
        self.triangle_hits.clear();
        self.lanes.values.clear();
        for lane in 0..self.camera_rays.len() {
            let (ray, hit, kept) = (&self.camera_rays[lane], self.hits[lane], self.lanes.kept[lane]);
            // No closure here: one would be compiled apart, for the baseline level alone.
            if !kept {
                self.lanes.values.push(Rgb::ZERO);
                continue;
            }
            if let Some(found) = hit {
                if let Some(shape) = scene.plain_mesh(&found) {
                    if self.triangle_hits.is_full() {
                        self.shade_triangle_hits(simd, scene);
                    }
                    self.triangle_hits.push(lane, shape, found);
                    self.lanes.values.push(Rgb::ZERO);
                    continue;
                }
            }
            let value = match first_hit(scene, ray, hit, hide_emitters, rays) {
                FirstHit::Done(radiance) => radiance,
                FirstHit::Shade(surface) => {
                    self.points.add_surface(scene, lane, surface);
                    Rgb::ZERO
                }
            };
            self.lanes.values.push(value);
        }
        self.shade_triangle_hits(simd, scene);
        self.points.group_by_kind(scene);
    }

    /// The gathered plain-mesh hits, reconstructed together, to values or shading points.
    #[inline(always)]
    fn shade_triangle_hits<S: Simd>(&mut self, simd: S, scene: &Scene) {
        let triangle_hits = &mut self.triangle_hits;
        triangle_hits.reconstruct(simd);
        for index in 0..triangle_hits.count() {
            let lane = triangle_hits.lanes[index] as usize;
            let ray = &self.camera_rays[lane];
            match shade_visible(scene, ray, triangle_hits.point(index), &triangle_hits.hits[index]) {
                FirstHit::Done(radiance) => self.lanes.values[lane] = radiance,
                FirstHit::Shade(surface) => self.points.add_surface(scene, lane, surface),
            }
        }
        triangle_hits.clear();
    }

    /// Draws one sample of the technique `choice` names at every shading point, material kind
    /// by material kind, traces the rays together, and leaves each point's traced sample in
    /// `results`.
    #[inline(always)]
    pub(super) fn sample_stage<S: Simd>(
        &mut self,
        simd: S,
        techniques: &Techniques,
        rays: &mut RayCounts,
        choice: Choice,
    ) {
        self.light_entries.clear();
        self.light_samples.clear();
        self.shadow_rays.clear();
        self.bsdf_entries.clear();
        self.bsdf_samples.clear();
        self.bsdf_rays.clear();
        let lanes = &mut self.lanes;
        if let Choice::Either { .. } = choice {
            lanes.samplers.next_f32s(&mut self.choices);
        }
        lanes.samplers.next_technique_values(&mut self.technique_values);
        // A BSDF stage draws its diffuse points (the first group) as vectors.
        let scalar_from = match choice {
            Choice::Bsdf => {
                let diffuse = self.points.kind_group(DIFFUSE_KIND);
                self.draw_diffuse(simd, techniques.scene, diffuse.clone());
                diffuse.end
            }
            _ => 0,
        };
        let points = &self.points;
        for &entry in &points.by_kind()[scalar_from..] {
            let lane = points.lanes()[entry as usize] as usize;
            let values = self.technique_values[lane];
            let light = match choice {
                Choice::Light => true,
                Choice::Bsdf => false,
                Choice::Either { light_fraction } => self.choices[lane] < light_fraction,
            };
            if light {
                if let Some(pending) = techniques.draw_light(points, entry as usize, values.light()) {
                    self.light_entries.push(entry);
                    self.light_samples.push(pending.sample);
                    self.shadow_rays.push(pending.shadow_ray);
                }
            } else if let Some(pending) = techniques.draw_bsdf(points, entry as usize, values.bsdf()) {
                self.bsdf_entries.push(entry);
                self.bsdf_rays.push(pending.ray);
                self.bsdf_samples.push(pending);
            }
        }
        self.aim_bsdf_rays(simd, techniques, rays);
        self.trace_shadow_rays(simd, techniques.scene, rays);
        self.results.clear();
        self.results.resize(self.points.len(), None);
        let (light_occluded, target_occluded) = self.occluded.split_at(self.light_samples.len());
        let light_samples = self.light_entries.iter().zip(&self.light_samples).zip(light_occluded);
        for ((&entry, sample), _) in light_samples.filter(|(_, &occluded)| !occluded) {
            self.results[entry as usize] = Some(*sample);
        }
        let targets = self.target_samples.iter().zip(&self.targets).zip(target_occluded);
        for ((&sample, target), _) in targets.filter(|(_, &occluded)| !occluded) {
            let entry = self.bsdf_entries[sample as usize] as usize;
            let pending = &self.bsdf_samples[sample as usize];
            self.results[entry] = Some(techniques.finish_bsdf(&self.points, entry, pending, target));
        }
    }

    /// Finds the emitter each BSDF ray would reach (in the emitters' own scene) and appends
    /// the shadow rays that decide whether they do to the light samples'.
    #[inline(always)]
    fn aim_bsdf_rays<S: Simd>(&mut self, simd: S, techniques: &Techniques, rays: &mut RayCounts) {
        let tracer = &techniques.scene.tracer;
        self.hits.clear();
        self.hits.resize(self.bsdf_rays.len(), None);
        if tracer.has_emitters() {
            rays.bsdf += self.bsdf_rays.len() as u64;
            tracer.intersect_emitters_batch(simd, &self.bsdf_rays, &mut self.hits);
            if let Some(mix) = &mut self.recorded {
                mix.bsdf.extend_from_slice(&self.bsdf_rays);
            }
        }
        self.target_samples.clear();
        self.targets.clear();
        for (sample, (pending, hit)) in self.bsdf_samples.iter().zip(&self.hits).enumerate() {
            if let Some(target) = techniques.bsdf_target(pending, *hit) {
                self.target_samples.push(sample as u32);
                self.shadow_rays.push(target.visibility);
                self.targets.push(target);
            }
        }
    }

    #[inline(always)]
    fn trace_shadow_rays<S: Simd>(&mut self, simd: S, scene: &Scene, rays: &mut RayCounts) {
        rays.shadow += self.shadow_rays.len() as u64;
        if let Some(mix) = &mut self.recorded {
            mix.shadow.extend_from_slice(&self.shadow_rays);
        }
        self.occluded.clear();
        self.occluded.resize(self.shadow_rays.len(), false);
        scene.occluded_batch(simd, &self.shadow_rays, &mut self.occluded);
    }
}
