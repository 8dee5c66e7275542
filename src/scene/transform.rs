//! A transform from the scene file (`[[mesh]]`, `[[instance]]`, `[environment]`): scale,
//! rotate, translate, or a 4 × 4 matrix.

use glam::{Affine3A, Mat3, Mat3A, Mat4, Quat, Vec3, Vec3A, Vec4};

use super::file::{Scale, TransformSection};
use crate::math::limits::MAX_COORDINATE;

/// Below this |determinant| a transform flattens its mesh: its normals cannot be transformed.
const MIN_DETERMINANT: f32 = 1e-12;

/// A transform that cannot place a mesh, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct TransformError(pub String);

/// The object-to-world transform a section describes, checked.
pub fn object_to_world(section: &TransformSection) -> Result<Affine3A, TransformError> {
    let transform = match &section.matrix {
        Some(values) => {
            if section.translate.is_some() || section.rotate.is_some() || section.scale.is_some() {
                return Err(TransformError(
                    "matrix cannot be combined with translate, rotate or scale".into(),
                ));
            }
            from_rows(values)?
        }
        None => {
            let scale = match section.scale {
                None => Vec3::ONE,
                Some(Scale::Uniform(s)) => Vec3::splat(s),
                Some(Scale::PerAxis(s)) => Vec3::from_array(s.0),
            };
            let rotation = match section.rotate {
                None => Quat::IDENTITY,
                Some([x, y, z, degrees]) => {
                    let axis = Vec3::new(x, y, z);
                    let axis = axis.try_normalize().filter(|_| degrees.is_finite());
                    let axis = axis.ok_or(TransformError(format!(
                        "rotate must be a non-zero axis and finite degrees, not {:?}",
                        [x, y, z, degrees]
                    )))?;
                    Quat::from_axis_angle(axis, degrees.to_radians())
                }
            };
            let translation = Vec3::from_array(section.translate.map_or([0.0; 3], |t| t.0));
            Affine3A::from_scale_rotation_translation(scale, rotation, translation)
        }
    };
    check(&transform)?;
    Ok(transform)
}

/// 16 numbers, row by row, the last row 0, 0, 0, 1.
fn from_rows(values: &[f32]) -> Result<Affine3A, TransformError> {
    let rows: [f32; 16] = values
        .try_into()
        .map_err(|_| TransformError(format!("matrix needs 16 numbers, not {}", values.len())))?;
    if rows[12..] != [0.0, 0.0, 0.0, 1.0] {
        return Err(TransformError(format!(
            "the matrix's last row must be 0, 0, 0, 1, not {:?}",
            &rows[12..]
        )));
    }
    let row = |i: usize| Vec4::from_slice(&rows[4 * i..4 * i + 4]);
    Ok(Affine3A::from_mat4(Mat4::from_cols(row(0), row(1), row(2), row(3)).transpose()))
}

fn check(transform: &Affine3A) -> Result<(), TransformError> {
    let values = transform.to_cols_array();
    if !values.iter().all(|v| v.is_finite() && v.abs() <= MAX_COORDINATE) {
        return Err(TransformError(format!(
            "the transform must be finite, within ±{MAX_COORDINATE:e}: {values:?}"
        )));
    }
    let determinant = transform.matrix3.determinant();
    if determinant.abs() < MIN_DETERMINANT || !determinant.is_finite() {
        return Err(TransformError(format!("the transform flattens the mesh (determinant {determinant:e})")));
    }
    Ok(())
}

/// Within this of orthonormal, a transform turns directions without stretching them.
const ROTATION_TOLERANCE: f32 = 1e-4;

