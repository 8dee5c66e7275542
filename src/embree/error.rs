//! Errors from Embree and from the checks made before Embree sees the data.

/// Beyond this magnitude Embree's own ray checks fail (its `FLT_LARGE` is 1.844e18) and it aborts.
pub const MAX_EMBREE_COORDINATE: f32 = 1e18;

/// What went wrong while creating a device, building geometry or committing a scene.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EmbreeError {
    #[error("the Embree device config {0:?} contains a NUL byte")]
    ConfigContainsNul(String),
    #[error("Embree {operation} failed ({code}): {message}")]
    Embree { operation: &'static str, code: String, message: String },
    #[error("a triangle mesh needs at least one vertex and one triangle")]
    EmptyMesh,
    #[error("vertex {index} has the position {position:?}; Embree takes finite coordinates within ±{MAX_EMBREE_COORDINATE:e}")]
    PositionOutOfRange { index: usize, position: [f32; 3] },
    #[error("triangle {triangle} uses vertex {vertex}, but the mesh has {vertex_count} vertices")]
    IndexOutOfRange { triangle: usize, vertex: u32, vertex_count: usize },
    #[error("a sphere set needs at least one sphere")]
    NoSpheres,
    #[error("sphere {index} has center {center:?} and radius {radius:?}; both must be within ±{MAX_EMBREE_COORDINATE:e} and the radius positive")]
    InvalidSphere { index: usize, center: [f32; 3], radius: f32 },
    #[error("the instance transform {0:?} must be finite, within ±{MAX_EMBREE_COORDINATE:e}")]
    InvalidTransform([f32; 12]),
    #[error("a scene holds at most {0} geometries")]
    TooManyGeometries(usize),
}
