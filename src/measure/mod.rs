//! Measurements: image error against a reference, and ray throughput.

pub mod image_error;
pub mod ray_throughput;