/// The rotation (or mirror) a section describes: orthonormal within 1e-4 and without
/// translation, since it turns an environment that no translation can move.
pub fn rotation(section: &TransformSection) -> Result<Mat3, TransformError> {
    let transform = object_to_world(section)?;
    if transform.translation != Vec3A::ZERO {
        return Err(TransformError(
            "an environment's transform cannot translate: it lies at infinity".into(),
        ));
    }
    let linear = Mat3::from(transform.matrix3);
    if !is_rotation(linear) {
        return Err(TransformError(format!(
            "an environment's transform must be a rotation (orthonormal within {ROTATION_TOLERANCE:e}), not a scale or shear"
        )));
    }
    Ok(linear)
}

/// Whether `linear` is orthonormal within 1e-4: a rotation, or a rotation and a mirror.
pub fn is_rotation(linear: Mat3) -> bool {
    let error = (linear.transpose() * linear - Mat3::IDENTITY)
        .to_cols_array()
        .iter()
        .fold(0f32, |m, v| m.max(v.abs()));
    error <= ROTATION_TOLERANCE
}

/// What takes object-space normals to world space: the inverse transpose of the linear part.
pub fn normal_to_world(object_to_world: &Affine3A) -> Mat3A {
    object_to_world.matrix3.inverse().transpose()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::file::Triple;

    fn section(
        translate: Option<[f32; 3]>,
        rotate: Option<[f32; 4]>,
        scale: Option<Scale>,
    ) -> TransformSection {
        TransformSection { translate: translate.map(Triple), rotate, scale, matrix: None }
    }

    #[test]
    fn scale_then_rotate_then_translate_matches_the_matrix_form() {
        let composed = object_to_world(&section(
            Some([1.0, 2.0, 3.0]),
            Some([0.0, 0.0, 1.0, 90.0]),
            Some(Scale::Uniform(2.0)),
        ))
        .unwrap();
        // x → scaled to 2x → rotated to 2y → moved to (1, 4, 3).
        let moved = composed.transform_point3(Vec3::X);
        assert!((moved - Vec3::new(1.0, 4.0, 3.0)).length() < 1e-5, "{moved}");
        let rows = vec![0.0, -2.0, 0.0, 1.0, 2.0, 0.0, 0.0, 2.0, 0.0, 0.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0];
        let matrix = object_to_world(&TransformSection {
            translate: None,
            rotate: None,
            scale: None,
            matrix: Some(rows),
        })
        .unwrap();
        assert!(matrix.abs_diff_eq(composed, 1e-5), "{matrix:?} vs {composed:?}");
    }

    #[test]
    fn normals_stay_perpendicular_under_non_uniform_scale() {
        let transform = object_to_world(&section(
            None,
            Some([1.0, 1.0, 0.0, 30.0]),
            Some(Scale::PerAxis(Triple([3.0, 0.5, 1.0]))),
        ))
        .unwrap();
        let (tangent, normal) = (Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0));
        let dot = transform.transform_vector3(tangent).dot(normal_to_world(&transform).mul_vec3(normal));
        assert!(dot.abs() < 1e-5, "{dot}");
    }

    #[test]
    fn bad_transforms_say_why() {
        let bad = [
            (section(None, None, Some(Scale::Uniform(0.0))), "flattens"),
            (section(None, Some([0.0, 0.0, 0.0, 10.0]), None), "non-zero axis"),
            (section(Some([f32::NAN, 0.0, 0.0]), None, None), "finite"),
            (
                TransformSection { translate: None, rotate: None, scale: None, matrix: Some(vec![1.0; 15]) },
                "16 numbers",
            ),
            (
                TransformSection { translate: None, rotate: None, scale: None, matrix: Some(vec![1.0; 16]) },
                "last row",
            ),
            (
                TransformSection {
                    translate: Some(Triple([0.0; 3])),
                    rotate: None,
                    scale: None,
                    matrix: Some(vec![0.0; 16]),
                },
                "cannot be combined",
            ),
        ];
        for (section, expected) in bad {
            let message = object_to_world(&section).unwrap_err().to_string();
            assert!(message.contains(expected), "{message}");
        }
    }
}
