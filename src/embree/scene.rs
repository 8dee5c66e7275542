//! `SceneBuilder` (mutable, one thread) → `commit()` → `Scene` (immutable, shared by all threads).

use std::sync::Arc;

use glam::{Affine3A, Vec3};

use super::build_options::BuildOptions;
use super::device::Device;
use super::error::EmbreeError;
use super::geometry::{self, GeometryHandle};
use super::sys;
use crate::math::ray::GeometryId;
use crate::math::sphere::Sphere;
use crate::mesh::SharedBuffer;

/// One reference to an Embree scene, released on drop.
struct SceneHandle {
    raw: sys::RTCScene,
    // Keeps the device (and its error callback's log) alive as long as the scene.
    device: Device,
}

impl Drop for SceneHandle {
    fn drop(&mut self) {
        // SAFETY: this handle owns one reference to a live scene.
        unsafe { sys::rtcReleaseScene(self.raw) };
    }
}

/// What a scene's geometries refer to (arrays read in place, instanced scenes), kept alive as
/// long as the scene.
type KeptBuffers = Vec<Arc<dyn Send + Sync>>;

/// Collects geometry for a scene. Not `Send` or `Sync`: it is built on one thread.
pub struct SceneBuilder {
    handle: SceneHandle,
    geometry_count: u32,
    shared: KeptBuffers,
}

impl SceneBuilder {
    /// A scene built with Embree's defaults.
    pub fn new(device: &Device) -> Result<Self, EmbreeError> {
        Self::with_options(device, BuildOptions::default())
    }

    pub fn with_options(device: &Device, options: BuildOptions) -> Result<Self, EmbreeError> {
        // SAFETY: the device is live for the duration of the call.
        let raw = unsafe { sys::rtcNewScene(device.raw()) };
        device.check("scene creation")?;
        let handle = SceneHandle { raw, device: device.clone() };
        // SAFETY: raw is a live scene that nothing else can reach yet.
        unsafe {
            sys::rtcSetSceneBuildQuality(raw, options.quality());
            sys::veach_set_scene_flags(raw, options.flags());
        }
        device.check("scene options")?;
        Ok(SceneBuilder { handle, geometry_count: 0, shared: Vec::new() })
    }

    /// Adds a triangle mesh; triangles wound counter-clockwise face their geometric normal.
    #[cfg(any(test, feature = "internals"))]
    pub fn add_triangle_mesh(
        &mut self,
        positions: &[Vec3],
        triangles: &[[u32; 3]],
    ) -> Result<GeometryId, EmbreeError> {
        let geometry = geometry::triangle_mesh(&self.handle.device, positions, triangles)?;
        self.attach(geometry)
    }

    /// Adds a triangle mesh that Embree reads in place, without a copy of its arrays.
    pub fn add_shared_triangle_mesh(
        &mut self,
        positions: &SharedBuffer<Vec3>,
        triangles: &SharedBuffer<[u32; 3]>,
    ) -> Result<GeometryId, EmbreeError> {
        let geometry = geometry::shared_triangle_mesh(&self.handle.device, positions, triangles)?;
        self.shared.push(positions.keep_alive());
        self.shared.push(triangles.keep_alive());
        self.attach(geometry)
    }

    /// Places the committed scene `prototype` with `object_to_world`; hits inside it name this
    /// geometry as their `instance` and the prototype's geometry as their `geometry`.
    pub fn add_instance(
        &mut self,
        prototype: &Arc<Scene>,
        object_to_world: &Affine3A,
    ) -> Result<GeometryId, EmbreeError> {
        let geometry = geometry::instance(&self.handle.device, prototype.raw(), object_to_world)?;
        self.shared.push(prototype.clone());
        self.attach(geometry)
    }

    /// Adds a set of spheres as one geometry; `Hit::primitive` is the sphere's index.
    pub fn add_spheres(&mut self, spheres: &[Sphere]) -> Result<GeometryId, EmbreeError> {
        let geometry = geometry::sphere_set(&self.handle.device, spheres)?;
        self.attach(geometry)
    }

    /// Checks a set of spheres and gives it an id without an Embree geometry: for spheres the
    /// caller intersects itself, so that later geometries keep their ids.
    pub fn reserve_spheres(&mut self, spheres: &[Sphere]) -> Result<GeometryId, EmbreeError> {
        geometry::validate_spheres(spheres)?;
        let id = self.geometry_count;
        if id == sys::INVALID_GEOMETRY_ID {
            return Err(EmbreeError::TooManyGeometries(id as usize));
        }
        self.geometry_count += 1;
        Ok(GeometryId(id))
    }

    fn attach(&mut self, geometry: GeometryHandle) -> Result<GeometryId, EmbreeError> {
        let id = self.geometry_count;
        if id == sys::INVALID_GEOMETRY_ID {
            return Err(EmbreeError::TooManyGeometries(id as usize));
        }
        // SAFETY: scene and geometry are live; ids are given densely from 0 so the id is unused.
        unsafe { sys::rtcAttachGeometryByID(self.handle.raw, geometry.raw(), id) };
        self.handle.device.check("geometry attach")?;
        self.geometry_count += 1;
        Ok(GeometryId(id))
    }

    /// Builds the acceleration structure; the scene can no longer change after this.
    pub fn commit(self) -> Result<Scene, EmbreeError> {
        // SAFETY: the scene is live and only this thread can reach it.
        unsafe { sys::rtcCommitScene(self.handle.raw) };
        self.handle.device.check("scene commit")?;
        Ok(Scene {
            handle: self.handle,
            #[cfg(any(test, feature = "internals"))]
            geometry_count: self.geometry_count,
            _shared: self.shared,
        })
    }
}

/// A committed scene: immutable, traced from any number of threads at once.
pub struct Scene {
    // Declared first so that Embree lets go of the shared arrays before they are freed.
    handle: SceneHandle,
    #[cfg(any(test, feature = "internals"))]
    geometry_count: u32,
    _shared: KeptBuffers,
}

// SAFETY: Embree allows a committed scene to be used and released from any thread, and
// `Scene` exposes no way to modify it.
unsafe impl Send for Scene {}
// SAFETY: rtcIntersect*/rtcOccluded* on a committed, unmodified scene are thread-safe.
unsafe impl Sync for Scene {}

impl Scene {
    pub(crate) fn raw(&self) -> sys::RTCScene {
        self.handle.raw
    }

    #[cfg(any(test, feature = "internals"))]
    pub fn geometry_count(&self) -> u32 {
        self.geometry_count
    }
}
