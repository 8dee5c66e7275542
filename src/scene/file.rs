//! The TOML scene file, exactly as written: unknown keys are rejected by serde, and every
//! value that can be out of range keeps its span, so that its error names its own line.

use serde::{Deserialize, Deserializer};
use toml::Spanned;

use crate::settings::RenderSection;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub camera: Spanned<CameraSection>,
    pub film: Spanned<FilmSection>,
    pub render: Option<Spanned<RenderSection>>,
    #[serde(default)]
    pub texture: Vec<Spanned<TextureSection>>,
    #[serde(default)]
    pub material: Vec<Spanned<MaterialSection>>,
    #[serde(default)]
    pub mesh: Vec<Spanned<MeshSection>>,
    #[serde(default)]
    pub instance: Vec<Spanned<InstanceSection>>,
    #[serde(default)]
    pub light: Vec<Spanned<LightSection>>,
    #[serde(default)]
    pub sphere: Vec<Spanned<SphereSection>>,
    pub environment: Option<Spanned<EnvironmentSection>>,
}

/// Exactly three numbers: `[x, y, z]` or `[r, g, b]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triple(pub [f32; 3]);

impl<'de> Deserialize<'de> for Triple {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let numbers = Vec::<f32>::deserialize(deserializer)?;
        <[f32; 3]>::try_from(numbers.as_slice())
            .map(Triple)
            .map_err(|_| serde::de::Error::invalid_length(numbers.len(), &"three numbers"))
    }
}

/// A lat-long EXR map (`file`) or a constant sky (`radiance`), times `scale`; the map read
/// with `interpolation` and turned by `transform` (a rotation: map directions to world).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSection {
    pub file: Option<Spanned<String>>,
    pub radiance: Option<Spanned<Triple>>,
    pub scale: Option<Spanned<f32>>,
    pub interpolation: Option<Spanned<InterpolationName>>,
    pub transform: Option<Spanned<TransformSection>>,
}

