//! What one technique's draw gives the light or the BSDF it samples: the values, and which of
//! them a choice (of emitter or lobe) shares with the point or direction.

use glam::Vec2;

/// One technique draw's values as the sampler gives them: three independent numbers, or one
/// Sobol pair that the choice and the point (or direction and lobe) share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TechniqueValues {
    Three([f32; 3]),
    Pair(Vec2),
}

impl TechniqueValues {
    /// Independent numbers draw the choice and then the point; Sobol points take both from one pair.
    #[inline(always)]
    pub fn light(self) -> LightValues {
        match self {
            TechniqueValues::Three([select, x, y]) => {
                LightValues { select, point: PointValues::Drawn(Vec2::new(x, y)) }
            }
            TechniqueValues::Pair(pair) => {
                LightValues { select: pair.x, point: PointValues::SharedWithChoice { y: pair.y } }
            }
        }
    }

    /// As for lights: independent numbers draw the direction and then the lobe.
    #[inline(always)]
    pub fn bsdf(self) -> BsdfValues {
        match self {
            TechniqueValues::Three([x, y, lobe]) => {
                BsdfValues { direction: Vec2::new(x, y), lobe: LobeValue::Drawn(lobe) }
            }
            TechniqueValues::Pair(direction) => {
                BsdfValues { direction, lobe: LobeValue::SharedWithDirection }
            }
        }
    }
}

/// A light sample's values: the emitter choice, then the point on the chosen emitter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightValues {
    pub select: f32,
    pub point: PointValues,
}

impl LightValues {
    /// The point's 2D value once the choice has fallen `remapped` of the way through its
    /// emitter's share.
    #[inline(always)]
    pub fn point_after(self, remapped: f32) -> Vec2 {
        match self.point {
            PointValues::Drawn(u) => u,
            PointValues::SharedWithChoice { y } => Vec2::new(remapped, y),
        }
    }
}

/// The 2D value of the point on the light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointValues {
    /// Drawn apart from the choice.
    Drawn(Vec2),
    /// The choice's pair: x is the choice's value rescaled within the chosen emitter's share,
    /// so the samples that pick one emitter keep the pair's stratification on it.
    SharedWithChoice { y: f32 },
}

/// A BSDF sample's values: the direction's 2D value, and the lobe choice where there are two.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BsdfValues {
    pub direction: Vec2,
    pub lobe: LobeValue,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LobeValue {
    /// Drawn apart from the direction.
    Drawn(f32),
    /// The direction's x chooses the lobe and is rescaled within its share, so that each
    /// lobe's samples keep the pair's stratification.
    SharedWithDirection,
}
