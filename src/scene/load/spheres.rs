//! `[[sphere]]` sections: spheres that reflect, one traced geometry, each with its material.

use toml::Spanned;

use super::super::file::SphereSection;
use super::super::{Shape, SphereShape};
use super::{Loader, SceneError};
use crate::math::limits;
use crate::math::sphere::Sphere;

impl Loader<'_> {
    pub(super) fn add_spheres(&mut self, sections: &[Spanned<SphereSection>]) -> Result<(), SceneError> {
        if sections.is_empty() {
            return Ok(());
        }
        let (mut spheres, mut materials) = (Vec::new(), Vec::new());
        for section in sections {
            let s = section.get_ref();
            let center =
                limits::point(s.center.get_ref().0, "center").map_err(self.line_error(s.center.span()))?;
            let radius = limits::radius(*s.radius.get_ref()).map_err(self.line_error(s.radius.span()))?;
            let material = match &s.material {
                Some(name) => {
                    self.material_names.iter().position(|n| n == name.get_ref()).ok_or_else(|| {
                        self.error_at(name.span(), format!("material {:?} does not exist", name.get_ref()))
                    })?
                }
                None => self.default_material(),
            };
            spheres.push(Sphere { center, radius });
            materials.push(material);
        }
        self.shapes.push(Shape::Spheres(SphereShape { spheres, first_emitter: None, materials }));
        Ok(())
    }
}
