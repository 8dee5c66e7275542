//! The MIS heuristics by the names the user gives them; `integrator::Heuristic` computes them.

/// A heuristic as named in scene files and on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum HeuristicName {
    Balance,
    Power,
    Maximum,
    Cutoff,
    Average,
}
