//! How Embree builds a scene's BVH: its build quality and the scene flags that trade build
//! time, memory and robustness against trace speed.

use super::sys;

/// Embree's build quality: the default binned SAH build, or a SAH build with spatial splits.
/// (Its Morton build, `LOW`, measured slower than `MEDIUM` on a 10 M-triangle terrain.)
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BuildQuality {
    #[default]
    Medium,
    High,
}

/// What `SceneBuilder::commit` asks Embree for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BuildOptions {
    pub quality: BuildQuality,
    /// `RTC_SCENE_FLAG_COMPACT`: smaller BVH leaves, a little slower to trace.
    pub compact: bool,
    /// `RTC_SCENE_FLAG_ROBUST`: watertight traversal, no ray slips between two triangles.
    pub robust: bool,
}

impl BuildOptions {
    pub(crate) fn quality(&self) -> sys::RTCBuildQuality {
        match self.quality {
            BuildQuality::Medium => sys::RTCBuildQuality::RTC_BUILD_QUALITY_MEDIUM,
            BuildQuality::High => sys::RTCBuildQuality::RTC_BUILD_QUALITY_HIGH,
        }
    }

    /// The scene flags as Embree's bit set.
    pub(crate) fn flags(&self) -> u32 {
        let compact = if self.compact { sys::RTCSceneFlags::RTC_SCENE_FLAG_COMPACT as u32 } else { 0 };
        let robust = if self.robust { sys::RTCSceneFlags::RTC_SCENE_FLAG_ROBUST as u32 } else { 0 };
        compact | robust
    }
}
