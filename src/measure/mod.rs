//! Measurements: image error against a reference, its rate of fall with spp, and ray throughput.

pub mod convergence_rate;
pub mod image_error;
pub mod ray_throughput;
