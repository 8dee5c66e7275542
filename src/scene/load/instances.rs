//! `[[instance]]` sections: named meshes become prototypes traced on their own, and each
//! transform places one more copy of a prototype through an instance.

use glam::{Affine3A, Vec3};
use toml::Spanned;

use super::super::file::{InstanceSection, SceneFile};
use super::super::transform::{normal_to_world, object_to_world};
use super::super::{InstanceShape, MeshShape, Prototype, Shape};
use super::{Loader, SceneError};
use crate::tracer::{TracerBuilder, TracerError};

/// A named mesh's objects, waiting to be traced as a prototype.
pub struct PrototypeMeshes {
    name: String,
    shapes: Vec<MeshShape>,
}

/// The mesh names that some `[[instance]]` places.
pub fn instanced_names(file: &SceneFile) -> Vec<String> {
    file.instance.iter().map(|i| i.get_ref().mesh.get_ref().clone()).collect()
}

impl Loader<'_> {
    /// Emissive prototypes are refused: light sampling would need every copy as an emitter.
    pub(super) fn add_prototype(
        &mut self,
        name: &Spanned<String>,
        shapes: Vec<MeshShape>,
    ) -> Result<(), SceneError> {
        if self.prototypes.iter().any(|p| p.name == *name.get_ref()) {
            return Err(self.error_at(name.span(), format!("two meshes are named {:?}", name.get_ref())));
        }
        if shapes.iter().any(|s| s.first_emitter.is_some()) {
            let message = format!(
                "mesh {:?} is emissive and instanced: instances of emitters are not supported; give each copy its own [[mesh]]",
                name.get_ref()
            );
            return Err(self.error_at(name.span(), message));
        }
        self.prototypes.push(PrototypeMeshes { name: name.get_ref().clone(), shapes });
        Ok(())
    }

    pub(super) fn add_instances(&mut self, section: &Spanned<InstanceSection>) -> Result<(), SceneError> {
        let instance = section.get_ref();
        let name = instance.mesh.get_ref();
        let Some(prototype) = self.prototypes.iter().position(|p| p.name == *name) else {
            return Err(self.error_at(instance.mesh.span(), format!("no [[mesh]] is named {name:?}")));
        };
        if instance.transforms.is_empty() {
            return Err(self.error_at(section.span(), "an instance needs at least one transform"));
        }
        for transform in &instance.transforms {
            let object_to_world =
                object_to_world(transform.get_ref()).map_err(self.line_error(transform.span()))?;
            self.instances.push((prototype, object_to_world));
        }
        Ok(())
    }
}

/// Each prototype's objects traced as a prototype of their own.
pub fn build_prototypes(
    builder: &mut TracerBuilder,
    prototypes: Vec<PrototypeMeshes>,
) -> Result<Vec<Prototype>, TracerError> {
    prototypes
        .into_iter()
        .map(|prototype| {
            builder.add_prototype(prototype.shapes.iter().map(|shape| &shape.mesh))?;
            Ok(Prototype { shapes: prototype.shapes })
        })
        .collect()
}

/// Adds one instance per placement; the shapes for them, in geometry order, and the
/// bounds of what they place.
pub fn place(
    builder: &mut TracerBuilder,
    prototypes: &[Prototype],
    instances: &[(usize, Affine3A)],
) -> Result<(Vec<Shape>, (Vec3, Vec3)), TracerError> {
    let mut bounds = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    let mut shapes = Vec::with_capacity(instances.len());
    for &(prototype, object_to_world) in instances {
        builder.add_instance(prototype, &object_to_world)?;
        for (lo, hi) in prototypes[prototype].shapes.iter().filter_map(|s| s.mesh.bounds()) {
            for corner in 0..8 {
                let pick = |bit: usize, low: f32, high: f32| if corner & bit == 0 { low } else { high };
                let local = Vec3::new(pick(1, lo.x, hi.x), pick(2, lo.y, hi.y), pick(4, lo.z, hi.z));
                let world = object_to_world.transform_point3(local);
                bounds = (bounds.0.min(world), bounds.1.max(world));
            }
        }
        let normal_to_world = normal_to_world(&object_to_world);
        shapes.push(Shape::Instance(InstanceShape { prototype, object_to_world, normal_to_world }));
    }
    Ok((shapes, bounds))
}
