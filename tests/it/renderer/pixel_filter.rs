//! The tent and Gaussian pixel filters end to end: an emitter's straight edge seen directly
//! renders as the edge convolved with the filter, the closed form of each pixel column.

use veach::settings::RenderSection;

use crate::support::common::{pixel, render_with, scratch, write};

/// Mitsuba's Gaussian per axis (σ = 0.5 pixels, radius 2), written out again here.
fn gaussian(x: f64) -> f64 {
    let alpha = -1.0 / (2.0 * 0.5 * 0.5);
    ((alpha * x * x).exp() - (alpha * 4.0f64).exp()).max(0.0)
}

/// The share of the filter, centred `offset` pixels right of the edge, that lies left of it.
fn share_left_of_edge(offset: f64) -> f64 {
    let points = 200_000;
    let step = 4.0 / points as f64;
    let (mut left, mut total) = (0.0, 0.0);
    for i in 0..points {
        let x = -2.0 + (i as f64 + 0.5) * step;
        total += gaussian(x);
        if offset + x < 0.0 {
            left += gaussian(x);
        }
    }
    left / total
}

/// The share of a tent of radius 1, centred `offset` pixels right of the edge, left of it.
fn tent_share_left_of_edge(offset: f64) -> f64 {
    let beyond = (1.0 - offset.abs()).max(0.0).powi(2) / 2.0;
    match offset >= 0.0 {
        true => beyond,
        false => 1.0 - beyond,
    }
}

/// Renders the edge through `filter_keys` and checks columns 5 to 10 against `share_left`.
fn check_edge(name: &str, filter_keys: &str, share_left: fn(f64) -> f64) {
    let dir = scratch(name);
    // A pinhole 1 unit in front of the plane z = 0, the emitter covering x < 0: the edge falls
    // on the film's middle column boundary, and film x maps linearly onto the plane.
    write(&dir, "half.obj", "v -50 -50 0\nv 0 -50 0\nv 0 50 0\nv -50 50 0\nf 1 2 3\nf 1 3 4\n");
    let scene = write(
        &dir,
        "scene.toml",
        &format!(
            "[camera]\neye = [0.0, 0.0, 1.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 60.0\n\n\
             [film]\nwidth = 16\nheight = 8\n{filter_keys}\n\n\
             [[mesh]]\nfile = \"half.obj\"\nemission = [1.0, 1.0, 1.0]\n"
        ),
    );
    let overrides = RenderSection { spp: Some(4096), ..Default::default() };
    let result = render_with(&scene, &overrides, 2);
    for x in 5..11u32 {
        let offset = x as f64 + 0.5 - 8.0;
        let expected = share_left(offset);
        // A column's mean over its rows, and the standard error of that mean.
        let estimates: Vec<_> = (0..8).map(|y| pixel(&result, x, y)).collect();
        let mean = estimates.iter().map(|e| e.mean.x as f64).sum::<f64>() / 8.0;
        let error = (estimates.iter().map(|e| (e.standard_error.x as f64).powi(2)).sum::<f64>()).sqrt() / 8.0;
        assert!(
            (mean - expected).abs() < 4.0 * error + 1e-4,
            "{filter_keys}: column {x}: {mean} ± {error}, the filtered edge gives {expected}"
        );
    }
}

#[test]
fn an_edge_seen_directly_is_blurred_by_the_gaussian() {
    check_edge("pixel-filter-gaussian", "filter = \"gaussian\"", share_left_of_edge);
}

#[test]
fn an_edge_seen_directly_is_blurred_by_the_tent() {
    check_edge("pixel-filter-tent", "filter = \"tent\"", tent_share_left_of_edge);
    // A radius of 2 is the tent of radius 1 at half the offset.
    check_edge("pixel-filter-tent-2", "filter = \"tent\"\nfilter_radius = 2.0", |offset| {
        tent_share_left_of_edge(offset / 2.0)
    });
}
