//! `[[light]]` sections: sphere, point, spot and directional lights.

use toml::Spanned;

use super::super::file::{LightKind, LightSection, Triple};
use super::super::{Shape, SphereShape};
use super::{Loader, SceneError};
use crate::light::{Emitter, PointLight, SphereLight, SpotLight};
use crate::math::color::Rgb;
use crate::math::limits;
use crate::math::sphere::Sphere;

/// Mitsuba's default cone of a spot light, in degrees.
const DEFAULT_CUTOFF_ANGLE: f32 = 20.0;

/// A directional light as read, before the scene's size gives its power.
pub(super) struct PendingDirectional {
    pub direction: glam::Vec3,
    pub irradiance: Rgb,
}

impl Loader<'_> {
    /// Sphere lights first, so that they are consecutive emitters of one Embree geometry.
    pub(super) fn add_lights(&mut self, lights: &[Spanned<LightSection>]) -> Result<(), SceneError> {
        let first_emitter = self.emitters.len();
        let mut spheres = Vec::new();
        for section in lights.iter().filter(|l| l.get_ref().kind == LightKind::Sphere) {
            self.check_light_keys(section)?;
            let light = self.sphere_light(section.get_ref())?;
            spheres.push(Sphere { center: light.center, radius: light.radius });
            self.emitters.push(Emitter::Sphere(light));
        }
        if !spheres.is_empty() {
            self.shapes.push(Shape::Spheres(SphereShape {
                spheres,
                first_emitter: Some(first_emitter),
                materials: Vec::new(),
            }));
        }
        for section in lights.iter().filter(|l| l.get_ref().kind != LightKind::Sphere) {
            self.check_light_keys(section)?;
            match section.get_ref().kind {
                LightKind::Sphere => {}
                LightKind::Point => {
                    let light = self.point_light(section.get_ref())?;
                    self.emitters.push(Emitter::Point(light));
                }
                LightKind::Spot => {
                    let light = self.spot_light(section.get_ref())?;
                    self.emitters.push(Emitter::Spot(light));
                }
                LightKind::Directional => {
                    let light = self.directional_light(section.get_ref())?;
                    self.directional.push(light);
                }
            }
        }
        Ok(())
    }

    fn check_light_keys(&self, section: &Spanned<LightSection>) -> Result<(), SceneError> {
        let l = section.get_ref();
        let keys = [
            ("center", super::span_of(&l.center)),
            ("radius", super::span_of(&l.radius)),
            ("radiance", super::span_of(&l.radiance)),
            ("position", super::span_of(&l.position)),
            ("intensity", super::span_of(&l.intensity)),
            ("direction", super::span_of(&l.direction)),
            ("cutoff_angle", super::span_of(&l.cutoff_angle)),
            ("beam_width", super::span_of(&l.beam_width)),
            ("irradiance", super::span_of(&l.irradiance)),
        ];
        let (what, allowed, needed): (&str, &[&str], &[&str]) = match l.kind {
            LightKind::Sphere => ("a sphere light", &[], &["center", "radius", "radiance"]),
            LightKind::Point => ("a point light", &[], &["position", "intensity"]),
            LightKind::Spot => {
                ("a spot light", &["cutoff_angle", "beam_width"], &["position", "intensity", "direction"])
            }
            LightKind::Directional => ("a directional light", &[], &["direction", "irradiance"]),
        };
        let keys: Vec<_> = keys.into_iter().filter(|(key, _)| !allowed.contains(key)).collect();
        self.check_keys(section.span(), what, &keys, needed)
    }

    fn sphere_light(&self, l: &LightSection) -> Result<SphereLight, SceneError> {
        Ok(SphereLight {
            center: self.checked(&l.center, Triple([0.0; 3]), |c| limits::point(c.0, "center"))?,
            radius: self.checked(&l.radius, 1.0, limits::radius)?,
            radiance: self.checked(&l.radiance, Triple([0.0; 3]), |c| limits::color(c.0, "radiance"))?,
        })
    }

    fn point_light(&self, l: &LightSection) -> Result<PointLight, SceneError> {
        Ok(PointLight {
            position: self.checked(&l.position, Triple([0.0; 3]), |c| limits::point(c.0, "position"))?,
            intensity: self.checked(&l.intensity, Triple([0.0; 3]), |c| limits::color(c.0, "intensity"))?,
        })
    }

    /// Mitsuba's defaults: a 20° cutoff, and a beam of ¾ of the cutoff.
    fn spot_light(&self, l: &LightSection) -> Result<SpotLight, SceneError> {
        let point = self.point_light(l)?;
        let axis = self.checked(&l.direction, Triple([0.0; 3]), |c| limits::direction(c.0, "direction"))?;
        let cutoff = self.checked(&l.cutoff_angle, DEFAULT_CUTOFF_ANGLE, |a| {
            limits::angle_degrees(a, "cutoff_angle", 0.0, 180.0)
        })?;
        let beam = self.checked(&l.beam_width, 0.75 * cutoff, |a| {
            limits::angle_degrees(a, "beam_width (at most cutoff_angle)", 0.0, cutoff)
        })?;
        let (cutoff, beam) = (cutoff.to_radians(), beam.to_radians());
        Ok(SpotLight::new(point.position, axis, point.intensity, cutoff, beam))
    }

    fn directional_light(&self, l: &LightSection) -> Result<PendingDirectional, SceneError> {
        Ok(PendingDirectional {
            direction: self
                .checked(&l.direction, Triple([0.0; 3]), |c| limits::direction(c.0, "direction"))?,
            irradiance: self
                .checked(&l.irradiance, Triple([0.0; 3]), |c| limits::color(c.0, "irradiance"))?,
        })
    }
}
