//! Every method converges to the same image: on `veach-mis`, the means of 8 × 8 pixel blocks
//! agree with the power heuristic's within a tolerance set by both renders' noise.

use glam::DVec3;
use veach::integrator::{HeuristicName, Method};
use veach::render::RenderResult;
use veach::scene::file::RenderSection;

use crate::common::{assert_all_finite, bundled_scene, render_with, scratch};

const BLOCK: u32 = 8;

/// Mean and standard error (per channel) of each block.
fn block_estimates(result: &RenderResult) -> Vec<(DVec3, DVec3)> {
    let film = &result.film;
    let mut blocks = Vec::new();
    for by in (0..film.height).step_by(BLOCK as usize) {
        for bx in (0..film.width).step_by(BLOCK as usize) {
            let (mut mean, mut variance) = (DVec3::ZERO, DVec3::ZERO);
            let pixels = (BLOCK * BLOCK) as f64;
            for y in by..by + BLOCK {
                for x in bx..bx + BLOCK {
                    mean += film.mean(x, y).as_dvec3() / pixels;
                    variance +=
                        film.sample_variance(x, y).as_dvec3() / film.samples as f64 / (pixels * pixels);
                }
            }
            blocks.push((mean, variance.powf(0.5)));
        }
    }
    blocks
}

#[test]
fn every_method_converges_to_the_same_image_on_veach_mis() {
    let dir = scratch("converge");
    let path = bundled_scene("veach-mis", &dir, 48, 32);
    let render = |method, heuristic, seed, spp| {
        let overrides = RenderSection {
            method: Some(method),
            heuristic,
            spp: Some(spp),
            seed: Some(seed),
            ..Default::default()
        };
        let result = render_with(&path, &overrides, 2);
        assert_all_finite(&result, &format!("{method:?} {heuristic:?}"));
        result
    };
    let reference = block_estimates(&render(Method::Mis, Some(HeuristicName::Power), 100, 1024));
    // The techniques that fail somewhere in this scene get more samples: there their error
    // comes from rare, huge samples (a BSDF ray finding the smallest light), and the sample
    // variance is only trustworthy once each block has seen a few dozen of them.
    let others = [
        (Method::Bsdf, None, 8192),
        (Method::Light, None, 8192),
        (Method::Mis, Some(HeuristicName::Average), 8192),
        (Method::OneSample, None, 256),
        (Method::Mis, Some(HeuristicName::Balance), 256),
        (Method::Mis, Some(HeuristicName::Maximum), 256),
        (Method::Mis, Some(HeuristicName::Cutoff), 256),
    ];
    for (seed, (method, heuristic, spp)) in others.into_iter().enumerate() {
        let blocks = block_estimates(&render(method, heuristic, seed as u64, spp));
        let mut worst: f64 = 0.0;
        for ((mean, error), (ref_mean, ref_error)) in blocks.iter().zip(&reference) {
            let sigma = (*error * *error + *ref_error * *ref_error).powf(0.5);
            for c in 0..3 {
                if sigma[c] > 0.0 {
                    worst = worst.max((mean[c] - ref_mean[c]).abs() / sigma[c]);
                }
            }
        }
        println!("{method:?} {heuristic:?}: worst block differs by {worst:.2} σ");
        assert!(worst < 5.0, "{method:?} {heuristic:?}: a block differs by {worst:.2} σ");
    }
}
