//! A wave's shading points as a structure of arrays: one entry per lane still being shaded,
//! in the order the camera stage adds them (a batch of plain-mesh hits, reconstructed
//! together, after the lanes before it), each quantity an array of its own, and no reference
//! into the scene. Only a textured material keeps a BSDF of its own, set once per point.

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

/// The most shading points a wave holds: one per lane of the widest wave.
pub const MAX_POINTS: usize = 256;

/// A frame and a receiver that no entry reads: what the arrays start as.
const NO_FRAME: Frame = Frame { tangent: Vec3::X, bitangent: Vec3::Y, normal: Vec3::Z };
const NO_RECEIVER: Receiver = Receiver { point: Vec3::ZERO, normal: Vec3::ZERO };

/// Fixed arrays, stored by index: a push per quantity cost more than the quantities.
pub struct ShadingPoints {
    count: usize,
    /// The wave lane of each entry: the active lanes, as a list.
    lanes: [u32; MAX_POINTS],
    /// The shading frame: the point itself is not needed once the origins are known.
    pub frames: [Frame; MAX_POINTS],
    /// Where every ray from the point starts, just off the surface on the side of ωo; both
    /// techniques sample directions from here, so their densities describe the same rays.
    origins: [Vec3; MAX_POINTS],
    /// Where rays through a transmitting surface start, off its other side (else the origin).
    origins_behind: [Vec3; MAX_POINTS],
    /// ωo in the shading frame.
    pub wo: [Vec3; MAX_POINTS],
    /// The point and normal light selection sees; both techniques use the same.
    pub receivers: [Receiver; MAX_POINTS],
    /// Index into the scene's materials.
    materials: [u32; MAX_POINTS],
    /// Index into `textured`, or `UNTEXTURED`.
    textured_slots: [u32; MAX_POINTS],
    /// Kept from wave to wave; the first `textured_in_use` belong to this wave's entries.
    textured: Vec<Material>,
    textured_in_use: usize,
    /// The entries grouped by material kind, each group in entry order: stages that branch on
    /// the material visit them in this order, so that each branch runs for a group at once.
    by_kind: [u32; MAX_POINTS],
    /// Where each kind's group starts in `by_kind`, and where the last ends.
    kind_starts: [u32; MATERIAL_KINDS + 1],
}

impl Default for ShadingPoints {
    fn default() -> Self {
        ShadingPoints {
            count: 0,
            lanes: [0; MAX_POINTS],
            frames: [NO_FRAME; MAX_POINTS],
            origins: [Vec3::ZERO; MAX_POINTS],
            origins_behind: [Vec3::ZERO; MAX_POINTS],
            wo: [Vec3::Z; MAX_POINTS],
            receivers: [NO_RECEIVER; MAX_POINTS],
            materials: [0; MAX_POINTS],
            textured_slots: [UNTEXTURED; MAX_POINTS],
            textured: Vec::new(),
            textured_in_use: 0,
            by_kind: [0; MAX_POINTS],
            kind_starts: [0; MATERIAL_KINDS + 1],
        }
    }
}

impl ShadingPoints {
    pub fn clear(&mut self) {
        self.count = 0;
        self.textured_in_use = 0;
        self.kind_starts = [0; MATERIAL_KINDS + 1];
    }

    #[inline(always)]
    pub fn len(&self) -> usize {
        self.count
    }

    /// The wave lane of each entry.
    #[inline(always)]
    pub fn lanes(&self) -> &[u32] {
        &self.lanes[..self.count]
    }

    /// The entries grouped by material kind (`group_by_kind`).
    #[inline(always)]
    pub fn by_kind(&self) -> &[u32] {
        &self.by_kind[..self.count]
    }

    /// Adds the surface seen by wave lane `lane`.
    #[inline(always)]
    pub fn add_surface(&mut self, scene: &Scene, lane: usize, surface: VisibleSurface) {
        let VisibleSurface { point, material: material_index, uv, wo_world } = surface;
        let material = &scene.materials[material_index];
        let transmits = material.bsdf.transmits();
        let origin = scene.spawn_origin(&point, wo_world);
        let wo = point.shading.to_local(wo_world);
        let entry = self.count;
        assert!(entry < MAX_POINTS, "a wave holds at most {MAX_POINTS} lanes");
        self.count += 1;
        self.lanes[entry] = lane as u32;
        self.origins[entry] = origin;
        self.origins_behind[entry] = match transmits {
            true => scene.spawn_origin(&point, -wo_world),
            false => origin,
        };
        // A reflecting material takes its light from ωo's side; a transmitting one from every side.
        let normal = match transmits {
            true => Vec3::ZERO,
            false if wo.z < 0.0 => -point.shading.normal,
            false => point.shading.normal,
        };
        self.receivers[entry] = Receiver { point: origin, normal };
        self.wo[entry] = wo;
        self.frames[entry] = point.shading;
        self.materials[entry] = material_index as u32;
        if material.textures.is_empty() {
            self.textured_slots[entry] = UNTEXTURED;
            return;
        }
        let slot = self.textured_in_use;
        self.textured_in_use += 1;
        if slot == self.textured.len() {
            self.textured.push(material.bsdf.clone());
        }
        material.write_at(uv, &mut self.textured[slot]);
        self.textured_slots[entry] = slot as u32;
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
        for entry in 0..self.len() {
            let kind = self.bsdf(scene, entry).kind();
            self.by_kind[counts[kind] as usize] = entry as u32;
            counts[kind] += 1;
        }
    }
}
