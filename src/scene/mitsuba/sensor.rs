//! `<sensor>`, its `<film>` and `<sampler>`: the camera, the film and the pixel samples.

use std::fmt::Write;

use glam::{Mat4, Vec3};

use super::document::Element;
use super::scene_text::{at, triple, SceneText};
use super::values::Properties;
use super::ImportError;

/// An `hdrfilm`'s size and, when it renders less than all of it, its crop window.
struct Film {
    width: u32,
    height: u32,
    crop: Option<[u32; 4]>,
    /// `[film]` keys of the pixel filter.
    filter: String,
}

impl SceneText {
    pub(super) fn sensor(&mut self, element: &Element) -> Result<(), ImportError> {
        if element.attribute("type") != Some("perspective") {
            return Err(element.error(format!(
                "{}: not imported (veach's camera is a pinhole: perspective)",
                element.describe()
            )));
        }
        let properties = Properties::of(element)?;
        let (fov, axis) = field_of_view(element, &properties)?;
        let near_clip = properties.number("near_clip", 1e-2)?;
        let far_clip = properties.number("far_clip", 1e4)?;
        if !(near_clip >= 0.0 && far_clip > near_clip) {
            return Err(element.error(format!(
                "near_clip {near_clip} and far_clip {far_clip} must satisfy 0 <= near_clip < far_clip"
            )));
        }
        // A pinhole has no focus: Mitsuba's perspective sensor reads the distance and ignores it.
        properties.number("focus_distance", 0.0)?;
        for offset in ["principal_point_offset_x", "principal_point_offset_y"] {
            if properties.number(offset, 0.0)? != 0.0 {
                return Err(element.error(format!(
                    "{offset}: not imported (veach's image is centred on the view direction)"
                )));
            }
        }
        let to_world = properties.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
        let Film { width, height, crop, filter } = self.film(&properties)?;
        let sample_count = self.sampler(&properties)?;
        properties.all_taken()?;
        let vertical = vertical_fov(fov, &axis, width, height).ok_or_else(|| {
            element.error(format!("fov_axis {axis:?} is not x, y, diagonal, smaller or larger"))
        })?;
        let (eye, target, up) = camera_frame(&to_world).ok_or_else(|| {
            element.error("the sensor's to_world must be a rotation and translation (no mirror, no shear)")
        })?;
        let _ = write!(
            self.camera,
            "{}[camera]\neye = {}\ntarget = {}\nup = {}\nfov = {:?}\nnear_clip = {:?}\nfar_clip = {:?}\n\n[film]\nwidth = {width}\nheight = {height}\n",
            at(element),
            triple(eye),
            triple(target),
            triple(up),
            vertical as f32,
            near_clip as f32,
            far_clip as f32
        );
        if let Some([x, y, w, h]) = crop {
            let _ = writeln!(self.camera, "crop = [{x}, {y}, {w}, {h}]");
        }
        self.camera.push_str(&filter);
        self.spp = sample_count;
        Ok(())
    }

    fn film(&mut self, sensor: &Properties) -> Result<Film, ImportError> {
        let Some(film) = sensor.object(|o| o.tag == "film") else {
            return Ok(Film {
                width: 768,
                height: 576,
                crop: None,
                filter: "filter = \"gaussian\"\n".into(),
            });
        };
        if film.attribute("type") != Some("hdrfilm") {
            return Err(film.error(format!("{}: veach renders Mitsuba's hdrfilm alone", film.describe())));
        }
        let properties = Properties::of(film)?;
        let whole = |name: &str, default: f64, least: f64| match properties.number(name, default)? {
            n if (least..=32768.0).contains(&n) && n.fract() == 0.0 => Ok(n as u32),
            n => Err(film.error(format!("{name} must be a whole number from {least} to 32768, not {n}"))),
        };
        let (width, height) = (whole("width", 768.0, 1.0)?, whole("height", 576.0, 1.0)?);
        let crop = [
            whole("crop_offset_x", 0.0, 0.0)?,
            whole("crop_offset_y", 0.0, 0.0)?,
            whole("crop_width", width as f64, 1.0)?,
            whole("crop_height", height as f64, 1.0)?,
        ];
        let [x, y, w, h] = crop;
        if x + w > width || y + h > height {
            return Err(
                film.error(format!("the crop window {crop:?} reaches outside the {width} x {height} film"))
            );
        }
        // Output formats only: veach writes linear RGB EXR.
        for name in ["pixel_format", "component_format", "file_format"] {
            properties.text(name)?;
        }
        properties.boolean("banner", false)?;
        let filter = self.pixel_filter(film, &properties)?;
        properties.all_taken()?;
        let crop = (crop != [0, 0, width, height]).then_some(crop);
        Ok(Film { width, height, crop, filter })
    }

