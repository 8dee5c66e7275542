//! What a ray hit: position, normals and shading frame, material, emitter.

use glam::Vec3;

use super::offset::{offset_origin, sphere_point_error, triangle_point_error};
use super::{Scene, Shape};
use crate::embree::{Hit, Ray};
use crate::frame::Frame;

/// A point on a surface with everything shading needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    pub position: Vec3,
    /// Unit geometric normal (front side for emitters, as wound).
    pub geometric_normal: Vec3,
    /// Bound on the rounding error of `position`, per coordinate.
    pub error: Vec3,
    /// Shading frame; its normal is on the same side as the geometric normal.
    pub shading: Frame,
    pub material: Option<usize>,
    pub emitter: Option<usize>,
}

/// An emitter a ray reached, where, and how far along the ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmitterHit {
    pub emitter: usize,
    pub position: Vec3,
    pub distance: f32,
}

impl Scene {
    /// The first emitter along `ray`, from the emitters' own scene: the light-sampling pdf
    /// needs no shading frame. Whether the rest of the scene hides it is the caller's to test.
    pub fn first_emitter(&self, ray: &Ray, hit: Option<Hit>) -> Option<EmitterHit> {
        let hit = hit?;
        let shape = *self.emitter_accel.as_ref()?.shapes.get(hit.geometry.0 as usize)?;
        let emitter = match &self.shapes[shape] {
            Shape::Mesh(mesh) => mesh.first_emitter? + hit.primitive as usize,
            Shape::Spheres(spheres) => spheres.first_emitter + hit.primitive as usize,
        };
        Some(EmitterHit { emitter, position: self.hit_position(shape, ray, &hit).0, distance: hit.t })
    }

    /// Where `hit` on `shape` lies, and the bound on its error: from the barycentrics on
    /// triangles (accurate to the vertices' precision, unlike ray.at(t)), projected onto spheres.
    fn hit_position(&self, shape: usize, ray: &Ray, hit: &Hit) -> (Vec3, Vec3) {
        match &self.shapes[shape] {
            Shape::Mesh(shape) => {
                let vertices = shape.mesh.triangle(hit.primitive as usize);
                let barycentrics = [1.0 - hit.u - hit.v, hit.u, hit.v];
                let [p0, p1, p2] = vertices;
                let position = barycentrics[0] * p0 + barycentrics[1] * p1 + barycentrics[2] * p2;
                (position, triangle_point_error(vertices, barycentrics))
            }
            Shape::Spheres(shape) => {
                let sphere = shape.spheres[hit.primitive as usize];
                let position = sphere.center + sphere.radius * (ray.at(hit.t) - sphere.center).normalize();
                (position, sphere_point_error(position))
            }
        }
    }

    pub fn surface(&self, ray: &Ray, hit: &Hit) -> SurfacePoint {
        let (position, error) = self.hit_position(hit.geometry.0 as usize, ray, hit);
        match &self.shapes[hit.geometry.0 as usize] {
            Shape::Mesh(shape) => {
                let triangle = hit.primitive as usize;
                let (u, v) = (hit.u, hit.v);
                let geometric_normal = hit.geometric_normal;
                let shading_normal = shape
                    .mesh
                    .normals
                    .as_ref()
                    .and_then(|normals| {
                        let [a, b, c] = shape.mesh.triangles[triangle].map(|i| normals[i as usize]);
                        ((1.0 - u - v) * a + u * b + v * c).try_normalize()
                    })
                    .map_or(geometric_normal, |n| n * n.dot(geometric_normal).signum());
                SurfacePoint {
                    position,
                    geometric_normal,
                    error,
                    shading: Frame::from_normal(shading_normal),
                    material: Some(shape.material),
                    emitter: shape.first_emitter.map(|first| first + triangle),
                }
            }
            Shape::Spheres(shape) => {
                let normal = (position - shape.spheres[hit.primitive as usize].center).normalize();
                SurfacePoint {
                    position,
                    geometric_normal: normal,
                    error,
                    shading: Frame::from_normal(normal),
                    material: None,
                    emitter: Some(shape.first_emitter + hit.primitive as usize),
                }
            }
        }
    }

    /// A ray origin just off `point` on the side `direction` points to.
    pub fn spawn_origin(&self, point: &SurfacePoint, direction: Vec3) -> Vec3 {
        offset_origin(point.position, point.error, point.geometric_normal, direction)
    }

    /// A shadow ray from `origin` along `direction`, ending short of the light at `distance`
    /// by its point's error bound (`target_error`) and a 10⁻⁴ share of the distance (an
    /// infinite distance reaches the environment).
    pub fn shadow_ray(&self, origin: Vec3, direction: Vec3, distance: f32, target_error: f32) -> Ray {
        if distance.is_infinite() {
            return Ray::new(origin, direction);
        }
        let short_of_target = 2.0 * target_error + 1e-4 * distance;
        Ray::segment(origin, direction, 0.0, distance - short_of_target)
    }

    /// Radiance from the environment seen along `direction` (zero without one).
    pub fn environment_radiance(&self, direction: Vec3) -> crate::color::Rgb {
        self.environment
            .map_or(crate::color::Rgb::ZERO, |env| self.emitters[env].radiance(Vec3::INFINITY, direction))
    }
}
