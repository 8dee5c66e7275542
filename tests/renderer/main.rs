//! The renderer end to end: closed forms, convergence, failure regimes, determinism, bad input.

mod bad_input;
mod common;
mod compare;
mod convergence;
mod determinism;
mod environment;
mod failure_regimes;
mod instances;
#[path = "../support/lambert.rs"]
mod lambert;
mod packets;
mod resume;
mod scene_loading;
mod unbiased;
