//! The tracer measured as it is: single rays and packets of 8 and 16, with and without the
//! coherent flag, for the ray-query yardstick (`veach bench-rays`).

use super::scene_tracer::Tracer;
use crate::embree::Coherence;
use crate::math::ray::Ray;

/// Which of the tracer's scenes a measurement traces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Scene,
    /// The emissive shapes alone (the whole scene when there are none), as BSDF rays see them.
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
}

impl QueryForm {
    pub const ALL: [QueryForm; 5] = [
        QueryForm::Single,
        QueryForm::Packet8,
        QueryForm::Packet16,
        QueryForm::Coherent8,
        QueryForm::Coherent16,
    ];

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
        (Target::Emitters, Some(emitters)) => &emitters.scene,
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
