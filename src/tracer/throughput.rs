//! The tracer's Embree scenes measured as they are: single rays, packets of 8 and 16 with and
//! without the coherent flag, and (on Embree 3) streams, for the ray-query yardstick (`veach
//! bench-rays`). It measures Embree alone: the sphere lights and the few emissive triangles
//! that the tracer intersects itself are not in these scenes.

use super::scene_tracer::{EmitterMeshes, Tracer};
use crate::embree::Coherence;
use crate::math::ray::Ray;

/// Which of the tracer's scenes a measurement traces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Scene,
    /// The emissive meshes' own Embree scene, as BSDF rays see it (the whole scene when
    /// there is none: see `Tracer::emitters_in_embree`).
    Emitters,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QueryForm {
    Single,
    Packet8,
    Packet16,
    /// Packets traced with Embree's coherent flag, which suits camera rays.
    Coherent8,
    Coherent16,
    /// Embree 3's stream API: the rays of a chunk handed over at once, as single rays.
    Stream,
}

impl QueryForm {
    const ALL: [QueryForm; 6] = [
        QueryForm::Single,
        QueryForm::Packet8,
        QueryForm::Packet16,
        QueryForm::Coherent8,
        QueryForm::Coherent16,
        QueryForm::Stream,
    ];

    /// The forms this Embree has: Embree 4 dropped the stream API.
    pub fn available() -> impl Iterator<Item = QueryForm> {
        let has_streams = crate::embree::EMBREE_MAJOR == "3";
        Self::ALL.into_iter().filter(move |&form| form != QueryForm::Stream || has_streams)
    }

    fn coherence(self) -> Coherence {
        match self {
            QueryForm::Coherent8 | QueryForm::Coherent16 => Coherence::Coherent,
            _ => Coherence::Incoherent,
        }
    }
}

/// Traces `rays` through `target` in `form` and counts hits (or occlusions, with `any_hit`).
pub fn answer(tracer: &Tracer, target: Target, form: QueryForm, any_hit: bool, rays: &[Ray]) -> usize {
    let scene = match (target, &tracer.emitters) {
        (Target::Emitters, EmitterMeshes::Scene(emitters)) => &emitters.scene,
        _ => &tracer.scene,
    };
    let count = |answers: &[bool]| answers.iter().filter(|&&a| a).count();
    let coherence = form.coherence();
    match (form, any_hit) {
        (QueryForm::Single, false) => rays.iter().filter(|r| scene.intersect(r).is_some()).count(),
        (QueryForm::Single, true) => rays.iter().filter(|r| scene.occluded(r)).count(),
        (QueryForm::Packet8 | QueryForm::Coherent8, false) => {
            in_packets::<8>(rays, |p, a| count(&scene.intersect8(p, a, coherence).map(|h| h.is_some())))
        }
        (QueryForm::Packet8 | QueryForm::Coherent8, true) => {
            in_packets::<8>(rays, |p, a| count(&scene.occluded8(p, a, coherence)))
        }
        (QueryForm::Packet16 | QueryForm::Coherent16, false) => {
            in_packets::<16>(rays, |p, a| count(&scene.intersect16(p, a, coherence).map(|h| h.is_some())))
        }
        (QueryForm::Packet16 | QueryForm::Coherent16, true) => {
            in_packets::<16>(rays, |p, a| count(&scene.occluded16(p, a, coherence)))
        }
        (QueryForm::Stream, false) => {
            let mut hits = vec![None; rays.len()];
            assert!(scene.intersect_stream(rays, &mut hits), "only Embree 3 has streams");
            hits.iter().filter(|h| h.is_some()).count()
        }
        (QueryForm::Stream, true) => {
            let mut occluded = vec![false; rays.len()];
            assert!(scene.occluded_stream(rays, &mut occluded), "only Embree 3 has streams");
            count(&occluded)
        }
    }
}

/// Calls `query` on packets of N rays; the last packet's missing lanes are inactive.
fn in_packets<const N: usize>(rays: &[Ray], mut query: impl FnMut(&[Ray; N], &[bool; N]) -> usize) -> usize {
    rays.chunks(N)
        .map(|chunk| {
            let mut packet = [chunk[0]; N];
            let mut active = [false; N];
            packet[..chunk.len()].copy_from_slice(chunk);
            active[..chunk.len()].fill(true);
            query(&packet, &active)
        })
        .sum()
}
