//! Emitters: area triangles, spheres, points, spots, directional lights and the environment,
//! each able to sample a direction toward itself from a shading point, to give the density of
//! a direction that reached it, and to bound itself for the light BVH. Choosing among them is
//! `light_selection/`, beside this folder.

mod directional;
mod emitter;
mod environment;
mod environment_map;
mod light_bounds;
mod light_sample;
mod point;
mod receiver;
pub mod sky;
mod sphere;
mod spot;
mod triangle;

pub use directional::DirectionalLight;
pub use emitter::Emitter;
pub use environment::EnvironmentLight;
#[cfg(feature = "internals")]
pub use environment::{direction_to_uv, uv_to_direction};
pub use environment_map::{EnvironmentMap, Interpolation, MapError};
pub use light_bounds::{bounds_of, spread_from, BoundedLight, LightBounds};
pub use light_sample::{LightSample, SamplingMode, TriangleSampling};
pub use point::PointLight;
pub use receiver::Receiver;
pub use sphere::SphereLight;
pub use spot::SpotLight;
pub use triangle::TriangleLight;
