//! Helpers the test modules share.

pub mod batch_files;
pub mod chi_square;
pub mod common;
pub mod fuzz_harness;
pub mod lambert;
pub mod mitsuba;
