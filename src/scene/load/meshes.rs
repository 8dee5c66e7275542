//! `[[mesh]]` sections: mesh files and built-in shapes, moved, flipped and given materials,
//! their emissive triangles made lights.

use std::path::Path;

use glam::{Affine3A, Vec3};
use toml::Spanned;

use super::super::file::{BuiltInShape, MeshSection};
use super::super::{MeshShape, Shape, SurfaceMaterial};
use super::materials::{material_from_mtl, DEFAULT_ALBEDO};
use super::{Loader, SceneError};
use crate::bsdf::{Diffuse, Material};
use crate::light::{Emitter, TriangleLight};
use crate::math::limits;
use crate::mesh::{angle_weighted_normals, load_mesh_file, read_serialized, MeshFile, MeshObject};

impl Loader<'_> {
    pub(super) fn add_mesh(
        &mut self,
        section: &Spanned<MeshSection>,
        instanced: &[String],
    ) -> Result<(), SceneError> {
        let mesh = section.get_ref();
        let override_material = match &mesh.material {
            Some(name) => {
                Some(self.material_names.iter().position(|n| n == name.get_ref()).ok_or_else(|| {
                    self.error_at(name.span(), format!("material {:?} does not exist", name.get_ref()))
                })?)
            }
            None => None,
        };
        let emission = match &mesh.emission {
            Some(e) => Some(limits::color(e.get_ref().0, "emission").map_err(self.line_error(e.span()))?),
            None => None,
        };
        if let (Some(e), Some(material)) = (&mesh.emission, override_material) {
            if self.materials[material].opacity.is_some() {
                return Err(
                    self.error_at(e.span(), "an emitter cannot have an opacity: veach's lights are solid")
                );
            }
        }
        let (obj_path, obj) = self.mesh_file(section)?;
        let mtl_base = self.materials.len();
        let mtl_materials = obj.materials.iter().map(|m| SurfaceMaterial {
            bsdf: material_from_mtl(m),
            one_sided: false,
            textures: Vec::new(),
            opacity: None,
        });
        self.materials.extend(mtl_materials);
        let mut shapes = Vec::new();
        for model in obj.models.into_iter().filter(|m| !m.mesh.triangles.is_empty()) {
            let mtl = model.material.and_then(|i| obj.materials.get(i));
            let material = match (override_material, model.material) {
                (Some(index), _) => index,
                (None, Some(index)) if index < obj.materials.len() => mtl_base + index,
                _ => self.default_material(),
            };
            let mtl_emission =
                mtl.and_then(|m| m.emissive).map(Vec3::from_array).filter(|e| e.max_element() > 0.0);
            let model_emission = emission.or(mtl_emission);
            shapes.push(self.add_model(model, material, model_emission, &obj_path)?);
        }
        match mesh.name.as_ref().filter(|name| instanced.contains(name.get_ref())) {
            Some(name) => self.add_prototype(name, shapes),
            None => {
                self.shapes.extend(shapes.into_iter().map(Shape::Mesh));
                Ok(())
            }
        }
    }

    /// The section's mesh file, or its built-in shape (named as the scene file), moved by its
    /// transform.
    pub(super) fn mesh_file(
        &mut self,
        section: &Spanned<MeshSection>,
    ) -> Result<(std::path::PathBuf, MeshFile), SceneError> {
        let mesh = section.get_ref();
        let (path, mut file) = match (&mesh.file, &mesh.shape) {
            (Some(file), None) => {
                let path = self.relative(file.get_ref());
                self.inputs.push(path.clone());
                let loaded = match &mesh.shape_index {
                    None => load_mesh_file(&path, self.progress)?,
                    Some(index) if path.extension().is_some_and(|e| e == "serialized") => {
                        read_serialized(&path, *index.get_ref())?
                    }
                    Some(index) => {
                        return Err(
                            self.error_at(index.span(), "shape_index picks a shape of a .serialized file")
                        )
                    }
                };
                self.inputs.extend(loaded.libraries.iter().cloned());
                (path, loaded)
            }
            (None, Some(shape)) => (self.path.to_path_buf(), built_in_shape(*shape.get_ref())),
            _ => {
                return Err(
                    self.error_at(section.span(), "a [[mesh]] needs exactly one of `file` and `shape`")
                )
            }
        };
        for model in &mut file.models {
            if mesh.face_normals {
                model.mesh.normals = None;
            }
            if mesh.flip_normals {
                model.mesh = flipped(&model.mesh);
            }
        }
        if let Some(transform) = &mesh.transform {
            let object_to_world = super::super::transform::object_to_world(transform.get_ref())
                .map_err(self.line_error(transform.span()))?;
            file.models.iter_mut().for_each(|model| model.mesh = transformed(&model.mesh, &object_to_world));
        }
        match &mesh.compute_normals {
            Some(compute) if *compute.get_ref() && mesh.face_normals => {
                return Err(
                    self.error_at(compute.span(), "compute_normals and face_normals exclude each other")
                );
            }
            // In world space, after the transform, as Mitsuba computes them.
            Some(compute) if *compute.get_ref() => {
                for model in file.models.iter_mut().filter(|model| model.mesh.normals.is_none()) {
                    let normals = angle_weighted_normals(&model.mesh.positions, &model.mesh.triangles);
                    model.mesh.normals = Some(normals);
                }
            }
            _ => {}
        }
        Ok((path, file))
    }

    pub(super) fn default_material(&mut self) -> usize {
        let bsdf = Material::Diffuse(Diffuse { albedo: Vec3::splat(DEFAULT_ALBEDO) });
        let default = SurfaceMaterial { bsdf, one_sided: false, textures: Vec::new(), opacity: None };
        if let Some(index) = self.materials.iter().position(|m| *m == default) {
            return index;
        }
        self.materials.push(default);
        self.materials.len() - 1
    }

    pub(super) fn add_model(
        &mut self,
        model: MeshObject,
        material: usize,
        emission: Option<Vec3>,
        obj_path: &Path,
    ) -> Result<MeshShape, SceneError> {
        let first_emitter = match emission {
            Some(radiance) if radiance.max_element() > 0.0 => {
                let first = self.emitters.len();
                for index in 0..model.mesh.triangles.len() {
                    let vertices = model.mesh.triangle(index);
                    let light = TriangleLight::new(vertices, radiance).ok_or_else(|| {
                        SceneError::new(obj_path, zero_area_message(index, &model.name, vertices))
                    })?;
                    self.emitters.push(Emitter::Triangle(light));
                }
                Some(first)
            }
            _ => None,
        };
        Ok(MeshShape { mesh: model.mesh, material, first_emitter })
    }
}

