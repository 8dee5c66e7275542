//! The TOML scene file, exactly as written: unknown keys are rejected by serde.

use serde::Deserialize;
use toml::Spanned;

use crate::integrator::{HeuristicName, Method};
use crate::light::{LightSelection, TriangleSampling};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub camera: Spanned<CameraSection>,
    pub film: Spanned<FilmSection>,
    #[serde(default)]
    pub render: RenderSection,
    #[serde(default)]
    pub material: Vec<Spanned<MaterialSection>>,
    #[serde(default)]
    pub mesh: Vec<Spanned<MeshSection>>,
    #[serde(default)]
    pub light: Vec<Spanned<LightSection>>,
    pub environment: Option<Spanned<EnvironmentSection>>,
}

/// A lat-long EXR map (`file`) or a constant sky (`radiance`), times `scale`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSection {
    pub file: Option<String>,
    pub radiance: Option<[f32; 3]>,
    pub scale: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSection {
    pub eye: [f32; 3],
    pub target: [f32; 3],
    #[serde(default = "default_up")]
    pub up: [f32; 3],
    pub fov: f32,
}

fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilmSection {
    pub width: u32,
    pub height: u32,
}

/// Every key optional; the command line overrides them.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenderSection {
    pub spp: Option<u32>,
    pub light_samples: Option<u32>,
    pub bsdf_samples: Option<u32>,
    pub method: Option<Method>,
    pub heuristic: Option<HeuristicName>,
    /// β of the power heuristic.
    pub power: Option<f32>,
    /// α of the cutoff heuristic.
    pub cutoff: Option<f32>,
    pub seed: Option<u64>,
    pub triangle_sampling: Option<TriangleSampling>,
    pub light_selection: Option<LightSelection>,
    /// MIS compensation of the environment's sampling when BSDF sampling is also used.
    pub compensation: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum MaterialSection {
    Diffuse { name: String, albedo: [f32; 3] },
    Ward { name: String, diffuse: [f32; 3], specular: [f32; 3], alpha: f32 },
    Ggx { name: String, reflectance: [f32; 3], alpha: f32 },
}

impl MaterialSection {
    pub fn name(&self) -> &str {
        match self {
            MaterialSection::Diffuse { name, .. }
            | MaterialSection::Ward { name, .. }
            | MaterialSection::Ggx { name, .. } => name,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSection {
    pub file: String,
    pub material: Option<String>,
    pub emission: Option<[f32; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum LightSection {
    Sphere { center: [f32; 3], radius: f32, radiance: [f32; 3] },
    Point { position: [f32; 3], intensity: [f32; 3] },
}