    /// The film's `rfilter` as `[film]` keys: box, tent (radius 1) or Gaussian (Mitsuba's
    /// default, σ = 0.5).
    fn pixel_filter(&mut self, film: &Element, properties: &Properties) -> Result<String, ImportError> {
        let Some(rfilter) = properties.object(|o| o.tag == "rfilter") else {
            return Ok("filter = \"gaussian\"\n".into());
        };
        let filter = Properties::of(rfilter)?;
        let keys = match rfilter.attribute("type") {
            Some("box") => String::new(),
            Some("tent") => match filter.number("radius", 1.0)? {
                radius if radius > 0.0 && radius <= 16.0 => {
                    format!("filter = \"tent\"\nfilter_radius = {:?}\n", radius as f32)
                }
                radius => {
                    return Err(rfilter.error(format!("radius must be in (0, 16] pixels, not {radius}")))
                }
            },
            Some("gaussian") => match filter.number("stddev", 0.5)? {
                stddev if stddev > 0.0 && stddev <= 16.0 => {
                    format!("filter = \"gaussian\"\nfilter_stddev = {:?}\n", stddev as f32)
                }
                stddev => {
                    return Err(rfilter.error(format!("stddev must be in (0, 16] pixels, not {stddev}")))
                }
            },
            other => {
                let name = other.unwrap_or("with no type");
                self.note(film, format!("reconstruction filter {name} rendered as veach's box filter"));
                return Ok(String::new());
            }
        };
        filter.all_taken()?;
        Ok(keys)
    }

    fn sampler(&mut self, sensor: &Properties) -> Result<u32, ImportError> {
        let Some(sampler) = sensor.object(|o| o.tag == "sampler") else { return Ok(4) };
        let properties = Properties::of(sampler)?;
        let count = properties.number("sample_count", 4.0)?;
        let seed = properties.number("seed", 0.0)?;
        let kind = sampler.attribute("type").unwrap_or("independent");
        properties.boolean("jitter", true)?;
        properties.number("scramble_seed", 0.0)?;
        properties.all_taken()?;
        match kind {
            "independent" => {
                let _ = writeln!(self.render, "sampler = \"independent\"");
            }
            other => self.note(
                sampler,
                format!("sampler {other} has no veach equivalent: veach's default sampler is used"),
            ),
        }
        if !(count >= 1.0 && count <= crate::settings::MAX_SPP as f64 && count.fract() == 0.0) {
            return Err(sampler.error(format!(
                "sample_count must be a whole number from 1 to {}, not {count}",
                crate::settings::MAX_SPP
            )));
        }
        if !(seed >= 0.0 && seed <= u32::MAX as f64 && seed.fract() == 0.0) {
            return Err(
                sampler.error(format!("seed must be a whole number from 0 to {}, not {seed}", u32::MAX))
            );
        }
        let _ = writeln!(self.render, "seed = {}", seed as u32);
        Ok(count as u32)
    }
}

/// The sensor's field of view in degrees and the axis it spans: `fov` along `fov_axis`, or a
/// 35 mm equivalent `focal_length` (Mitsuba's default is 50 mm), which spans the diagonal.
fn field_of_view(element: &Element, properties: &Properties) -> Result<(f64, String), ImportError> {
    let fov = properties.number("fov", f64::NAN)?;
    let focal_length = properties.text("focal_length")?;
    if !fov.is_nan() {
        if focal_length.is_some() {
            return Err(element.error("give either fov or focal_length, not both"));
        }
        if !(fov > 0.0 && fov < 180.0) {
            return Err(element.error(format!("fov must be between 0 and 180 degrees, not {fov}")));
        }
        return Ok((fov, properties.text("fov_axis")?.unwrap_or_else(|| "x".into())));
    }
    let text = focal_length.unwrap_or_else(|| "50mm".into());
    let millimetres = text.trim().strip_suffix("mm").unwrap_or(&text).trim().parse::<f64>();
    match millimetres {
        Ok(length) if length > 0.0 && length.is_finite() => {
            let diagonal = 36f64.hypot(24.0);
            Ok((2.0 * (diagonal / (2.0 * length)).atan().to_degrees(), "diagonal".into()))
        }
        _ => Err(element
            .error(format!("focal_length {text:?} is not a positive length in millimetres (as \"50mm\")"))),
    }
}

