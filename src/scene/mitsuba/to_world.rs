//! `<transform name="to_world">`: `translate`, `rotate`, `scale`, `matrix` and `lookat`, each
//! applied after the ones before it (the new one multiplies from the left), as Mitsuba does.

use glam::{Mat3, Mat4, Vec3, Vec4};

use super::document::Element;
use super::numbers::{number, numbers, xyz};
use super::ImportError;

pub fn to_world(element: &Element) -> Result<Mat4, ImportError> {
    let mut transform = Mat4::IDENTITY;
    for step in &element.children {
        let matrix = match step.tag.as_str() {
            "translate" => Mat4::from_translation(xyz(step, 0.0)?),
            "scale" => Mat4::from_scale(xyz(step, 1.0)?),
            "rotate" => rotation(step)?,
            "matrix" => matrix(step)?,
            "lookat" => look_at(step)?,
            other => {
                return Err(step.error(format!(
                    "<{other}> is not a transform step (translate, rotate, scale, matrix, lookat)"
                )))
            }
        };
        transform = matrix * transform;
        if !transform.is_finite() {
            return Err(step.error(format!("<{}> overflows the transform's single precision", step.tag)));
        }
    }
    Ok(transform)
}

fn rotation(step: &Element) -> Result<Mat4, ImportError> {
    let axis = xyz(step, 0.0)?;
    let angle = number(step, step.attribute("angle").ok_or_else(|| step.error("<rotate> needs an angle"))?)?;
    if axis.length_squared() == 0.0 {
        return Err(step.error("<rotate> needs a non-zero axis"));
    }
    Ok(Mat4::from_mat3(rodrigues(axis, angle.to_radians())))
}

/// cos θ I + (1 − cos θ) a aᵀ + sin θ [a]×, with the axis as given: Mitsuba does not normalise
/// it, so an axis longer than 1 also scales and shears.
fn rodrigues(axis: Vec3, radians: f64) -> Mat3 {
    let (sin, cos) = radians.sin_cos();
    let a = axis.as_dvec3();
    let outer = glam::DMat3::from_cols(a * a.x, a * a.y, a * a.z);
    let cross = glam::DMat3::from_cols(
        glam::DVec3::new(0.0, a.z, -a.y),
        glam::DVec3::new(-a.z, 0.0, a.x),
        glam::DVec3::new(a.y, -a.x, 0.0),
    );
    (glam::DMat3::from_diagonal(glam::DVec3::splat(cos)) + outer * (1.0 - cos) + cross * sin).as_mat3()
}

fn matrix(step: &Element) -> Result<Mat4, ImportError> {
    let text = step.attribute("value").ok_or_else(|| step.error("<matrix> needs a value"))?;
    let values: Vec<f32> = numbers(step, text)?.into_iter().map(|v| v as f32).collect();
    match values.len() {
        16 => Ok(Mat4::from_cols_array(values.as_slice().try_into().expect("16 values")).transpose()),
        9 => Ok(Mat4::from_mat3(
            Mat3::from_cols_array(values.as_slice().try_into().expect("9 values")).transpose(),
        )),
        count => Err(step.error(format!("<matrix> has {count} values, not 16 (row by row) or 9"))),
    }
}

fn look_at(step: &Element) -> Result<Mat4, ImportError> {
    let point = |name: &str| -> Result<Vec3, ImportError> {
        let text = step.attribute(name).ok_or_else(|| step.error(format!("<lookat> needs {name}")))?;
        match numbers(step, text)?.as_slice() {
            [x, y, z] => Ok(Vec3::new(*x as f32, *y as f32, *z as f32)),
            _ => Err(step.error(format!("{name} {text:?} is not three numbers"))),
        }
    };
    let (origin, target) = (point("origin")?, point("target")?);
    let up = if step.attribute("up").is_some() { point("up")? } else { Vec3::Y };
    if !(target - origin).is_finite() {
        return Err(step.error("<lookat>: target − origin overflows single precision"));
    }
    let direction = (target - origin).normalize_or_zero();
    let left = up.cross(direction).normalize_or_zero();
    if direction == Vec3::ZERO || left == Vec3::ZERO {
        return Err(step.error("<lookat>: target equals origin, or up is along the view direction"));
    }
    let new_up = direction.cross(left);
    Ok(Mat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        direction.extend(0.0),
        Vec4::new(origin.x, origin.y, origin.z, 1.0),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `mi.ScalarTransform4f().rotate(axis, 30).matrix` in Mitsuba 3.9.1, row by row.
    #[test]
    fn rotations_are_mitsubas_for_any_axis_length() {
        let cases = [
            (Vec3::new(0.0, 1.0, 1.0), [[0.866025, -0.5, 0.5], [0.5, 1.0, 0.133975], [-0.5, 0.133975, 1.0]]),
            (
                Vec3::new(0.0, 1.0, 1.0).normalize(),
                [
                    [0.866025, -0.353553, 0.353553],
                    [0.353553, 0.933013, 0.0669873],
                    [-0.353553, 0.0669873, 0.933013],
                ],
            ),
        ];
        for (axis, rows) in cases {
            let matrix = rodrigues(axis, 30f64.to_radians());
            for (row, expected) in rows.iter().enumerate() {
                let got = matrix.row(row);
                assert!(
                    (got - Vec3::from_array(*expected)).abs().max_element() < 1e-5,
                    "{axis} row {row}: {got}"
                );
            }
        }
    }
}
