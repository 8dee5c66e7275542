//! An orthonormal frame around a normal, for moving directions between world and local space.

use glam::Vec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub tangent: Vec3,
    pub bitangent: Vec3,
    pub normal: Vec3,
}

impl Frame {
    /// Frame with `normal` (unit length) as z; branchless construction of Duff et al. 2017.
    pub fn from_normal(normal: Vec3) -> Self {
        let sign = 1.0f32.copysign(normal.z);
        let a = -1.0 / (sign + normal.z);
        let b = normal.x * normal.y * a;
        Frame {
            tangent: Vec3::new(1.0 + sign * normal.x * normal.x * a, sign * b, -sign * normal.x),
            bitangent: Vec3::new(b, sign + normal.y * normal.y * a, -normal.y),
            normal,
        }
    }

    pub fn to_world(self, local: Vec3) -> Vec3 {
        local.x * self.tangent + local.y * self.bitangent + local.z * self.normal
    }

    pub fn to_local(self, world: Vec3) -> Vec3 {
        Vec3::new(world.dot(self.tangent), world.dot(self.bitangent), world.dot(self.normal))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_orthonormal_for_every_octant() {
        for normal in [Vec3::X, -Vec3::Y, Vec3::Z, -Vec3::Z, Vec3::new(0.3, -0.5, -0.8).normalize()] {
            let frame = Frame::from_normal(normal);
            for (a, b) in
                [(frame.tangent, frame.bitangent), (frame.tangent, normal), (frame.bitangent, normal)]
            {
                assert!(a.dot(b).abs() < 1e-6);
            }
            assert!((frame.tangent.length() - 1.0).abs() < 1e-6);
            assert!((frame.bitangent.length() - 1.0).abs() < 1e-6);
            let v = Vec3::new(0.2, 0.7, -0.4);
            assert!((frame.to_local(frame.to_world(v)) - v).length() < 1e-6);
        }
    }
}