/// The vertical field of view of a `fov` along `axis`, in degrees.
fn vertical_fov(fov: f64, axis: &str, width: u32, height: u32) -> Option<f64> {
    let (w, h) = (width as f64, height as f64);
    let tangent = (fov.to_radians() / 2.0).tan();
    let along = match axis {
        "x" => w,
        "y" => h,
        "diagonal" => (w * w + h * h).sqrt(),
        "smaller" => w.min(h),
        "larger" => w.max(h),
        _ => return None,
    };
    Some(2.0 * (tangent * h / along).atan().to_degrees())
}

/// Eye, target and up of a rigid camera transform (camera looks down +z, +y up, +x left).
fn camera_frame(to_world: &Mat4) -> Option<(Vec3, Vec3, Vec3)> {
    let (scale, _, eye) = to_world.to_scale_rotation_translation();
    let rigid = (scale - Vec3::ONE).abs().max_element() < 1e-4 && to_world.determinant() > 0.0;
    let forward = to_world.transform_vector3(Vec3::Z);
    let up = to_world.transform_vector3(Vec3::Y);
    let orthogonal = forward.dot(up).abs() < 1e-4;
    (rigid && orthogonal).then(|| (eye, eye + forward.normalize(), up.normalize()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fov_axis_becomes_the_vertical_fov() {
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
        assert!(close(vertical_fov(40.0, "y", 300, 200).unwrap(), 40.0));
        // tan(v/2) = tan(x/2) · h / w.
        let from_x = vertical_fov(60.0, "x", 300, 200).unwrap();
        assert!(close((from_x.to_radians() / 2.0).tan(), (30f64).to_radians().tan() * 200.0 / 300.0));
        assert!(close(vertical_fov(60.0, "smaller", 300, 200).unwrap(), 60.0));
        assert!(close(vertical_fov(60.0, "larger", 300, 200).unwrap(), from_x));
        let diagonal = vertical_fov(60.0, "diagonal", 300, 400).unwrap();
        assert!(close((diagonal.to_radians() / 2.0).tan(), (30f64).to_radians().tan() * 400.0 / 500.0));
        assert!(vertical_fov(60.0, "z", 1, 1).is_none());
    }

    /// Mitsuba 3.9.1's x_fov for these films and focal lengths (`mi.traverse(sensor)['x_fov']`).
    #[test]
    fn focal_lengths_span_the_diagonal_as_mitsuba_converts_them() {
        let cases = [
            (None, 300, 200, 39.59775161743164),
            (None, 200, 300, 26.991466522216797),
            (None, 100, 100, 34.022056579589844),
            (Some("35mm"), 300, 200, 54.43222427368164),
            (Some("35 mm"), 200, 300, 37.84928894042969),
            (Some("28"), 300, 200, 65.47045135498047),
        ];
        for (focal_length, width, height, mitsuba_x_fov) in cases {
            let element =
                sensor(focal_length.map(|f| property("string", "focal_length", f)).into_iter().collect());
            let properties = Properties::of(&element).unwrap();
            let (fov, axis) = field_of_view(&element, &properties).unwrap();
            let vertical = vertical_fov(fov, &axis, width, height).unwrap();
            let x_fov = vertical_fov_to_x(vertical, width, height);
            assert!((x_fov - mitsuba_x_fov).abs() < 1e-4, "{focal_length:?} {width}x{height}: {x_fov}");
        }
        let both = vec![property("float", "fov", "40"), property("string", "focal_length", "35mm")];
        for bad in [
            vec![property("string", "focal_length", "abc")],
            vec![property("string", "focal_length", "-5mm")],
            both,
        ] {
            let element = sensor(bad);
            assert!(
                field_of_view(&element, &Properties::of(&element).unwrap()).is_err(),
                "{:?}",
                element.children
            );
        }
    }

    fn element(tag: &str, attributes: &[(&str, &str)], children: Vec<Element>) -> Element {
        let attributes = attributes.iter().map(|&(k, v)| (k.to_string(), v.to_string())).collect();
        Element { tag: tag.into(), attributes, children, file: "scene.xml".into(), line: 1, position: 0 }
    }

    fn property(tag: &str, name: &str, value: &str) -> Element {
        element(tag, &[("name", name), ("value", value)], Vec::new())
    }

    fn sensor(properties: Vec<Element>) -> Element {
        element("sensor", &[("type", "perspective")], properties)
    }

    /// The horizontal field of view of a vertical one, in degrees.
    fn vertical_fov_to_x(vertical: f64, width: u32, height: u32) -> f64 {
        2.0 * ((vertical.to_radians() / 2.0).tan() * width as f64 / height as f64).atan().to_degrees()
    }
}
