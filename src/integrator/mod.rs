//! The MIS direct-illumination estimator and its weighting heuristics.

mod direct;
mod heuristic;
mod method;
mod technique;

pub use direct::Estimator;
pub use heuristic::{Heuristic, HeuristicName, DEFAULT_CUTOFF_ALPHA, DEFAULT_POWER_BETA};
pub use method::{Method, SampleCounts};
pub use technique::{RayCounts, ShadingPoint, TechniqueSample};
