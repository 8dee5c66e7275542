//! Building the tracer from a scene's shapes, in the order that names them: every triangle mesh
//! and sphere set is one geometry, and so is every instance of a prototype.

use std::sync::Arc;

use glam::Affine3A;

use super::bvh::Bvh;
use super::emitter_triangles::{EmitterTriangles, MAX_ANALYTIC_TRIANGLES};
use super::scene_tracer::{BvhMemory, EmitterMeshes, EmitterScene, Tracer, TracerError};
use super::spheres::{SphereSet, MAX_ANALYTIC_SPHERES};
use crate::embree::{self, BuildOptions, Device, SceneBuilder};
use crate::math::ray::GeometryId;
use crate::math::sphere::Sphere;
use crate::mesh::TriangleMesh;

/// Collects geometry on one thread; `commit` builds every BVH.
pub struct TracerBuilder {
    device: Device,
    options: BuildOptions,
    scene: SceneBuilder,
    emitters: SceneBuilder,
    emitter_geometries: Vec<GeometryId>,
    /// The emissive meshes' triangles while there are few, for the tracer to test itself.
    emitter_triangles: EmitterTriangles,
    emitter_triangle_count: usize,
    /// Whether Embree's emitter scene holds spheres (which leaves the triangles there too).
    emitter_spheres: bool,
    spheres: Vec<SphereSet>,
    prototypes: Vec<Arc<embree::Scene>>,
}

impl TracerBuilder {
    pub fn new(bvh: Bvh) -> Result<Self, TracerError> {
        let device = Device::new()?;
        let options = bvh.build_options();
        let scene = SceneBuilder::with_options(&device, options)?;
        let emitters = SceneBuilder::new(&device)?;
        Ok(TracerBuilder {
            device,
            options,
            scene,
            emitters,
            emitter_geometries: Vec::new(),
            emitter_triangles: EmitterTriangles::default(),
            emitter_triangle_count: 0,
            emitter_spheres: false,
            spheres: Vec::new(),
            prototypes: Vec::new(),
        })
    }

    /// Meshes built into a BVH of their own, for `add_instance` to place; returns its index.
    pub fn add_prototype<'a>(
        &mut self,
        meshes: impl IntoIterator<Item = &'a TriangleMesh>,
    ) -> Result<usize, TracerError> {
        let mut builder = SceneBuilder::with_options(&self.device, self.options)?;
        for mesh in meshes {
            builder.add_shared_triangle_mesh(&mesh.positions, &mesh.triangles)?;
        }
        self.prototypes.push(Arc::new(builder.commit()?));
        Ok(self.prototypes.len() - 1)
    }

    /// A triangle mesh, shared with the tracer without a copy; an emissive one is also found
    /// by `Tracer::intersect_emitters`.
    pub fn add_mesh(&mut self, mesh: &TriangleMesh, emissive: bool) -> Result<GeometryId, TracerError> {
        let id = self.scene.add_shared_triangle_mesh(&mesh.positions, &mesh.triangles)?;
        if emissive {
            self.emitters.add_shared_triangle_mesh(&mesh.positions, &mesh.triangles)?;
            self.emitter_geometries.push(id);
            self.emitter_triangle_count += mesh.triangles.len();
            if self.emitter_triangle_count <= MAX_ANALYTIC_TRIANGLES {
                self.emitter_triangles.add_mesh(id, &mesh.positions, &mesh.triangles);
            }
        }
        Ok(id)
    }

    /// Spheres, one geometry, lights if `emissive`; a hit's primitive is the sphere's index.
    /// A few are intersected by the tracer itself, many by Embree's sphere primitive.
    pub fn add_spheres(&mut self, spheres: &[Sphere], emissive: bool) -> Result<GeometryId, TracerError> {
        if spheres.len() <= MAX_ANALYTIC_SPHERES {
            let geometry = self.scene.reserve_spheres(spheres)?;
            self.spheres.push(SphereSet { geometry, spheres: spheres.to_vec(), emissive });
            return Ok(geometry);
        }
        let id = self.scene.add_spheres(spheres)?;
        if emissive {
            self.emitters.add_spheres(spheres)?;
            self.emitter_geometries.push(id);
            self.emitter_spheres = true;
        }
        Ok(id)
    }

    /// A copy of prototype `prototype`; hits inside it name this geometry as their instance
    /// and the prototype's own geometry.
    pub fn add_instance(
        &mut self,
        prototype: usize,
        object_to_world: &Affine3A,
    ) -> Result<GeometryId, TracerError> {
        Ok(self.scene.add_instance(&self.prototypes[prototype], object_to_world)?)
    }

    pub fn commit(self) -> Result<Tracer, TracerError> {
        let scene = self.scene.commit()?;
        let analytic = !self.emitter_spheres && self.emitter_triangle_count <= MAX_ANALYTIC_TRIANGLES;
        let emitters = match (self.emitter_geometries.is_empty(), analytic) {
            (true, _) => EmitterMeshes::None,
            (false, true) => EmitterMeshes::Triangles(self.emitter_triangles),
            (false, false) => EmitterMeshes::Scene(EmitterScene {
                scene: self.emitters.commit()?,
                geometries: self.emitter_geometries,
            }),
        };
        let memory = self.device.memory();
        let memory = BvhMemory { bytes: memory.current_bytes, peak_bytes: memory.peak_bytes };
        Ok(Tracer { scene, emitters, spheres: self.spheres, memory })
    }
}