/// Zero area, or an area too small for f32 (a scene scaled far down).
fn zero_area_message(index: usize, object: &str, [a, b, c]: [Vec3; 3]) -> String {
    let [a, b, c] = [a, b, c].map(|p| p.as_dvec3());
    let size = (b - a).abs().max((c - a).abs()).max_element();
    if (b - a).cross(c - a).length() > 0.0 {
        format!("emissive triangle {index} of object {object:?} is {size:e} across, too small for its area to be represented")
    } else {
        format!("emissive triangle {index} of object {object:?} has zero area")
    }
}

/// A built-in shape as one object without materials.
fn built_in_shape(shape: BuiltInShape) -> MeshFile {
    let (name, mesh) = match shape {
        BuiltInShape::Rectangle => ("rectangle", crate::mesh::shapes::rectangle()),
        BuiltInShape::Cube => ("cube", crate::mesh::shapes::cube()),
        BuiltInShape::Disk => ("disk", crate::mesh::shapes::disk()),
    };
    MeshFile {
        models: vec![MeshObject { name: name.into(), mesh, material: None }],
        materials: Vec::new(),
        libraries: Vec::new(),
    }
}

/// `mesh` moved by `object_to_world`: positions transformed, normals by its inverse transpose
/// and normalised, triangles shared.
fn transformed(mesh: &crate::mesh::TriangleMesh, object_to_world: &Affine3A) -> crate::mesh::TriangleMesh {
    let positions: Vec<Vec3> = mesh.positions.iter().map(|&p| object_to_world.transform_point3(p)).collect();
    let normal_to_world = super::super::transform::normal_to_world(object_to_world);
    let normals = mesh
        .normals
        .as_ref()
        .map(|normals| normals.iter().map(|&n| (normal_to_world * n).normalize_or_zero()).collect());
    crate::mesh::TriangleMesh {
        positions: positions.into(),
        triangles: mesh.triangles.clone(),
        normals,
        uvs: mesh.uvs.clone(),
    }
}

/// `mesh` facing the other way: each triangle's winding reversed, its normals negated.
fn flipped(mesh: &crate::mesh::TriangleMesh) -> crate::mesh::TriangleMesh {
    let triangles: Vec<[u32; 3]> = mesh.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect();
    let normals = mesh.normals.as_ref().map(|normals| normals.iter().map(|&n| -n).collect());
    crate::mesh::TriangleMesh {
        positions: mesh.positions.clone(),
        triangles: triangles.into(),
        normals,
        uvs: mesh.uvs.clone(),
    }
}
