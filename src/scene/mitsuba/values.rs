//! The named properties of a Mitsuba object (`<float name="alpha" value="0.1"/>` and the like),
//! read once and taken by name, so that a property nobody took can be refused.

use std::cell::Cell;
use std::collections::HashMap;

use glam::{Mat4, Vec3};

use super::document::Element;
use super::numbers::{number, numbers, xyz};
use super::spectra::{spectrum_to_rgb, SpectrumKind};
use super::to_world::to_world;
use super::ImportError;

#[derive(Debug, Clone)]
pub enum Value {
    Number(f64),
    Boolean(bool),
    Text(String),
    /// `rgb`, or `spectrum` with one value.
    Color(Vec3),
    /// `spectrum` as wavelength:value pairs, wavelengths increasing.
    Spectrum {
        wavelengths: Vec<f64>,
        values: Vec<f64>,
    },
    /// `point` or `vector`.
    Triple(Vec3),
    Transform(Mat4),
}

/// An object's properties and its nested objects, each taken at most once.
pub struct Properties<'a> {
    pub element: &'a Element,
    values: Vec<(&'a Element, Value, Cell<bool>)>,
    objects: Vec<(&'a Element, Cell<bool>)>,
}

const OBJECT_TAGS: [&str; 9] =
    ["bsdf", "emitter", "shape", "sensor", "film", "sampler", "rfilter", "texture", "integrator"];

impl<'a> Properties<'a> {
    pub fn of(element: &'a Element) -> Result<Self, ImportError> {
        let (mut values, mut objects) = (Vec::new(), Vec::new());
        let mut lines_by_name: HashMap<&str, usize> = HashMap::new();
        for child in &element.children {
            if OBJECT_TAGS.contains(&child.tag.as_str()) || child.tag == "ref" {
                objects.push((child, Cell::new(false)));
                continue;
            }
            if let Some(name) = child.attribute("name") {
                if let Some(first) = lines_by_name.insert(name, child.line) {
                    let message =
                        format!("{name} is given twice (first at line {first}), which Mitsuba refuses");
                    return Err(child.error(message));
                }
            }
            values.push((child, value(child)?, Cell::new(false)));
        }
        Ok(Properties { element, values, objects })
    }

    /// The first nested object that is `wanted`, taken.
    pub fn object(&self, wanted: impl Fn(&Element) -> bool) -> Option<&'a Element> {
        let (object, taken) = self.objects.iter().find(|(o, taken)| !taken.get() && wanted(o))?;
        taken.set(true);
        Some(object)
    }

    fn take(&self, name: &str) -> Option<(&'a Element, &Value)> {
        let (element, value, taken) =
            self.values.iter().find(|(e, _, _)| e.attribute("name") == Some(name))?;
        taken.set(true);
        Some((element, value))
    }

    pub fn number(&self, name: &str, default: f64) -> Result<f64, ImportError> {
        match self.take(name) {
            None => Ok(default),
            Some((_, Value::Number(number))) => Ok(*number),
            Some((element, _)) => Err(element.error(format!("{name} must be a number"))),
        }
    }

    pub fn boolean(&self, name: &str, default: bool) -> Result<bool, ImportError> {
        match self.take(name) {
            None => Ok(default),
            Some((_, Value::Boolean(value))) => Ok(*value),
            Some((element, _)) => Err(element.error(format!("{name} must be a boolean"))),
        }
    }

    /// Whether the object sets `name` at all (taking nothing).
    pub fn has(&self, name: &str) -> bool {
        self.values.iter().any(|(e, _, _)| e.attribute("name") == Some(name))
    }

    pub fn text(&self, name: &str) -> Result<Option<String>, ImportError> {
        match self.take(name) {
            None => Ok(None),
            Some((_, Value::Text(text))) => Ok(Some(text.clone())),
            Some((element, _)) => Err(element.error(format!("{name} must be a string"))),
        }
    }

    /// The texture given for `name` (in place or by `<ref>`), taken.
    pub fn texture(&self, name: &str) -> Option<&'a Element> {
        self.object(|o| o.attribute("name") == Some(name) && (o.tag == "texture" || o.tag == "ref"))
    }

    /// An `rgb`, a one-value `spectrum` or a number (grey); a texture is refused.
    pub fn color(&self, name: &str, default: Vec3) -> Result<Vec3, ImportError> {
        // Mitsuba reads a spectrum inside an emitter as light, any other as a reflectance.
        let kind = match self.element.tag.as_str() {
            "emitter" => SpectrumKind::Unbounded,
            _ => SpectrumKind::Reflectance,
        };
        self.color_as(name, default, kind)
    }

    /// A colour whose spectrum is read as `kind` (a conductor's η and k are unbounded).
    pub fn color_as(&self, name: &str, default: Vec3, kind: SpectrumKind) -> Result<Vec3, ImportError> {
        // A texture given in place, or by reference.
        if let Some((texture, _)) = self.objects.iter().find(|(o, _)| o.attribute("name") == Some(name)) {
            let message = format!(
                "{} as {name}: not imported here (veach textures colours of BSDFs)",
                texture.describe()
            );
            return Err(texture.error(message));
        }
        match self.take(name) {
            None => Ok(default),
            Some((_, Value::Color(color))) => Ok(*color),
            Some((element, Value::Spectrum { wavelengths, values })) => {
                spectrum_to_rgb(wavelengths, values, kind)
                    .ok_or_else(|| element.error(format!("the spectrum {name} overflows as a colour")))
            }
            Some((_, Value::Number(number))) => Ok(Vec3::splat(*number as f32)),
            Some((element, _)) => Err(element.error(format!("{name} must be a color"))),
        }
    }

    pub fn triple(&self, name: &str) -> Result<Option<Vec3>, ImportError> {
        match self.take(name) {
            None => Ok(None),
            Some((_, Value::Triple(triple))) => Ok(Some(*triple)),
            Some((element, _)) => Err(element.error(format!("{name} must be a point or vector"))),
        }
    }

    pub fn transform(&self, name: &str) -> Result<Option<Mat4>, ImportError> {
        match self.take(name) {
            None => Ok(None),
            Some((_, Value::Transform(matrix))) => Ok(Some(*matrix)),
            Some((element, _)) => Err(element.error(format!("{name} must be a transform"))),
        }
    }

    /// Refuses the first property or nested object nobody took: it would change the image, and
    /// veach cannot.
    pub fn all_taken(&self) -> Result<(), ImportError> {
        if let Some((object, _)) = self.objects.iter().find(|(_, taken)| !taken.get()) {
            let message = format!(
                "{} inside {}: not imported (veach has no equivalent)",
                object.describe(),
                self.element.describe()
            );
            return Err(object.error(message));
        }
        match self.values.iter().find(|(_, _, taken)| !taken.get()) {
            Some((element, _, _)) => Err(element.error(format!(
                "{} of {}: not imported (veach has no equivalent)",
                element.attribute("name").unwrap_or("a property"),
                self.element.describe()
            ))),
            None => Ok(()),
        }
    }
}

