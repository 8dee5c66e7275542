//! Measurements: image error against a reference, its rate of fall with spp, and ray throughput.

mod convergence_rate;
mod image_error;
pub mod ray_throughput;

pub use convergence_rate::log_log_slope;
pub use image_error::{image_error, ImageError, RELATIVE_EPSILON};
