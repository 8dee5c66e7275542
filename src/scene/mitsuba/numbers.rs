//! Numbers in attribute text: one, or several separated by commas and/or white space.

use glam::Vec3;

use super::document::Element;
use super::ImportError;

pub fn number(element: &Element, text: &str) -> Result<f64, ImportError> {
    match text.trim().parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value),
        _ => Err(element.error(format!("{text:?} is not a finite number"))),
    }
}

/// Numbers separated by commas and/or white space.
pub fn numbers(element: &Element, text: &str) -> Result<Vec<f64>, ImportError> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|w| !w.is_empty())
        .map(|w| number(element, w))
        .collect()
}

/// `value="x y z"` (one number for all three) or `x`, `y`, `z` attributes, missing ones `default`.
pub fn xyz(step: &Element, default: f64) -> Result<Vec3, ImportError> {
    if let Some(text) = step.attribute("value") {
        return match numbers(step, text)?.as_slice() {
            [all] => Ok(Vec3::splat(*all as f32)),
            [x, y, z] => Ok(Vec3::new(*x as f32, *y as f32, *z as f32)),
            _ => Err(step.error(format!("{text:?} is not one or three numbers"))),
        };
    }
    let axis = |name: &str| step.attribute(name).map_or(Ok(default), |t| number(step, t));
    Ok(Vec3::new(axis("x")? as f32, axis("y")? as f32, axis("z")? as f32))
}
