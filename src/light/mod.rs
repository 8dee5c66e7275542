//! Emitters: area triangles, spheres, points, spots, directional lights and the environment, each able to sample a
//! direction toward itself from a shading point and to give the density of a direction that
//! reached it.

mod directional;
mod emitter;
mod environment;
mod environment_map;
mod importance;
mod light_bounds;
mod light_sample;
mod light_split;
mod light_tree;
mod point;
mod receiver;
mod selection;
pub mod sky;
mod sphere;
mod spot;
mod triangle;

pub use directional::DirectionalLight;
pub use emitter::Emitter;
pub use environment::{direction_to_uv, uv_to_direction, EnvironmentLight};
pub use environment_map::{EnvironmentMap, Interpolation, MapError};
pub use light_bounds::{BoundedLight, LightBounds};
pub use light_sample::{LightSample, SamplingMode, TriangleSampling};
pub use light_tree::{LightTree, TreeChoice};
pub use point::PointLight;
pub use receiver::Receiver;
pub use selection::{EmitterChoice, LightSampler, LightSelection, SelectedLight};
pub use sphere::SphereLight;
pub use spot::SpotLight;
pub use triangle::TriangleLight;
