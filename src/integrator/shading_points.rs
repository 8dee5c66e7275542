//! A wave's shading points as a structure of arrays: one entry per lane still being shaded,
//! in lane order, each quantity an array of its own, and no reference into the scene. Only
//! a textured material keeps a BSDF of its own, its textures' values set once per point.

use glam::{Vec2, Vec3};

use crate::bsdf::{Material, MATERIAL_KINDS};
use crate::light::Receiver;
use crate::math::frame::Frame;
use crate::scene::{Scene, SurfacePoint};

/// A camera ray's visible surface, before it joins the shading points.
pub struct VisibleSurface {
    pub point: SurfacePoint,
    pub material: usize,
    /// Where the material's textures are looked up (unused without textures).
    pub uv: Vec2,
    /// Away from the surface, toward the viewer.
    pub wo_world: Vec3,
}

/// Marks an entry whose BSDF is its material's own (no textures).
const UNTEXTURED: u32 = u32::MAX;

#[derive(Default)]
pub struct ShadingPoints {
    /// The wave lane of each entry, ascending: the active lanes, as a list.
    pub lanes: Vec<u32>,
    /// The shading frame: the point itself is not needed once the origins are known.
    pub frames: Vec<Frame>,
    /// Where every ray from the point starts, just off the surface on the side of ωo; both
    /// techniques sample directions from here, so their densities describe the same rays.
    pub origins: Vec<Vec3>,
    /// Where rays through a transmitting surface start, off its other side (else the origin).
    pub origins_behind: Vec<Vec3>,
    /// ωo in the shading frame.
    pub wo: Vec<Vec3>,
    /// The point and normal light selection sees; both techniques use the same.
    pub receivers: Vec<Receiver>,
    /// Index into the scene's materials.
    pub materials: Vec<u32>,
    /// Index into `textured`, or `UNTEXTURED`.
    textured_slots: Vec<u32>,
    /// Kept from wave to wave; the first `textured_in_use` belong to this wave's entries.
    textured: Vec<Material>,
    textured_in_use: usize,
    /// The entries grouped by material kind, each group in lane order: stages that branch on
    /// the material visit them in this order, so that each branch runs for a group at once.
    pub by_kind: Vec<u32>,
    /// Where each kind's group starts in `by_kind`, and where the last ends.
    kind_starts: [u32; MATERIAL_KINDS + 1],
}

impl ShadingPoints {
    pub fn clear(&mut self) {
        self.lanes.clear();
        self.frames.clear();
        self.origins.clear();
        self.origins_behind.clear();
        self.wo.clear();
        self.receivers.clear();
        self.materials.clear();
        self.textured_slots.clear();
        self.textured_in_use = 0;
        self.by_kind.clear();
    }

    #[inline(always)]
    pub fn len(&self) -> usize {
        self.lanes.len()
    }

    /// Adds the surface seen by wave lane `lane`.
    #[inline(always)]
    pub fn add_surface(&mut self, scene: &Scene, lane: usize, surface: VisibleSurface) {
        let VisibleSurface { point, material: material_index, uv, wo_world } = surface;
        let material = &scene.materials[material_index];
        let transmits = material.bsdf.transmits();
        let origin = scene.spawn_origin(&point, wo_world);
        let wo = point.shading.to_local(wo_world);
        self.lanes.push(lane as u32);
        self.origins.push(origin);
        self.origins_behind.push(match transmits {
            true => scene.spawn_origin(&point, -wo_world),
            false => origin,
        });
        // A reflecting material takes its light from ωo's side; a transmitting one from every side.
        let normal = match transmits {
            true => Vec3::ZERO,
            false if wo.z < 0.0 => -point.shading.normal,
            false => point.shading.normal,
        };
        self.receivers.push(Receiver { point: origin, normal });
        self.wo.push(wo);
        self.frames.push(point.shading);
        self.materials.push(material_index as u32);
        if material.textures.is_empty() {
            self.textured_slots.push(UNTEXTURED);
            return;
        }
        let slot = self.textured_in_use;
        self.textured_in_use += 1;
        if slot == self.textured.len() {
            self.textured.push(material.bsdf.clone());
        }
        material.write_at(uv, &mut self.textured[slot]);
        self.textured_slots.push(slot as u32);
    }

    /// The BSDF of entry `entry`: its material's, or its own with the textures' values.
    #[inline(always)]
    pub fn bsdf<'s>(&'s self, scene: &'s Scene, entry: usize) -> &'s Material {
        match self.textured_slots[entry] {
            UNTEXTURED => &scene.materials[self.materials[entry] as usize].bsdf,
            slot => &self.textured[slot as usize],
        }
    }

    /// The origin of a ray leaving entry `entry` in the local direction `wi`.
    #[inline(always)]
    pub fn origin_toward(&self, entry: usize, wi: Vec3) -> Vec3 {
        match wi.z * self.wo[entry].z < 0.0 {
            true => self.origins_behind[entry],
            false => self.origins[entry],
        }
    }

    /// The places in `by_kind` of the entries whose material is of kind `kind`.
    #[inline(always)]
    pub fn kind_group(&self, kind: usize) -> std::ops::Range<usize> {
        self.kind_starts[kind] as usize..self.kind_starts[kind + 1] as usize
    }

    /// Orders the entries by material kind into `by_kind` (a counting sort, stable).
    #[inline(always)]
    pub fn group_by_kind(&mut self, scene: &Scene) {
        let mut counts = [0u32; MATERIAL_KINDS + 1];
        for entry in 0..self.len() {
            counts[self.bsdf(scene, entry).kind() + 1] += 1;
        }
        for kind in 0..MATERIAL_KINDS {
            counts[kind + 1] += counts[kind];
        }
        self.kind_starts = counts;
        self.by_kind.clear();
        self.by_kind.resize(self.len(), 0);
        for entry in 0..self.len() {
            let kind = self.bsdf(scene, entry).kind();
            self.by_kind[counts[kind] as usize] = entry as u32;
            counts[kind] += 1;
        }
    }
}
