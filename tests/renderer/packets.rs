//! The packet path against the scalar path it was derived from: every method, heuristic and
//! sample count gives bit-identical pixels and the same ray counts.

use veach::integrator::{HeuristicName, Method};
use veach::scene::Scene;
use veach::settings::RenderSection;

use crate::common::{bundled_scene, render_loaded, scratch};

#[test]
fn packet_and_scalar_paths_give_bit_identical_images() {
    let dir = scratch("packets");
    let mut configurations = vec![
        RenderSection { method: Some(Method::Bsdf), ..Default::default() },
        RenderSection { method: Some(Method::Light), ..Default::default() },
        RenderSection {
            method: Some(Method::OneSample),
            light_samples: Some(1),
            bsdf_samples: Some(3),
            ..Default::default()
        },
    ];
    for heuristic in [
        HeuristicName::Balance,
        HeuristicName::Power,
        HeuristicName::Maximum,
        HeuristicName::Cutoff,
        HeuristicName::Average,
    ] {
        configurations.push(RenderSection {
            heuristic: Some(heuristic),
            light_samples: Some(2),
            bsdf_samples: Some(3),
            ..Default::default()
        });
    }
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
