//! A configuration to compare, named as on the command line:
//! `METHOD[:HEURISTIC][:NL+NB][@TRIANGLE_SAMPLING][#LIGHT_SELECTION][~SAMPLER]`, e.g.
//! `mis:power:2+1@solid-angle`, `mis:power#uniform`, `mis:power~sobol`.

use crate::light::TriangleSampling;
use crate::light_selection::LightSelection;
use crate::sampling::Sampler;
use crate::settings::RenderSection;
use crate::settings::{parse_value_name, HeuristicName, Method};

#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    /// The name as given, used in charts, tables and file names.
    pub label: String,
    pub method: Method,
    pub heuristic: Option<HeuristicName>,
    pub light_samples: Option<u32>,
    pub bsdf_samples: Option<u32>,
    pub triangle_sampling: Option<TriangleSampling>,
    pub light_selection: Option<LightSelection>,
    pub sampler: Option<Sampler>,
}

/// A configuration that cannot be parsed, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ConfigurationError(pub String);

/// The configurations `veach compare` runs when none are named.
pub const DEFAULT_CONFIGURATIONS: &str =
    "bsdf,light,mis:balance,mis:power,mis:optimal,mis:variance-aware,one-sample";

/// `text` without its `MARKER VALUE` ending, and the value, named as the user types it.
fn suffix<'a, T: serde::de::DeserializeOwned>(
    text: &'a str,
    marker: char,
    what: &str,
) -> Result<(&'a str, Option<T>), ConfigurationError> {
    let Some((body, name)) = text.split_once(marker) else {
        return Ok((text, None));
    };
    let value =
        parse_value_name(name).ok_or_else(|| ConfigurationError(format!("unknown {what} {name:?}")))?;
    Ok((body, Some(value)))
}

impl Configuration {
    pub fn parse(text: &str) -> Result<Self, ConfigurationError> {
        let label = text.trim().to_string();
        let bad = |why: String| ConfigurationError(format!("configuration {label:?}: {why}"));
        let (body, sampler) = suffix::<Sampler>(&label, '~', "sampler").map_err(|e| bad(e.0))?;
        let (body, light_selection) =
            suffix::<LightSelection>(body, '#', "light selection").map_err(|e| bad(e.0))?;
        let (body, triangle_sampling) =
            suffix::<TriangleSampling>(body, '@', "triangle sampling").map_err(|e| bad(e.0))?;
        let mut parts = body.split(':');
        let method_name = parts.next().unwrap_or_default();
        let method: Method =
            parse_value_name(method_name).ok_or_else(|| bad(format!("unknown method {method_name:?}")))?;
        let mut configuration = Configuration {
            label: label.clone(),
            method,
            heuristic: None,
            light_samples: None,
            bsdf_samples: None,
            triangle_sampling,
            light_selection,
            sampler,
        };
        for part in parts {
            if let Some((light, bsdf)) = part.split_once('+') {
                let count = |n: &str| n.parse::<u32>().map_err(|_| bad(format!("{part:?} is not NL+NB")));
                configuration.light_samples = Some(count(light)?);
                configuration.bsdf_samples = Some(count(bsdf)?);
            } else {
                let heuristic: HeuristicName =
                    parse_value_name(part).ok_or_else(|| bad(format!("unknown heuristic {part:?}")))?;
                configuration.heuristic = Some(heuristic);
            }
        }
        Ok(configuration)
    }

    /// Comma-separated configurations; at least one.
    pub fn parse_list(text: &str) -> Result<Vec<Self>, ConfigurationError> {
        let list: Vec<Self> =
            text.split(',').filter(|t| !t.trim().is_empty()).map(Self::parse).collect::<Result<_, _>>()?;
        if list.is_empty() {
            return Err(ConfigurationError("no configurations to compare".into()));
        }
        Ok(list)
    }

    /// The render settings this configuration sets; the rest come from the scene file.
    pub fn overrides(&self, seed: u64) -> RenderSection {
        RenderSection {
            method: Some(self.method),
            heuristic: self.heuristic,
            light_samples: self.light_samples,
            bsdf_samples: self.bsdf_samples,
            triangle_sampling: self.triangle_sampling,
            light_selection: self.light_selection,
            sampler: self.sampler,
            seed: Some(seed),
            ..Default::default()
        }
    }

    /// A file-name-safe version of the label.
    pub fn slug(&self) -> String {
        self.label.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' }).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_as_documented() {
        let c = Configuration::parse("mis:power:2+1@solid-angle").unwrap();
        assert_eq!(
            (c.method, c.heuristic, c.light_samples, c.bsdf_samples, c.triangle_sampling),
            (Method::Mis, Some(HeuristicName::Power), Some(2), Some(1), Some(TriangleSampling::SolidAngle))
        );
        assert_eq!(c.slug(), "mis_power_2_1_solid-angle");
        let one = Configuration::parse("one-sample:1+3").unwrap();
        assert_eq!((one.method, one.light_samples, one.bsdf_samples), (Method::OneSample, Some(1), Some(3)));
        let uniform = Configuration::parse("mis:power#uniform").unwrap();
        assert_eq!(
            (uniform.heuristic, uniform.light_selection),
            (Some(HeuristicName::Power), Some(LightSelection::Uniform))
        );
        let sobol = Configuration::parse("mis:power#uniform~sobol").unwrap();
        assert_eq!(
            (sobol.light_selection, sobol.sampler),
            (Some(LightSelection::Uniform), Some(Sampler::Sobol))
        );
        assert_eq!(sobol.overrides(3).sampler, Some(Sampler::Sobol));
        assert!(Configuration::parse("mis~halton").is_err());
        assert_eq!(Configuration::parse_list(DEFAULT_CONFIGURATIONS).unwrap().len(), 7);
        for bad in ["best", "mis:strong", "mis:2+x", "light@nowhere", "mis#everywhere"] {
            assert!(Configuration::parse(bad).is_err(), "{bad}");
        }
        assert!(Configuration::parse_list(" , ").is_err());
    }
}
