//! Which techniques an estimate uses and how many samples of each.

/// The estimator, as named in scene files and on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// BSDF sampling alone (n_b samples).
    Bsdf,
    /// Light sampling alone (n_l samples).
    Light,
    /// Multi-sample MIS: n_l light samples and n_b BSDF samples, combined by a heuristic.
    Mis,
    /// One-sample MIS: n_l + n_b samples, each picking a technique with c_i = n_i / Σ n.
    OneSample,
}

/// Samples of each technique per pixel sample, after the method has dropped unused ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SampleCounts {
    pub light: u32,
    pub bsdf: u32,
}

impl Method {
    pub fn sample_counts(self, light_samples: u32, bsdf_samples: u32) -> SampleCounts {
        match self {
            Method::Bsdf => SampleCounts { light: 0, bsdf: bsdf_samples },
            Method::Light => SampleCounts { light: light_samples, bsdf: 0 },
            Method::Mis | Method::OneSample => SampleCounts { light: light_samples, bsdf: bsdf_samples },
        }
    }
}