fn value(element: &Element) -> Result<Value, ImportError> {
    let text = |name: &str| {
        element
            .attribute(name)
            .ok_or_else(|| element.error(format!("<{}> needs a {name} attribute", element.tag)))
    };
    Ok(match element.tag.as_str() {
        "float" | "integer" => Value::Number(number(element, text("value")?)?),
        // Mitsuba compares without case: "False" is false.
        "boolean" => match text("value")? {
            value if value.eq_ignore_ascii_case("true") => Value::Boolean(true),
            value if value.eq_ignore_ascii_case("false") => Value::Boolean(false),
            other => return Err(element.error(format!("boolean {other:?} is neither true nor false"))),
        },
        "string" => Value::Text(text("value")?.to_string()),
        "rgb" => Value::Color(color(element, text("value")?)?),
        "spectrum" => spectrum(element, text("value")?)?,
        "point" | "vector" => Value::Triple(xyz(element, 0.0)?),
        "transform" => Value::Transform(to_world(element)?),
        other => return Err(element.error(format!("<{other}> is not a Mitsuba 3 property veach reads"))),
    })
}

/// One value (grey) or wavelength:value pairs in increasing wavelength.
fn spectrum(element: &Element, text: &str) -> Result<Value, ImportError> {
    if !text.contains(':') {
        return match numbers(element, text)?.as_slice() {
            [grey] => Ok(Value::Color(Vec3::splat(*grey as f32))),
            _ => Err(element.error(format!("spectrum {text:?}: give one value or wavelength:value pairs"))),
        };
    }
    let (mut wavelengths, mut values) = (Vec::new(), Vec::new());
    for pair in text.split(|c: char| c == ',' || c.is_whitespace()).filter(|w| !w.is_empty()) {
        let Some((wavelength, value)) = pair.split_once(':') else {
            return Err(element.error(format!("spectrum entry {pair:?} is not wavelength:value")));
        };
        let wavelength = number(element, wavelength)?;
        if wavelengths.last().is_some_and(|&last| wavelength <= last) {
            return Err(element.error(format!("spectrum wavelength {wavelength} does not increase")));
        }
        wavelengths.push(wavelength);
        values.push(number(element, value)?);
    }
    if wavelengths.len() < 2 {
        return Err(element.error(format!("spectrum {text:?} needs at least two wavelength:value pairs")));
    }
    Ok(Value::Spectrum { wavelengths, values })
}

fn color(element: &Element, text: &str) -> Result<Vec3, ImportError> {
    match numbers(element, text)?.as_slice() {
        [grey] => Ok(Vec3::splat(*grey as f32)),
        [r, g, b] => Ok(Vec3::new(*r as f32, *g as f32, *b as f32)),
        _ => Err(element.error(format!("rgb {text:?} is not one or three numbers"))),
    }
}
