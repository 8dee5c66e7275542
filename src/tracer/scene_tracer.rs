//! A committed scene and its emitters' own scene, traced from any number of threads.

use pulp::Simd;

use super::emitter_triangles::EmitterTriangles;
use super::spheres::{block_all, closest_of_all, SphereSet};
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

/// Where `intersect_emitters` looks for the emissive meshes (spheres apart).
pub(super) enum EmitterMeshes {
    None,
    /// A few triangles, tested one by one.
    Triangles(EmitterTriangles),
    Scene(EmitterScene),
}

/// Hits name the geometry in the order the builder added it (a shape's index).
pub struct Tracer {
    pub(super) scene: embree::Scene,
    pub(super) emitters: EmitterMeshes,
    /// Spheres traced outside Embree, lights and not.
    pub(super) spheres: Vec<SphereSet>,
    pub(super) memory: BvhMemory,
}

impl Tracer {
    /// The closest hit along the ray, if any.
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let mut hits = [self.scene.intersect(ray)];
        closest_of_all(pulp::Scalar::new(), &self.spheres, std::slice::from_ref(ray), &mut hits, false);
        hits[0]
    }

    /// Whether anything lies along the ray segment.
    pub fn occluded(&self, ray: &Ray) -> bool {
        let mut occluded = [self.scene.occluded(ray)];
        block_all(pulp::Scalar::new(), &self.spheres, std::slice::from_ref(ray), &mut occluded);
        occluded[0]
    }

    /// `intersect` for each ray, traced in packets (a batch of one ray alone).
    pub fn intersect_batch(&self, rays: &[Ray], hits: &mut [Option<Hit>]) {
        intersect_in(&self.scene, rays, hits, Coherence::Incoherent);
        closest_of_all(pulp::Scalar::new(), &self.spheres, rays, hits, false);
    }

    /// `intersect` for at most 16 neighbouring rays, traced together as one coherent packet
    /// (one ray alone).
    #[inline(always)]
    pub fn intersect_run<S: Simd>(&self, simd: S, rays: &[Ray], hits: &mut [Option<Hit>]) {
        assert!(rays.len() <= 16, "a run is one packet");
        intersect_in(&self.scene, rays, hits, Coherence::Coherent);
        closest_of_all(simd, &self.spheres, rays, hits, false);
    }

    /// `occluded` for each ray, traced in packets (a batch of one ray alone).
    #[inline(always)]
    pub fn occluded_batch<S: Simd>(&self, simd: S, rays: &[Ray], occluded: &mut [bool]) {
        match rays {
            [ray] => occluded[0] = self.scene.occluded(ray),
            _ => self.scene.occluded_batch(rays, occluded, Coherence::Incoherent),
        }
        block_all(simd, &self.spheres, rays, occluded);
    }

    /// Whether the scene has emissive shapes for `intersect_emitters` to find.
    pub fn has_emitters(&self) -> bool {
        !matches!(self.emitters, EmitterMeshes::None) || self.spheres.iter().any(|set| set.emissive)
    }

    /// Whether BSDF rays look for emissive meshes in an Embree scene (they are many), rather
    /// than in the tracer's own test.
    pub fn emitters_in_embree(&self) -> bool {
        matches!(self.emitters, EmitterMeshes::Scene(_))
    }

    /// The closest emissive shape along the ray, ignoring everything else; its hit names the
    /// shape's geometry in the whole scene.
    pub fn intersect_emitters(&self, ray: &Ray) -> Option<Hit> {
        let mut hits = [None];
        self.intersect_emitters_batch(pulp::Scalar::new(), std::slice::from_ref(ray), &mut hits);
        hits[0]
    }

    /// `intersect_emitters` for each ray: a few triangles `simd`'s lanes at a time, many in
    /// Embree's packets.
    #[inline(always)]
    pub fn intersect_emitters_batch<S: Simd>(&self, simd: S, rays: &[Ray], hits: &mut [Option<Hit>]) {
        match &self.emitters {
            EmitterMeshes::Triangles(triangles) => triangles.intersect(simd, rays, hits),
            EmitterMeshes::Scene(emitters) => {
                intersect_in(&emitters.scene, rays, hits, Coherence::Incoherent);
                for found in hits.iter_mut().flatten() {
                    *found = emitters.in_scene(*found);
                }
            }
            EmitterMeshes::None => hits.fill(None),
        }
        closest_of_all(simd, &self.spheres, rays, hits, true);
    }

    pub fn memory(&self) -> BvhMemory {
        self.memory
    }
}

/// Embree's closest hits in `scene`: the scalar path's batches of one ray by the single-ray
/// kernel, so that it stays the reference the packet kernels are checked against.
fn intersect_in(scene: &embree::Scene, rays: &[Ray], hits: &mut [Option<Hit>], coherence: Coherence) {
    match rays {
        [ray] => hits[0] = scene.intersect(ray),
        _ => scene.intersect_batch(rays, hits, coherence),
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
