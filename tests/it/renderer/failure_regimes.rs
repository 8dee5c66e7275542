//! Where one technique fails: BSDF sampling under a tiny light, light sampling under a big
//! light on a near-specular surface. MIS stays close to the better technique in both.

use veach::math::color::luminance;
use veach::render::RenderResult;
use veach::settings::RenderSection;
use veach::settings::{HeuristicName, Method};

use crate::support::common::{assert_all_finite, bundled_scene, render_with, scratch};

/// Mean over pixels of the per-pixel sample variance (luminance).
fn mean_pixel_variance(result: &RenderResult) -> f64 {
    let film = &result.film;
    let mut total = 0.0;
    for y in 0..film.height {
        for x in 0..film.width {
            total += luminance(film.sample_variance(x, y)) as f64;
        }
    }
    total / (film.width * film.height) as f64
}

struct Variances {
    bsdf: f64,
    light: f64,
    balance: f64,
    power: f64,
}

fn variances(scene: &str) -> Variances {
    let dir = scratch(scene);
    let path = bundled_scene(scene, &dir, 48, 48);
    let run = |method, heuristic| {
        let overrides =
            RenderSection { method: Some(method), heuristic, spp: Some(128), ..Default::default() };
        let result = render_with(&path, &overrides, 2);
        assert_all_finite(&result, scene, false);
        mean_pixel_variance(&result)
    };
    let v = Variances {
        bsdf: run(Method::Bsdf, None),
        light: run(Method::Light, None),
        balance: run(Method::Mis, Some(HeuristicName::Balance)),
        power: run(Method::Mis, Some(HeuristicName::Power)),
    };
    println!(
        "{scene}: bsdf {:.4e} light {:.4e} balance {:.4e} power {:.4e}",
        v.bsdf, v.light, v.balance, v.power
    );
    v
}

#[test]
fn tiny_light_defeats_bsdf_sampling_but_not_mis() {
    let v = variances("tiny-light");
    assert!(v.bsdf > 50.0 * v.light, "bsdf {} vs light {}", v.bsdf, v.light);
    for mis in [v.balance, v.power] {
        assert!(mis < 2.5 * v.light, "mis {mis} vs light {}", v.light);
    }
}

#[test]
fn big_light_defeats_light_sampling_but_not_mis() {
    let v = variances("big-light");
    assert!(v.light > 20.0 * v.bsdf, "light {} vs bsdf {}", v.light, v.bsdf);
    for mis in [v.balance, v.power] {
        assert!(mis < 2.5 * v.bsdf, "mis {mis} vs bsdf {}", v.bsdf);
    }
}
