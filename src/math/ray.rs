//! Rays and the hits a tracer returns for them.

use glam::Vec3;

/// A ray segment `origin + t * direction` for `t` in `[tnear, tfar]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub direction: Vec3,
    pub tnear: f32,
    pub tfar: f32,
}

impl Ray {
    /// A ray from `origin` to infinity.
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        Self::segment(origin, direction, 0.0, f32::INFINITY)
    }

    pub fn segment(origin: Vec3, direction: Vec3, tnear: f32, tfar: f32) -> Self {
        Ray { origin, direction, tnear, tfar }
    }

    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }
}

/// Index of a geometry within its scene, in the order it was added.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GeometryId(pub u32);

/// The closest intersection found along a ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub geometry: GeometryId,
    /// Triangle or sphere index within the geometry.
    pub primitive: u32,
    /// Barycentric coordinates: the hit is (1 − u − v)·v0 + u·v1 + v·v2 on a triangle.
    pub u: f32,
    pub v: f32,
    /// Unit geometric normal; on triangles it faces the side where the winding is counter-clockwise.
    /// For a hit inside an instance it is in the instanced scene's own (object) space.
    pub geometric_normal: Vec3,
    /// The instance the hit is in, when it is in one; `geometry` then names a geometry of the
    /// instanced scene.
    pub instance: Option<GeometryId>,
}
