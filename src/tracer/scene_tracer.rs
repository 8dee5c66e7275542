//! A committed scene and its emitters' own scene, traced from any number of threads.

use crate::embree::{self, Coherence, EmbreeError};
use crate::math::ray::{GeometryId, Hit, Ray};

/// Embree's major version, for reports of what was measured.
pub const BACKEND_MAJOR_VERSION: &str = embree::EMBREE_MAJOR;

#[derive(Debug, thiserror::Error)]
#[error("cannot build the Embree scene: {0}")]
pub struct TracerError(pub(super) EmbreeError);

// The message includes the cause: it is not also a `source`, or chains would print it twice.
impl From<EmbreeError> for TracerError {
    fn from(error: EmbreeError) -> Self {
        TracerError(error)
    }
}

/// What the tracer's BVHs and geometry buffers hold after the build, and their peak during it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BvhMemory {
    pub bytes: u64,
    pub peak_bytes: u64,
}

/// The emissive shapes in a scene of their own: a BSDF ray asks it which emitter it would
/// reach (a few emitters trace much faster than the whole scene), and then one shadow ray
/// through the whole scene says whether anything is in the way.
pub(super) struct EmitterScene {
    pub(super) scene: embree::Scene,
    /// The whole scene's geometry of each of its geometries.
    pub(super) geometries: Vec<GeometryId>,
}

/// Hits name the geometry in the order the builder added it (a shape's index).
pub struct Tracer {
    pub(super) scene: embree::Scene,
    pub(super) emitters: Option<EmitterScene>,
    pub(super) memory: BvhMemory,
}

impl Tracer {
    /// The closest hit along the ray, if any.
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.scene.intersect(ray)
    }

    /// Whether anything lies along the ray segment.
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.scene.occluded(ray)
    }

    /// `intersect` for each ray, traced in packets.
    pub fn intersect_batch(&self, rays: &[Ray], hits: &mut [Option<Hit>]) {
        self.scene.intersect_batch(rays, hits, Coherence::Incoherent);
    }

    /// `occluded` for each ray, traced in packets.
    pub fn occluded_batch(&self, rays: &[Ray], occluded: &mut [bool]) {
        self.scene.occluded_batch(rays, occluded, Coherence::Incoherent);
    }

    /// Whether the scene has emissive shapes for `intersect_emitters` to find.
    pub fn has_emitters(&self) -> bool {
        self.emitters.is_some()
    }

    /// The closest emissive shape along the ray, ignoring everything else; its hit names the
    /// shape's geometry in the whole scene.
    pub fn intersect_emitters(&self, ray: &Ray) -> Option<Hit> {
        let emitters = self.emitters.as_ref()?;
        emitters.scene.intersect(ray).map(|hit| emitters.in_scene(hit))
    }

    /// `intersect_emitters` for each ray, traced in packets.
    pub fn intersect_emitters_batch(&self, rays: &[Ray], hits: &mut [Option<Hit>]) {
        let Some(emitters) = &self.emitters else {
            hits.iter_mut().for_each(|hit| *hit = None);
            return;
        };
        emitters.scene.intersect_batch(rays, hits, Coherence::Incoherent);
        hits.iter_mut().for_each(|hit| *hit = hit.map(|hit| emitters.in_scene(hit)));
    }

    pub fn memory(&self) -> BvhMemory {
        self.memory
    }
}

impl EmitterScene {
    fn in_scene(&self, hit: Hit) -> Hit {
        Hit { geometry: self.geometries[hit.geometry.0 as usize], ..hit }
    }
}

/// A rayon pool whose threads trace as the tracer needs (flush-to-zero, denormals-are-zero).
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, rayon::ThreadPoolBuildError> {
    embree::tracing_thread_pool(threads)
}
