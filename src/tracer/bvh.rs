//! How the scene's BVH is built: Embree's build quality and scene flags, by what a job needs.

use crate::embree::{BuildOptions, BuildQuality};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Bvh {
    /// Embree's default build with compact leaves: half the build time and memory, slower to
    /// trace; for jobs that loading dominates.
    Fast,
    /// Embree's default SAH build.
    #[default]
    Balanced,
    /// SAH with spatial splits (Embree's `HIGH`): for long renders.
    Quality,
    /// Embree's default SAH build traced watertight: no ray slips between two triangles.
    /// (Embree builds a robust scene without spatial splits, whatever quality it is given.)
    Robust,
}

impl Bvh {
    pub fn build_options(self) -> BuildOptions {
        match self {
            Bvh::Fast => BuildOptions { quality: BuildQuality::Medium, compact: true, robust: false },
            Bvh::Balanced => BuildOptions { quality: BuildQuality::Medium, compact: false, robust: false },
            Bvh::Quality => BuildOptions { quality: BuildQuality::High, compact: false, robust: false },
            Bvh::Robust => BuildOptions { quality: BuildQuality::Medium, compact: false, robust: true },
        }
    }
}
