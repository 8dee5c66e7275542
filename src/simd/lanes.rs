//! Vectors of `pulp::Simd` lanes for the vector stages: three coordinates at a time (`V3`),
//! whole loads and stores, and the few operations whose rounding must match glam's and
//! f32's, so that a vector stage gives each lane the bits of its scalar code.

use glam::Vec3;
use pulp::Simd;

/// A whole vector from `field` at `start` (pulp's partial loads call a masked-load routine).
#[inline(always)]
pub fn load<S: Simd>(_simd: S, field: &[f32], start: usize) -> S::f32s {
    S::as_simd_f32s(&field[start..start + S::F32_LANES]).0[0]
}

#[inline(always)]
pub fn store<S: Simd>(_simd: S, field: &mut [f32], start: usize, values: S::f32s) {
    S::as_mut_simd_f32s(&mut field[start..start + S::F32_LANES]).0[0] = values;
}

/// A vector of each coordinate.
#[derive(Clone, Copy)]
pub struct V3<F> {
    pub x: F,
    pub y: F,
    pub z: F,
}

impl<F: Copy> V3<F> {
    /// `v` in every lane.
    #[inline(always)]
    pub fn splat<S: Simd<f32s = F>>(simd: S, v: Vec3) -> Self {
        V3 { x: simd.splat_f32s(v.x), y: simd.splat_f32s(v.y), z: simd.splat_f32s(v.z) }
    }

    #[inline(always)]
    pub fn add<S: Simd<f32s = F>>(self, simd: S, o: Self) -> Self {
        V3 { x: simd.add_f32s(self.x, o.x), y: simd.add_f32s(self.y, o.y), z: simd.add_f32s(self.z, o.z) }
    }

    #[inline(always)]
    pub fn sub<S: Simd<f32s = F>>(self, simd: S, o: Self) -> Self {
        V3 { x: simd.sub_f32s(self.x, o.x), y: simd.sub_f32s(self.y, o.y), z: simd.sub_f32s(self.z, o.z) }
    }

    /// s times each coordinate, as glam's `f32 * Vec3`.
    #[inline(always)]
    pub fn scale<S: Simd<f32s = F>>(self, simd: S, s: F) -> Self {
        V3 { x: simd.mul_f32s(s, self.x), y: simd.mul_f32s(s, self.y), z: simd.mul_f32s(s, self.z) }
    }

    #[inline(always)]
    pub fn abs<S: Simd<f32s = F>>(self, simd: S) -> Self {
        V3 { x: simd.abs_f32s(self.x), y: simd.abs_f32s(self.y), z: simd.abs_f32s(self.z) }
    }

    /// (x x' + y y') + z z', as glam's `dot`.
    #[inline(always)]
    pub fn dot<S: Simd<f32s = F>>(self, simd: S, o: Self) -> F {
        let xy = simd.add_f32s(simd.mul_f32s(self.x, o.x), simd.mul_f32s(self.y, o.y));
        simd.add_f32s(xy, simd.mul_f32s(self.z, o.z))
    }

    /// As glam's `cross`.
    #[inline(always)]
    pub fn cross<S: Simd<f32s = F>>(self, simd: S, o: Self) -> Self {
        V3 {
            x: difference_of_products(simd, self.y, o.z, o.y, self.z),
            y: difference_of_products(simd, self.z, o.x, o.z, self.x),
            z: difference_of_products(simd, self.x, o.y, o.x, self.y),
        }
    }

    #[inline(always)]
    pub fn select<S: Simd<f32s = F>>(simd: S, mask: S::m32s, yes: Self, no: Self) -> Self {
        V3 {
            x: simd.select_f32s(mask, yes.x, no.x),
            y: simd.select_f32s(mask, yes.y, no.y),
            z: simd.select_f32s(mask, yes.z, no.z),
        }
    }
}

/// a b − c d, rounded as glam's `cross` rounds it.
#[inline(always)]
pub fn difference_of_products<S: Simd>(simd: S, a: S::f32s, b: S::f32s, c: S::f32s, d: S::f32s) -> S::f32s {
    simd.sub_f32s(simd.mul_f32s(a, b), simd.mul_f32s(c, d))
}

/// −x, by its sign bit.
#[inline(always)]
pub fn negated<S: Simd>(simd: S, x: S::f32s) -> S::f32s {
    simd.xor_f32s(x, simd.splat_f32s(-0.0))
}

/// 1 with the sign of x, as `1.0f32.copysign(x)`.
#[inline(always)]
pub fn one_signed_as<S: Simd>(simd: S, x: S::f32s) -> S::f32s {
    simd.or_f32s(simd.and_f32s(x, simd.splat_f32s(-0.0)), simd.splat_f32s(1.0))
}

/// `a > b ? a : b`, as glam's `max_element` compares.
#[inline(always)]
pub fn greater<S: Simd>(simd: S, a: S::f32s, b: S::f32s) -> S::f32s {
    simd.select_f32s(simd.greater_than_f32s(a, b), a, b)
}
