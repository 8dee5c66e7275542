//! Numbers at the bottom of everything: colour, frames, rays, spheres, float error bounds, short
//! polynomial sines and cosines, and
//! the ranges scene values must lie in.

pub mod color;
pub mod float_error;
pub mod frame;
pub mod limits;
pub mod ray;
pub mod sphere;
pub mod trig;
