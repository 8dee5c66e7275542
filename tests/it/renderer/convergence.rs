//! Every method converges to the same image: on `veach-mis` and `env-spheres`, the means of
//! 8 × 8 pixel blocks agree with the power heuristic's within a tolerance set by both renders'
//! noise.

use glam::Vec2;
use veach::bsdf::Material;
use veach::scene::Scene;
use veach::settings::RenderSection;
use veach::settings::{HeuristicName, Method};

use crate::support::common::{assert_all_finite, block_estimates, bundled_scene, render_loaded, scratch};

/// Whether any of a pixel's centre and corners sees a Ward surface with α ≤ `alpha`.
fn sees_sharp_ward(scene: &Scene, x: u32, y: u32, alpha: f32) -> bool {
    [(0.5, 0.5), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)].iter().any(|&(dx, dy)| {
        let ray = scene.camera.ray(Vec2::new(x as f32 + dx, y as f32 + dy));
        scene
            .tracer
            .intersect(&ray)
            .and_then(|hit| scene.surface(&ray, &hit).material)
            .is_some_and(|m| matches!(&scene.materials[m].bsdf, Material::Ward(ward) if ward.alpha <= alpha))
    })
}

/// Percent of the image's blocks that each method's comparison must reach.
const MIN_COMPARED: usize = 90;

/// Renders `scene` at `width` × `height` with every method and compares block means. Light
/// sampling alone skips the pixels of Ward surfaces with α ≤ `light_blind_alpha`: there it finds
/// the sky's reflection with a probability of about 10⁻⁵ per sample, so no affordable sample
/// count shows its variance (the furnace and hemisphere tests cover it instead).
fn every_method_converges(scene_name: &str, width: u32, height: u32, light_blind_alpha: f32) {
    let dir = scratch(&format!("converge-{scene_name}"));
    let path = bundled_scene(scene_name, &dir, width, height);
    let loaded = Scene::load(&path).unwrap();
    let scene = &loaded.scene;
    let render = |method, heuristic, seed, spp, compensation| {
        let overrides = RenderSection {
            method: Some(method),
            heuristic,
            spp: Some(spp),
            seed: Some(seed),
            compensation: Some(compensation),
            ..Default::default()
        };
        let result = render_loaded(&loaded, &overrides, 2);
        let may_be_negative = heuristic == Some(HeuristicName::Optimal);
        assert_all_finite(&result, &format!("{method:?} {heuristic:?}"), may_be_negative);
        result
    };
    let reference = render(Method::Mis, Some(HeuristicName::Power), 100, 1024, true);
    // The techniques that fail somewhere get more samples: there their error comes from rare,
    // huge samples (a BSDF ray finding a small light), and the sample variance is only
    // trustworthy once each block has seen a few dozen of them.
    let others = [
        (Method::Bsdf, None, 8192, true),
        (Method::Light, None, 8192, true),
        (Method::Mis, Some(HeuristicName::Average), 8192, true),
        (Method::OneSample, None, 256, true),
        (Method::Mis, Some(HeuristicName::Balance), 256, true),
        (Method::Mis, Some(HeuristicName::Maximum), 256, true),
        (Method::Mis, Some(HeuristicName::Cutoff), 256, true),
        (Method::Mis, Some(HeuristicName::Power), 256, false),
        (Method::Mis, Some(HeuristicName::Optimal), 256, true),
        (Method::Mis, Some(HeuristicName::VarianceAware), 256, true),
    ];
    for (seed, (method, heuristic, spp, compensation)) in others.into_iter().enumerate() {
        let counted = |x, y| method != Method::Light || !sees_sharp_ward(scene, x, y, light_blind_alpha);
        let blocks = block_estimates(&render(method, heuristic, seed as u64, spp, compensation), &counted);
        let reference_blocks = block_estimates(&reference, &counted);
        let mut worst: f64 = 0.0;
        let mut compared = 0;
        for (block, reference_block) in blocks.iter().zip(&reference_blocks) {
            let (Some((mean, error)), Some((ref_mean, ref_error))) = (block, reference_block) else {
                continue;
            };
            let sigma = (*error * *error + *ref_error * *ref_error).powf(0.5);
            compared += (0..3).any(|c| sigma[c] > 0.0) as usize;
            for c in 0..3 {
                if sigma[c] > 0.0 {
                    worst = worst.max((mean[c] - ref_mean[c]).abs() / sigma[c]);
                }
            }
        }
        let what = format!("{scene_name}, {method:?} {heuristic:?}, compensation {compensation}");
        println!("{what}: {compared} of {} blocks compared, the worst differs by {worst:.2} σ", blocks.len());
        // A test that compared no block would pass for any image.
        assert!(
            compared >= MIN_COMPARED * blocks.len() / 100,
            "{what}: only {compared} of {} blocks compared",
            blocks.len()
        );
        assert!(worst < 5.0, "{what}: a block differs by {worst:.2} σ");
    }
}

#[test]
fn every_method_converges_to_the_same_image_on_veach_mis() {
    // Light sampling covers every plate here: the sharpest reflects lights, not a sky.
    every_method_converges("veach-mis", 48, 32, 0.0);
}

#[test]
fn every_method_converges_to_the_same_image_on_env_spheres() {
    every_method_converges("env-spheres", 64, 24, 0.01);
}
