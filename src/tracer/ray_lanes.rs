//! A chunk of rays as lane arrays, for the shapes the tracer tests itself in vector lanes.

use pulp::Simd;

use crate::math::ray::Ray;
use crate::simd::lanes::{load, V3};

/// Rays gathered at once: the widest level's lanes.
pub(super) const CHUNK: usize = 16;

/// Lanes past the chunk's rays hold rays that hit nothing (an empty interval).
pub(super) struct RayLanes {
    origin: [[f32; CHUNK]; 3],
    direction: [[f32; CHUNK]; 3],
    tnear: [f32; CHUNK],
    tfar: [f32; CHUNK],
}

impl RayLanes {
    #[inline(always)]
    pub(super) fn new() -> Self {
        RayLanes {
            origin: [[0.0; CHUNK]; 3],
            direction: [[0.0; CHUNK]; 3],
            tnear: [f32::INFINITY; CHUNK],
            tfar: [0.0; CHUNK],
        }
    }

    /// The rays of `chunk` into the first lanes; the rest find nothing.
    #[inline(always)]
    pub(super) fn gather(&mut self, chunk: &[Ray]) {
        for (lane, ray) in chunk.iter().enumerate() {
            for axis in 0..3 {
                self.origin[axis][lane] = ray.origin[axis];
                self.direction[axis][lane] = ray.direction[axis];
            }
            (self.tnear[lane], self.tfar[lane]) = (ray.tnear, ray.tfar);
        }
        for lane in chunk.len()..CHUNK {
            (self.tnear[lane], self.tfar[lane]) = (f32::INFINITY, 0.0);
        }
    }

    #[inline(always)]
    pub(super) fn origin<S: Simd>(&self, simd: S) -> V3<S::f32s> {
        load_v3(simd, &self.origin)
    }

    #[inline(always)]
    pub(super) fn direction<S: Simd>(&self, simd: S) -> V3<S::f32s> {
        load_v3(simd, &self.direction)
    }

    #[inline(always)]
    pub(super) fn tnear<S: Simd>(&self, simd: S) -> S::f32s {
        load(simd, &self.tnear, 0)
    }

    #[inline(always)]
    pub(super) fn tfar<S: Simd>(&self, simd: S) -> S::f32s {
        load(simd, &self.tfar, 0)
    }
}

#[inline(always)]
fn load_v3<S: Simd>(simd: S, [x, y, z]: &[[f32; CHUNK]; 3]) -> V3<S::f32s> {
    V3 { x: load(simd, x, 0), y: load(simd, y, 0), z: load(simd, z, 0) }
}
