//! The instruction sets the render kernels are compiled for, chosen at run time.

pub mod isa;

pub use isa::{cpu_model, Isa, IsaError};
