//! The packet path against the scalar path it was derived from: every method, heuristic and
//! sample count gives bit-identical pixels and the same ray counts.

use veach::scene::Scene;
use veach::settings::RenderSection;

use crate::common::{bundled_scene, every_method, render_loaded, scratch};

#[test]
fn packet_and_scalar_paths_give_bit_identical_images() {
    let dir = scratch("packets");
    // Every method and heuristic, with n_l = 2 and n_b = 3 wherever the method uses them.
    let configurations: Vec<RenderSection> = every_method(3)
        .into_iter()
        .map(|c| RenderSection { light_samples: Some(2), bsdf_samples: Some(3), ..c })
        .collect();
    for name in ["veach-mis", "env-spheres", "point-light"] {
        let loaded = Scene::load(&bundled_scene(name, &dir, 24, 16)).unwrap();
        for configuration in &configurations {
            let render = |packets| {
                let overrides =
                    RenderSection { packets: Some(packets), spp: Some(3), seed: Some(5), ..*configuration };
                render_loaded(&loaded, &overrides, 2)
            };
            let (packets, scalar) = (render(true), render(false));
            let bits = |result: &veach::render::RenderResult| -> Vec<u32> {
                result.film.means().iter().flat_map(|p| p.to_array()).map(f32::to_bits).collect()
            };
            assert_eq!(bits(&packets), bits(&scalar), "{name}, {configuration:?}");
            assert_eq!(packets.rays, scalar.rays, "{name}, {configuration:?}: ray counts");
        }
    }
}
