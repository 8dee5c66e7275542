//! The renderer end to end: closed forms, convergence, failure regimes, determinism, bad input.

mod compare;
mod convergence;
mod delta_lights;
mod delta_lobes;
mod determinism;
mod environment;
mod failure_regimes;
mod hidden_emitters;
mod instances;
mod kernel_levels;
mod opacity;
mod packets;
mod pixel_filter;
mod resume;
mod scene_loading;
mod sidedness;
mod textures_and_spheres;
mod triangle_hits;
mod unbiased;
