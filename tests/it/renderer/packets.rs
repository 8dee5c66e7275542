//! The packet path against the scalar path it was derived from: every method, heuristic and
//! sample count gives bit-identical pixels and the same ray counts. (A coherent camera packet
//! may break a tie on a shared edge another way than a single ray; these scenes have none.)

use clap::ValueEnum;
use veach::render::{RenderControl, RenderResult, SamplePlan};
use veach::sampling::Sampler;
use veach::scene::{Origin, Scene};
use veach::session::{Session, SessionOptions};
use veach::settings::Method;
use veach::settings::{RenderSection, RenderSettings};

use crate::support::common::{assert_lit, bits, bundled_scene, every_method, render_loaded, scratch, write};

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
            // BSDF sampling cannot find a point light: that image is black by design.
            let finds_no_light = name == "point-light" && configuration.method == Some(Method::Bsdf);
            if !finds_no_light {
                assert_lit(&scalar, 25, &format!("{name}, {configuration:?}"));
            }
            assert_eq!(bits(&packets), bits(&scalar), "{name}, {configuration:?}");
            assert_eq!(packets.rays, scalar.rays, "{name}, {configuration:?}: ray counts");
        }
    }
}

#[test]
fn packet_and_scalar_paths_agree_under_every_sampler() {
    let dir = scratch("packets-samplers");
    let loaded = Scene::load(&bundled_scene("veach-mis", &dir, 24, 16)).unwrap();
    let every =
        every_method(3).into_iter().flat_map(|c| Sampler::value_variants().iter().map(move |&s| (c, s)));
    for (configuration, sampler) in every {
        let render = |packets| {
            let overrides = RenderSection {
                packets: Some(packets),
                sampler: Some(sampler),
                light_samples: Some(2),
                bsdf_samples: Some(3),
                seed: Some(5),
                ..configuration
            };
            render_loaded(&loaded, &overrides, 2)
        };
        let (packets, scalar) = (render(true), render(false));
        assert_lit(&scalar, 25, &format!("{sampler:?} {configuration:?}"));
        assert_eq!(bits(&packets), bits(&scalar), "{sampler:?} {configuration:?}");
        assert_eq!(packets.rays, scalar.rays, "{sampler:?} {configuration:?}: ray counts");
    }
}

/// A GGX terrain seen at grazing angles under a sphere light: camera rays that share BVH nodes.
fn terrain_scene(dir: &std::path::Path) -> veach::scene::LoadedScene {
    let mesh = veach::mesh::terrain(20_000);
    veach::mesh::save_obj(&mesh, &dir.join("terrain.obj"), &Default::default()).unwrap();
    Scene::load(&write(
        dir,
        "terrain.toml",
        r#"
[camera]
eye = [0.0, 0.35, 1.6]
target = [0.0, 0.0, 0.0]
fov = 45.0

[film]
width = 40
height = 24

[[material]]
name = "metal"
type = "ggx"
reflectance = [0.8, 0.7, 0.6]
alpha = 0.25

[[mesh]]
file = "terrain.obj"
material = "metal"

[[light]]
type = "sphere"
center = [0.6, 0.8, -0.4]
radius = 0.1
radiance = [40.0, 30.0, 20.0]
"#,
    ))
    .unwrap()
}

/// Grazing camera and BSDF rays across a GGX terrain, with passes of 20 samples so that waves
/// hold a run of 16 samples of a pixel and then a run of 4: still the scalar path's bits.
#[test]
fn packet_path_matches_on_a_terrain_in_long_runs() {
    let loaded = terrain_scene(&scratch("packets-terrain"));
    let render = |packets| {
        let overrides =
            RenderSection { packets: Some(packets), spp: Some(20), seed: Some(9), ..Default::default() };
        render_loaded(&loaded, &overrides, 2)
    };
    let (packets, scalar) = (render(true), render(false));
    assert!(scalar.rays.bsdf * 4 > scalar.rays.camera, "the view should see the terrain: {:?}", scalar.rays);
    assert_lit(&scalar, 25, "the terrain");
    assert_eq!(bits(&packets), bits(&scalar));
    assert_eq!(packets.rays, scalar.rays);
}

