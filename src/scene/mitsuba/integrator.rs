//! `<integrator>`: direct illumination as `[render]` sample counts and method.

use std::fmt::Write;

use super::document::Element;
use super::import::ImportOptions;
use super::scene_text::{at, SceneText};
use super::values::Properties;
use super::ImportError;

impl SceneText {
    pub(super) fn integrator(
        &mut self,
        element: &Element,
        options: &ImportOptions,
    ) -> Result<(), ImportError> {
        if let Some(kind @ ("aov" | "moment")) = element.attribute("type") {
            return self.wrapped_integrator(element, kind, options);
        }
        let properties = Properties::of(element)?;
        let (light, bsdf) = match element.attribute("type") {
            Some("direct") => {
                let shading = properties.number("shading_samples", 1.0)?;
                (properties.number("emitter_samples", shading)?, properties.number("bsdf_samples", shading)?)
            }
            Some("path") => {
                let depth = properties.number("max_depth", -1.0)?;
                properties.number("rr_depth", 5.0)?;
                match depth {
                    2.0 => {}
                    _ if options.direct_only && !(0.0..=2.0).contains(&depth) => {
                        self.note(element, format!("path tracing with max_depth {depth} rendered as its direct illumination (--direct-only)"));
                        self.direct_only = true;
                    }
                    _ if !(0.0..=2.0).contains(&depth) => {
                        return Err(element.error(format!("<integrator type=\"path\"> with max_depth {depth}: veach renders direct illumination (max_depth 2); --direct-only renders this scene's direct illumination")))
                    }
                    _ => {
                        let image = if depth == 0.0 { "renders black" } else { "shows emitters alone" };
                        return Err(element.error(format!("<integrator type=\"path\"> with max_depth {depth} {image} in Mitsuba; veach always renders the direct illumination")));
                    }
                }
                (1.0, 1.0)
            }
            _ => {
                return Err(element.error(format!(
                    "{}: not imported (veach renders direct illumination: direct, or path with max_depth 2)",
                    element.describe()
                )))
            }
        };
        let hide_emitters = properties.boolean("hide_emitters", false)?;
        properties.all_taken()?;
        let count = |n: f64, what: &str| match n {
            n if (0.0..=1024.0).contains(&n) && n.fract() == 0.0 => Ok(n as u32),
            _ => Err(element.error(format!("{what} must be a whole number from 0 to 1024, not {n}"))),
        };
        let (light, bsdf) = (count(light, "emitter_samples")?, count(bsdf, "bsdf_samples")?);
        let method = match (light, bsdf) {
            (0, 0) => return Err(element.error("emitter_samples and bsdf_samples are both 0")),
            (_, 0) => "light",
            (0, _) => "bsdf",
            _ => "mis",
        };
        let (light, bsdf) = (light.max(1), bsdf.max(1));
        let _ = write!(self.render, "{}method = \"{method}\"\nheuristic = \"power\"\nlight_samples = {light}\nbsdf_samples = {bsdf}\n", at(element));
        if hide_emitters {
            let _ = writeln!(self.render, "hide_emitters = true");
        }
        Ok(())
    }

    /// `aov` and `moment` add channels (depths, normals, second moments) beside the image of the
    /// integrator they hold: veach renders that image alone.
    fn wrapped_integrator(
        &mut self,
        element: &Element,
        kind: &str,
        options: &ImportOptions,
    ) -> Result<(), ImportError> {
        let inner: Vec<&Element> = element.children.iter().filter(|c| c.tag == "integrator").collect();
        let [image] = inner.as_slice() else {
            return Err(element.error(format!(
                "<integrator type=\"{kind}\"> holding {} integrators: veach renders the image of exactly one",
                inner.len()
            )));
        };
        let properties = Properties::of(element)?;
        if kind == "aov" {
            properties.text("aovs")?;
        }
        properties.object(|o| o.tag == "integrator");
        properties.all_taken()?;
        let extra = if kind == "aov" { "its AOV channels" } else { "its second moments" };
        self.note(
            element,
            format!(
                "<integrator type=\"{kind}\"> rendered as the integrator it holds; {extra} are not written"
            ),
        );
        self.integrator(image, options)
    }
}
