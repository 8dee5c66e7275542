//! Render settings, each declared once below: its scene-file key in `[render]` (the field
//! name), its command-line flag (the same name in kebab case), its help, its default, its valid
//! range and its field in `--stats`.

mod choices;
mod heuristic_name;
mod method;

pub use heuristic_name::HeuristicName;
pub use method::{Method, SampleCounts};

use crate::light::TriangleSampling;
use crate::light_selection::LightSelection;
use crate::sampling::Sampler;
use crate::tracer::Bvh;

/// A value out of its range: the key (or flag) it came from and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InvalidSetting {
    pub key: &'static str,
    pub message: String,
}

impl InvalidSetting {
    /// The key as a command-line flag, `--light-samples`.
    pub fn flag(&self) -> String {
        format!("--{}", self.key.replace('_', "-"))
    }
}

macro_rules! render_settings {
    ($( $(#[doc = $doc:literal])* $key:ident : $type:ty = $default:expr, $check:expr; )*) => {
        /// The `[render]` table of a scene file, or the command-line flags that override it:
        /// every key optional.
        #[derive(Debug, Clone, Copy, Default, PartialEq, serde::Deserialize, serde::Serialize, clap::Args)]
        #[serde(deny_unknown_fields)]
        pub struct RenderSection {
            $(
                #[serde(skip_serializing_if = "Option::is_none")]
                #[arg(long, allow_negative_numbers = true, help = help_with_default(concat!($($doc),*), RenderSettings::default().$key))]
                pub $key: Option<$type>,
            )*
        }

        /// Every render setting with the defaults filled in.
        #[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
        pub struct RenderSettings {
            $( $(#[doc = $doc])* pub $key: $type, )*
        }

        impl Default for RenderSettings {
            fn default() -> Self {
                RenderSettings { $( $key: $default, )* }
            }
        }

        impl RenderSection {
            /// Each key of `overrides` that is set replaces this one's.
            pub fn overridden_by(&self, overrides: &RenderSection) -> RenderSection {
                RenderSection { $( $key: overrides.$key.or(self.$key), )* }
            }

            /// The first key whose value is out of its range.
            pub fn check(&self) -> Result<(), InvalidSetting> {
                $(
                    if let Some(value) = self.$key {
                        let check: fn($type) -> Result<(), String> = $check;
                        check(value).map_err(|message| InvalidSetting { key: stringify!($key), message })?;
                    }
                )*
                Ok(())
            }

            /// The keys that are set, as the scene file spells them.
            pub fn keys_set(&self) -> Vec<&'static str> {
                let mut keys = Vec::new();
                $( if self.$key.is_some() { keys.push(stringify!($key)); } )*
                keys
            }

            fn with_defaults(&self) -> RenderSettings {
                let defaults = RenderSettings::default();
                RenderSettings { $( $key: self.$key.unwrap_or(defaults.$key), )* }
            }
        }
    };
}

render_settings! {
    /// Pixel samples (per pass with --time-budget)
    spp: u32 = 64, |n| in_range(n, 1, MAX_SPP);
    /// Pixel samples per pass: checkpoints come after passes, and parts of a frame start on them
    samples_per_pass: u32 = 16, |n| in_range(n, 1, MAX_SPP);
    /// Light samples per pixel sample, n_l
    light_samples: u32 = 1, |n| in_range(n, 0, MAX_TECHNIQUE_SAMPLES);
    /// BSDF samples per pixel sample, n_b
    bsdf_samples: u32 = 1, |n| in_range(n, 0, MAX_TECHNIQUE_SAMPLES);
    /// Estimator
    method: Method = Method::Mis, |_| Ok(());
    /// MIS weights (for mis)
    heuristic: HeuristicName = HeuristicName::Power, |_| Ok(());
    /// Pilot samples per pixel that set the optimal and variance-aware weights (not in the image)
    pilot_spp: u32 = 4, |n| in_range(n, 1, MAX_PILOT_SPP);
    /// Exponent β of the power heuristic, in (0, 100]
    power: f32 = 2.0, |beta| if beta > 0.0 && beta <= 100.0 { Ok(()) } else { Err(format!("must be in (0, 100], not {beta}")) };
    /// α of the cutoff heuristic, in [0, 1]
    cutoff: f32 = 0.1, |alpha| if (0.0..=1.0).contains(&alpha) { Ok(()) } else { Err(format!("must be in [0, 1], not {alpha}")) };
    /// Seed of every pixel sample's random stream
    seed: u64 = 0, |_| Ok(());
    /// The values pixel samples draw: scrambled Sobol points, per pixel (sobol) or in Z order over the film (zsobol), or independent random numbers
    sampler: Sampler = Sampler::Sobol, |_| Ok(());
    /// How emissive triangles are sampled
    triangle_sampling: TriangleSampling = TriangleSampling::Area, |_| Ok(());
    /// How a light sample picks its emitter
    light_selection: LightSelection = LightSelection::Bvh, |_| Ok(());
    /// MIS compensation of environment sampling, while BSDF sampling is used too
    compensation: bool = true, |_| Ok(());
    /// Camera rays see through emissive shapes and do not see the environment (Mitsuba's hide_emitters)
    hide_emitters: bool = false, |_| Ok(());
    /// Trace each stage's rays together in Embree packets (false: one ray at a time, the reference path)
    packets: bool = true, |_| Ok(());
    /// How the scene's BVH is built: fast to build, balanced, or fast to trace
    bvh: Bvh = Bvh::Balanced, |_| Ok(());
}

/// More would overflow the film's sample counter within a few passes.
pub const MAX_SPP: u32 = 1 << 24;
/// A pilot is a first look: past this it would cost more than the render it tunes.
pub const MAX_PILOT_SPP: u32 = 1 << 12;
/// Per pixel sample and technique; beyond this a render of even one pixel takes hours.
pub const MAX_TECHNIQUE_SAMPLES: u32 = 1 << 16;

fn in_range(value: u32, low: u32, high: u32) -> Result<(), String> {
    if (low..=high).contains(&value) {
        Ok(())
    } else {
        Err(format!("must be between {low} and {high}, not {value}"))
    }
}

impl RenderSettings {
    /// `section` with the defaults filled in, its values and their combination checked.
    pub fn new(section: &RenderSection) -> Result<Self, InvalidSetting> {
        section.check()?;
        let settings = section.with_defaults();
        let counts = settings.method.sample_counts(settings.light_samples, settings.bsdf_samples);
        if counts.light + counts.bsdf == 0 {
            let key = if settings.method == Method::Light { "light_samples" } else { "bsdf_samples" };
            let method = value_name(settings.method);
            return Err(InvalidSetting { key, message: format!("must be at least 1 for method {method}") });
        }
        Ok(settings)
    }

    /// Compensation applies only while BSDF sampling is used too: alone, compensated
    /// sampling never draws the map's dimmer parts.
    pub fn compensates(&self) -> bool {
        self.compensation && self.method.sample_counts(self.light_samples, self.bsdf_samples).bsdf > 0
    }
}

/// A setting's help line with its default, as the user would type it.
fn help_with_default(doc: &str, default: impl SettingValue) -> String {
    format!("{} [default: {}]", doc.trim(), default.as_typed())
}

/// A setting's value as typed on the command line.
trait SettingValue {
    fn as_typed(&self) -> String;
}

macro_rules! typed_by_display {
    ($($type:ty),*) => { $( impl SettingValue for $type { fn as_typed(&self) -> String { self.to_string() } } )* };
}
macro_rules! typed_by_name {
    ($($type:ty),*) => { $( impl SettingValue for $type { fn as_typed(&self) -> String { value_name(*self) } } )* };
}
typed_by_display!(u32, u64, f32, bool);
typed_by_name!(Method, HeuristicName, TriangleSampling, LightSelection, Bvh, Sampler);

/// An enum value as the user types it: `one-sample`, `solid-angle`.
pub fn value_name(value: impl serde::Serialize) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(name)) => name,
        _ => String::new(),
    }
}

/// The enum value the user typed as `name`, spelled as in scene files.
pub fn parse_value_name<T: serde::de::DeserializeOwned>(name: &str) -> Option<T> {
    serde_json::from_value(serde_json::Value::String(name.to_string())).ok()
}