/// `nearest`: constant per texel (the default); `bilinear`: as Mitsuba 3's `envmap`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InterpolationName {
    Nearest,
    Bilinear,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSection {
    pub eye: Spanned<Triple>,
    pub target: Spanned<Triple>,
    pub up: Option<Spanned<Triple>>,
    pub fov: Spanned<f32>,
    /// Distances along the view direction before and past which nothing is seen (Mitsuba's
    /// perspective sensor clips at 0.01 and 10 000); unclipped when absent.
    pub near_clip: Option<Spanned<f32>>,
    pub far_clip: Option<Spanned<f32>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilmSection {
    pub width: Spanned<u32>,
    pub height: Spanned<u32>,
    /// `[x, y, width, height]`: render only this window of the film.
    pub crop: Option<Spanned<[u32; 4]>>,
    /// The pixel filter: `box` by default.
    pub filter: Option<Spanned<FilterName>>,
    /// The Gaussian's standard deviation in pixels (0.5 by default, as Mitsuba's).
    pub filter_stddev: Option<Spanned<f32>>,
    /// The tent's radius in pixels (1 by default, as Mitsuba's).
    pub filter_radius: Option<Spanned<f32>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FilterName {
    Box,
    Tent,
    Gaussian,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MaterialKind {
    Diffuse,
    Ward,
    Ggx,
    Conductor,
    RoughConductor,
    Plastic,
    RoughPlastic,
    Dielectric,
    ThinDielectric,
    RoughDielectric,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DistributionName {
    Ggx,
    Beckmann,
}

/// diffuse: `albedo`; ward: `diffuse`, `specular`, `alpha`; ggx: `reflectance`, `alpha`; the
/// Mitsuba-named kinds take Mitsuba's parameters (README, "Materials").
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSection {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: MaterialKind,
    pub albedo: Option<Spanned<Triple>>,
    pub diffuse: Option<Spanned<Triple>>,
    pub specular: Option<Spanned<Triple>>,
    pub reflectance: Option<Spanned<Triple>>,
    pub transmittance: Option<Spanned<Triple>>,
    pub alpha: Option<Spanned<f32>>,
    pub distribution: Option<Spanned<DistributionName>>,
    /// A conductor's complex index of refraction η + i k, per channel.
    pub eta: Option<Spanned<Triple>>,
    pub k: Option<Spanned<Triple>>,
    /// A dielectric's or a plastic coat's index relative to the outside, η_inside / η_outside.
    pub ior: Option<Spanned<f32>>,
    pub nonlinear: Option<Spanned<bool>>,
    /// Black from behind (the side away from the wound normal), as Mitsuba's BSDFs are.
    pub one_sided: Option<Spanned<bool>>,
    /// `[[texture]]` names standing for a colour: `albedo` and `reflectance`, `diffuse`,
    /// `specular`.
    pub albedo_texture: Option<Spanned<String>>,
    pub reflectance_texture: Option<Spanned<String>>,
    pub diffuse_texture: Option<Spanned<String>>,
    pub specular_texture: Option<Spanned<String>>,
    /// In [0, 1]: where below 1 the surface is cut out with probability 1 − opacity (Mitsuba's
    /// `mask`); `opacity_texture` names a `[[texture]]` whose luminance it is.
    pub opacity: Option<Spanned<f32>>,
    pub opacity_texture: Option<Spanned<String>>,
}

/// A sphere that reflects (sphere lights are `[[light]]`s): `center`, `radius`, `material`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereSection {
    pub center: Spanned<Triple>,
    pub radius: Spanned<f32>,
    pub material: Option<Spanned<String>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TextureKind {
    Checkerboard,
    Bitmap,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TextureFilterName {
    Nearest,
    Bilinear,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WrapName {
    Repeat,
    Mirror,
    Clamp,
}

/// checkerboard: `color0`, `color1`; bitmap: `file` (PNG, JPEG or EXR), `filter`, `wrap`,
/// `raw` (8-bit images are sRGB-decoded unless raw). Both: `to_uv` = [a, b, c, d, e, f],
/// u' = a u + b v + c, v' = d u + e v + f.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureSection {
    pub name: Spanned<String>,
    #[serde(rename = "type")]
    pub kind: TextureKind,
    pub color0: Option<Spanned<Triple>>,
    pub color1: Option<Spanned<Triple>>,
    pub file: Option<Spanned<String>>,
    pub filter: Option<Spanned<TextureFilterName>>,
    pub wrap: Option<Spanned<WrapName>>,
    pub raw: Option<Spanned<bool>>,
    pub to_uv: Option<Spanned<[f32; 6]>>,
}

/// A mesh file, or a built-in `shape`, optionally moved by `transform`; with a `name`,
/// `[[instance]]` sections can place it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSection {
    pub name: Option<Spanned<String>>,
    pub file: Option<Spanned<String>>,
    pub shape: Option<Spanned<BuiltInShape>>,
    /// Which shape of a Mitsuba `.serialized` file (0, the first, by default).
    pub shape_index: Option<Spanned<u32>>,
    pub transform: Option<Spanned<TransformSection>>,
    /// Shade with the triangles' own normals, not the file's vertex normals.
    #[serde(default)]
    pub face_normals: bool,
    /// Turn the front side (and the vertex normals) around.
    #[serde(default)]
    pub flip_normals: bool,
    /// Where the file has no vertex normals, compute them (angle-weighted, as Mitsuba 3 does)
    /// rather than shade with the triangles' own.
    #[serde(default)]
    pub compute_normals: Option<Spanned<bool>>,
    pub material: Option<Spanned<String>>,
    pub emission: Option<Spanned<Triple>>,
}

/// Meshes that need no file, as Mitsuba 3 defines them: `rectangle` is [-1, 1]² at z = 0
/// facing +z (two triangles), `cube` is [-1, 1]³ facing out (twelve triangles), `disk` the unit
/// disk at z = 0 facing +z (4096 triangles).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BuiltInShape {
    Rectangle,
    Cube,
    Disk,
}

/// Copies of the named `[[mesh]]`, one per transform; the mesh itself is then not rendered
/// where its file puts it, only through its instances.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InstanceSection {
    pub mesh: Spanned<String>,
    pub transforms: Vec<Spanned<TransformSection>>,
}

/// Scale, then rotate (`[axis x, y, z, degrees]`), then translate; or a row-major 4 × 4
/// `matrix` whose last row is 0, 0, 0, 1.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformSection {
    pub translate: Option<Triple>,
    pub rotate: Option<[f32; 4]>,
    pub scale: Option<Scale>,
    pub matrix: Option<Vec<f32>>,
}

/// One factor for every axis, or one per axis.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Scale {
    Uniform(f32),
    PerAxis(Triple),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LightKind {
    Sphere,
    Point,
    Spot,
    Directional,
}

/// sphere: `center`, `radius`, `radiance`; point: `position`, `intensity` (W/sr); spot: a
/// point's keys, `direction` of its axis, `cutoff_angle` and `beam_width` (degrees);
/// directional: `direction` the light travels and `irradiance` (W/m²).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightSection {
    #[serde(rename = "type")]
    pub kind: LightKind,
    pub center: Option<Spanned<Triple>>,
    pub radius: Option<Spanned<f32>>,
    pub radiance: Option<Spanned<Triple>>,
    pub position: Option<Spanned<Triple>>,
    pub intensity: Option<Spanned<Triple>>,
    pub direction: Option<Spanned<Triple>>,
    pub cutoff_angle: Option<Spanned<f32>>,
    pub beam_width: Option<Spanned<f32>>,
    pub irradiance: Option<Spanned<Triple>>,
}