/// A render of `plan`'s samples through the library's render session, on 2 threads.
fn render_plan_of(scene: &Scene, settings: RenderSettings, plan: SamplePlan) -> RenderResult {
    let options = SessionOptions {
        plan: Some(plan),
        control: RenderControl { threads: 2, ..Default::default() },
        ..Default::default()
    };
    Session::new(scene, settings, options).unwrap().run().unwrap_or_else(|e| panic!("{e}")).result
}

/// Camera packets are runs of samples aligned to the passes: passes of 16 and 32 samples and
/// one pass of all 48 trace the same packets and give one image, and so do parts that end
/// inside a run (the whole run is traced, its own samples shaded).
#[test]
fn pass_splits_and_sample_ranges_never_change_which_camera_rays_share_a_packet() {
    let loaded = terrain_scene(&scratch("packets-passes"));
    for &sampler in Sampler::value_variants() {
        let render = |per_pass, samples: Option<(u32, u32)>| {
            let overrides = RenderSection {
                spp: Some(48),
                samples_per_pass: Some(per_pass),
                sampler: Some(sampler),
                seed: Some(4),
                ..Default::default()
            };
            let settings = loaded.settings.resolve(&overrides, &Origin::CommandLine).unwrap();
            let plan = match samples {
                Some((start, end)) => SamplePlan::samples(&settings, start..end).unwrap(),
                None => SamplePlan::whole(&settings, false),
            };
            render_plan_of(&loaded.scene, settings, plan)
        };
        let whole = render(48, None);
        assert_lit(&whole, 25, "the terrain");
        for per_pass in [16, 32] {
            let split = render(per_pass, None);
            assert_eq!(bits(&split), bits(&whole), "{sampler:?}, passes of {per_pass}");
            assert_eq!(split.rays, whole.rays, "{sampler:?}, passes of {per_pass}: ray counts");
        }
        // Samples 16..40 end inside the run 32..48: their sums are the whole render's less
        // the samples before and after, so compare a part against its own two halves.
        let part = render(16, Some((16, 40)));
        assert_eq!(part.rays.camera, 24 * 40 * 24, "{sampler:?}: the part's own camera rays");
        let parts = [render(16, Some((16, 32))), render(16, Some((32, 40)))];
        let summed: Vec<glam::Vec3> = (0..24u32)
            .flat_map(|y| (0..40u32).map(move |x| (x, y)))
            .map(|(x, y)| {
                let sum = |r: &RenderResult, n: f32| r.film.mean(x, y) * n;
                (sum(&parts[0], 16.0) + sum(&parts[1], 8.0)) / 24.0
            })
            .collect();
        let part_means: Vec<glam::Vec3> = (0..24u32)
            .flat_map(|y| (0..40u32).map(move |x| (x, y)))
            .map(|(x, y)| part.film.mean(x, y))
            .collect();
        for (a, b) in part_means.iter().zip(&summed) {
            assert!(
                (*a - *b).abs().max_element() <= 1e-5 * a.abs().max_element().max(1e-3),
                "{sampler:?}: {a} {b}"
            );
        }
    }
}

#[test]
fn bsdf_sampling_is_skipped_only_where_no_direction_reaches_an_emitter() {
    let dir = scratch("reachable");
    let reaches = |name: &str| {
        let loaded = Scene::load(&bundled_scene(name, &dir, 8, 8)).unwrap();
        loaded.scene.directions_can_reach_emitters()
    };
    // Point lights alone: no direction reaches one. Area lights, spheres, an environment: yes.
    assert!(!reaches("point-light"));
    for name in ["cornell-box", "tiny-light", "env-spheres", "veach-mis"] {
        assert!(reaches(name), "{name}");
    }
    // Skipping changes nothing: MIS under point lights is light sampling, bit for bit.
    let loaded = Scene::load(&bundled_scene("point-light", &dir, 24, 16)).unwrap();
    let render = |method| {
        let overrides =
            RenderSection { method: Some(method), spp: Some(4), seed: Some(3), ..Default::default() };
        render_loaded(&loaded, &overrides, 2)
    };
    let (mis, light) = (render(Method::Mis), render(Method::Light));
    assert_lit(&mis, 25, "point-light, mis");
    assert_eq!(bits(&mis), bits(&light));
}
