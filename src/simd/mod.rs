//! The instruction sets the render kernels are compiled for, chosen at run time.

pub mod isa;
pub mod lanes;

#[cfg(feature = "internals")]
pub use isa::IsaError;
pub use isa::{cpu_model, Isa};
