//! Every method × heuristic × triangle sampling mode agrees with closed forms: Lambert's
//! polygon formula for a quad light and the cap formula for a sphere light.

use clap::ValueEnum;
use glam::{DVec3, Vec3};
use veach::measure::log_log_slope;
use veach::sampling::Sampler;
use veach::scene::{LoadedScene, Scene};
use veach::settings::RenderSection;
use veach::settings::{HeuristicName, Method};
use veach::{LightSelection, TriangleSampling};

use crate::support::common::{
    assert_within_four_sigma, every_method, pixel, render_loaded, render_with, scratch, write,
};
use crate::support::lambert::polygon_irradiance;

const ALBEDO: f64 = 0.6;
/// The shading point the single pixel sees.
const POINT: [f32; 3] = [0.2, 0.0, 0.1];
const QUAD: [[f32; 3]; 4] = [[-0.5, 1.0, -0.3], [0.5, 1.0, -0.3], [0.5, 1.0, 0.4], [-0.5, 1.0, 0.4]];
const QUAD_RADIANCE: f64 = 2.0;
const SPHERE_CENTER: [f32; 3] = [0.9, 1.2, -0.6];
const SPHERE_RADIUS: f32 = 0.4;
const SPHERE_RADIANCE: f64 = 3.0;

fn expected_radiance(with_quad: bool, with_sphere: bool) -> f64 {
    let x = Vec3::from_array(POINT).as_dvec3();
    let mut irradiance = 0.0;
    if with_quad {
        let polygon: Vec<DVec3> = QUAD.iter().map(|p| Vec3::from_array(*p).as_dvec3()).collect();
        irradiance += QUAD_RADIANCE * polygon_irradiance(x, DVec3::Y, &polygon);
    }
    if with_sphere {
        let offset = Vec3::from_array(SPHERE_CENTER).as_dvec3() - x;
        let sin2 = (SPHERE_RADIUS as f64).powi(2) / offset.length_squared();
        irradiance += SPHERE_RADIANCE * std::f64::consts::PI * sin2 * offset.normalize().y;
    }
    ALBEDO / std::f64::consts::PI * irradiance
}

/// Where the test scene sits: every point p becomes p · scale + offset (radiance is unchanged).
#[derive(Clone, Copy)]
struct Placement {
    scale: f32,
    offset: Vec3,
}

const AT_ORIGIN: Placement = Placement { scale: 1.0, offset: Vec3::ZERO };

impl Placement {
    fn point(&self, p: [f32; 3]) -> String {
        let q = Vec3::from_array(p) * self.scale + self.offset;
        format!("{}, {}, {}", q.x, q.y, q.z)
    }

    fn vertices(&self, points: &[[f32; 3]]) -> String {
        points.iter().map(|p| format!("v {}\n", self.point(*p).replace(',', ""))).collect()
    }
}

/// One pixel with a 0.01° field of view looking at POINT on a diffuse plane.
fn closed_form_scene(
    dir: &std::path::Path,
    with_quad: bool,
    with_sphere: bool,
    place: Placement,
) -> std::path::PathBuf {
    // Small, so that its ray offsets (which grow with its vertices' coordinates, as Embree's
    // rounding does) lift POINT by ~5e-7 only: the low-discrepancy runs resolve 1e-6.
    let plane = [[-1.0, 0.0, -1.0], [-1.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 0.0, -1.0]];
    write(dir, "plane.obj", &format!("{}f 1 2 3\nf 1 3 4\n", place.vertices(&plane)));
    // Counter-clockwise from below: the quad emits downward.
    write(dir, "quad.obj", &format!("{}f 1 2 3\nf 1 3 4\n", place.vertices(&QUAD)));
    let eye = [POINT[0] + 1.5, POINT[1] + 1.0, POINT[2] + 1.5];
    let mut text = format!(
        "[camera]\neye = [{}]\ntarget = [{}]\nup = [0.0, 1.0, 0.0]\nfov = 0.01\n\n\
         [film]\nwidth = 1\nheight = 1\n\n\
         [[material]]\nname = \"white\"\ntype = \"diffuse\"\nalbedo = [{ALBEDO}, {ALBEDO}, {ALBEDO}]\n\n\
         [[mesh]]\nfile = \"plane.obj\"\nmaterial = \"white\"\n",
        place.point(eye),
        place.point(POINT)
    );
    if with_quad {
        text += &format!("\n[[mesh]]\nfile = \"quad.obj\"\nemission = [{QUAD_RADIANCE}, {QUAD_RADIANCE}, {QUAD_RADIANCE}]\n");
    }
    if with_sphere {
        text += &format!(
            "\n[[light]]\ntype = \"sphere\"\ncenter = [{}]\nradius = {}\nradiance = [{SPHERE_RADIANCE}, {SPHERE_RADIANCE}, {SPHERE_RADIANCE}]\n",
            place.point(SPHERE_CENTER),
            SPHERE_RADIUS * place.scale
        );
    }
    write(dir, "scene.toml", &text)
}

fn configurations() -> Vec<RenderSection> {
    let mut all = Vec::new();
    let heuristics = [
        HeuristicName::Balance,
        HeuristicName::Power,
        HeuristicName::Maximum,
        HeuristicName::Cutoff,
        HeuristicName::Average,
    ];
    for triangle_sampling in [TriangleSampling::Area, TriangleSampling::SolidAngle] {
        let base = RenderSection {
            triangle_sampling: Some(triangle_sampling),
            spp: Some(20_000),
            ..Default::default()
        };
        for method in [Method::Bsdf, Method::Light, Method::OneSample] {
            all.push(RenderSection { method: Some(method), ..base });
        }
        for heuristic in heuristics {
            all.push(RenderSection { method: Some(Method::Mis), heuristic: Some(heuristic), ..base });
        }
        all.push(RenderSection {
            method: Some(Method::Mis),
            light_samples: Some(2),
            bsdf_samples: Some(1),
            light_selection: Some(LightSelection::Uniform),
            ..base
        });
        all.push(RenderSection {
            method: Some(Method::Mis),
            light_selection: Some(LightSelection::Bvh),
            ..base
        });
        all.push(RenderSection {
            method: Some(Method::Light),
            light_selection: Some(LightSelection::Bvh),
            ..base
        });
        all.push(RenderSection {
            method: Some(Method::OneSample),
            light_samples: Some(1),
            bsdf_samples: Some(3),
            ..base
        });
    }
    // After the rest, so that adding them left the others' seeds as they were.
    for triangle_sampling in [TriangleSampling::Area, TriangleSampling::SolidAngle] {
        for heuristic in [HeuristicName::Optimal, HeuristicName::VarianceAware] {
            all.push(RenderSection {
                method: Some(Method::Mis),
                heuristic: Some(heuristic),
                triangle_sampling: Some(triangle_sampling),
                spp: Some(20_000),
                ..Default::default()
            });
        }
    }
    all
}

fn check_against_closed_form(name: &str, with_quad: bool, with_sphere: bool, place: Placement) {
    let dir = scratch(name);
    let scene = closed_form_scene(&dir, with_quad, with_sphere, place);
    let expected = expected_radiance(with_quad, with_sphere);
    for (index, overrides) in configurations().iter().enumerate() {
        let overrides = RenderSection { seed: Some(index as u64), ..*overrides };
        let estimate = pixel(&render_with(&scene, &overrides, 2), 0, 0);
        let error = estimate.standard_error.x as f64;
        assert!(error > 0.0 && error < 0.05 * expected, "{name} {overrides:?}: σ = {error}");
        assert_within_four_sigma(&estimate, expected, &format!("{name} {overrides:?}"));
    }
}

#[test]
fn quad_light_matches_lamberts_formula() {
    check_against_closed_form("quad", true, false, AT_ORIGIN);
}

#[test]
fn sphere_light_matches_the_cap_formula() {
    check_against_closed_form("sphere", false, true, AT_ORIGIN);
}

#[test]
fn quad_and_sphere_together_match_the_sum() {
    check_against_closed_form("both", true, true, AT_ORIGIN);
}

#[test]
fn ray_offsets_work_for_tiny_huge_and_far_away_scenes() {
    let placements = [
        ("tiny", Placement { scale: 1e-3, offset: Vec3::ZERO }),
        ("huge", Placement { scale: 1e3, offset: Vec3::ZERO }),
        ("far", Placement { scale: 1.0, offset: Vec3::new(1e3, -7e2, 4e2) }),
    ];
    for (name, place) in placements {
        check_against_closed_form(name, true, true, place);
    }
}

/// The mean of independent estimates and the standard error of that mean, from their spread:
/// within one scrambled run the samples are correlated, so their own spread says nothing.
fn mean_and_standard_error(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (variance / n).sqrt())
}

/// Pixel (0, 0) over `seeds` independent scrambles: its mean and standard error.
fn over_seeds(loaded: &LoadedScene, overrides: &RenderSection, seeds: u64) -> (f64, f64) {
    let values: Vec<f64> = (0..seeds)
        .map(|seed| {
            let overrides = RenderSection { seed: Some(1000 + seed), ..*overrides };
            render_loaded(loaded, &overrides, 1).film.mean(0, 0).x as f64
        })
        .collect();
    mean_and_standard_error(&values)
}

/// Every sampler but independent numbers, whose tests are the rest of this file.
fn low_discrepancy_samplers() -> impl Iterator<Item = Sampler> {
    Sampler::value_variants().iter().copied().filter(|&s| s != Sampler::Independent)
}

#[test]
fn low_discrepancy_samplers_match_the_closed_forms_for_every_method() {
    let dir = scratch("sobol-closed-form");
    let loaded = Scene::load(&closed_form_scene(&dir, true, true, AT_ORIGIN)).unwrap();
    let expected = expected_radiance(true, true);
    let mut configurations = every_method(64);
    configurations.push(RenderSection {
        method: Some(Method::Mis),
        light_samples: Some(2),
        bsdf_samples: Some(3),
        spp: Some(64),
        ..Default::default()
    });
    configurations.push(RenderSection {
        triangle_sampling: Some(TriangleSampling::SolidAngle),
        spp: Some(64),
        ..Default::default()
    });
    for (configuration, sampler) in
        configurations.into_iter().flat_map(|c| low_discrepancy_samplers().map(move |s| (c, s)))
    {
        let overrides = RenderSection { sampler: Some(sampler), ..configuration };
        let (mean, error) = over_seeds(&loaded, &overrides, 32);
        assert!(error > 0.0 && error < 0.05 * expected, "{overrides:?}: σ = {error}");
        let sigmas = (mean - expected) / error;
        assert!(sigmas.abs() < 4.0, "{overrides:?}: {mean} ± {error}, expected {expected} ({sigmas:.1} σ)");
    }
}

#[test]
fn low_discrepancy_error_falls_faster_with_spp_than_independent_error() {
    let dir = scratch("sobol-rate");
    let loaded = Scene::load(&closed_form_scene(&dir, false, true, AT_ORIGIN)).unwrap();
    let expected = expected_radiance(false, true);
    // Mean squared error over 48 scrambles; the mean must also be unbiased (which fails when
    // the scrambles are dropped).
    let mse = |overrides: RenderSection| {
        let (mean, error) = over_seeds(&loaded, &overrides, 48);
        let sigmas = (mean - expected) / error;
        assert!(error > 0.0 && sigmas.abs() < 4.0, "{overrides:?}: {sigmas:.1} σ");
        error * error * 48.0 + (mean - expected).powi(2)
    };
    const SPP: [u32; 4] = [16, 64, 256, 1024];
    let slope = |sampler| {
        let points: Vec<(f64, f64)> = SPP
            .iter()
            .map(|&spp| {
                (
                    spp as f64,
                    mse(RenderSection { sampler: Some(sampler), spp: Some(spp), ..Default::default() }),
                )
            })
            .collect();
        log_log_slope(&points).expect("four spp and positive errors have a slope")
    };
    let independent = slope(Sampler::Independent);
    println!("mean squared error against spp: slope {independent:.2} independent");
    assert!((-1.25..=-0.75).contains(&independent), "independent sampling's slope is {independent:.2}");
    for sampler in low_discrepancy_samplers() {
        let steeper = slope(sampler);
        println!("mean squared error against spp: slope {steeper:.2} {sampler:?}");
        assert!(steeper <= -1.3, "{sampler:?}'s slope is {steeper:.2}");
        // Two light samples of one pixel sample are two draws: uncorrelated, they halve the
        // error; drawn from colliding dimensions, they are one sample twice and do not.
        for spp in SPP {
            let light = |n| RenderSection {
                sampler: Some(sampler),
                spp: Some(spp),
                method: Some(Method::Light),
                light_samples: Some(n),
                ..Default::default()
            };
            let (one, two) = (mse(light(1)), mse(light(2)));
            assert!(
                two < 0.75 * one,
                "{sampler:?} at {spp} spp: MSE {two:.3e} with 2 light samples, {one:.3e} with 1"
            );
        }
    }
}

/// Mean and standard error over 16 seeds of pixel (0, 0), each render made by `render`.
fn over_sixteen_seeds(render: impl Fn(u64) -> f64) -> (f64, f64) {
    let values: Vec<f64> = (0..16).map(|seed| render(2000 + seed)).collect();
    mean_and_standard_error(&values)
}

#[test]
fn every_sampler_is_unbiased_at_the_limits_of_spp_and_sample_counts() {
    use veach::render::{RenderControl, SamplePlan};
    use veach::scene::Origin;
    use veach::session::{Session, SessionOptions};

    let dir = scratch("sampler-limits");
    let loaded = Scene::load(&closed_form_scene(&dir, true, true, AT_ORIGIN)).unwrap();
    let expected = expected_radiance(true, true);
    for &sampler in Sampler::value_variants() {
        // The last 64 samples of a 2^24-spp frame, as a part renders them.
        let last_samples = |seed| {
            let overrides = RenderSection {
                sampler: Some(sampler),
                spp: Some(1 << 24),
                seed: Some(seed),
                ..Default::default()
            };
            let settings = loaded.settings.resolve(&overrides, &Origin::CommandLine).unwrap();
            let plan = SamplePlan::samples(&settings, (1 << 24) - 64..1 << 24).unwrap();
            let control = RenderControl { threads: 2, ..Default::default() };
            let options = SessionOptions { plan: Some(plan), control, part: true, ..Default::default() };
            let rendered = Session::new(&loaded.scene, settings, options).unwrap().run().unwrap();
            rendered.result.film.mean(0, 0).x as f64
        };
        // n_l = n_b = 65536 draws in one pixel sample.
        let most_draws = |seed| {
            let overrides = RenderSection {
                sampler: Some(sampler),
                spp: Some(1),
                light_samples: Some(65536),
                bsdf_samples: Some(65536),
                seed: Some(seed),
                ..Default::default()
            };
            render_loaded(&loaded, &overrides, 2).film.mean(0, 0).x as f64
        };
        for (name, (mean, error)) in [
            ("last samples of 2^24", over_sixteen_seeds(last_samples)),
            ("65536 + 65536", over_sixteen_seeds(most_draws)),
        ] {
            let sigmas = (mean - expected) / error;
            assert!(error > 0.0 && error < 0.05 * expected, "{sampler:?}, {name}: σ = {error}");
            assert!(
                sigmas.abs() < 4.0,
                "{sampler:?}, {name}: {mean} ± {error}, expected {expected} ({sigmas:.1} σ)"
            );
        }
    }
}

/// A white furnace on a `shape` turned by `rotate` (axis, degrees): looking straight down at
/// its front, every pixel sees a diffuse surface under a sky of radiance 1, so its value is
/// the albedo exactly, unless rays leaving the surface hit it again.
fn furnace_on_a_turned_shape(dir: &std::path::Path, shape: &str, rotate: [f32; 4]) -> std::path::PathBuf {
    let turn =
        glam::Quat::from_axis_angle(Vec3::from_slice(&rotate[..3]).normalize(), rotate[3].to_radians());
    let (eye, up) = (turn * Vec3::new(0.0, 0.0, 0.5), turn * Vec3::Y);
    let text = format!(
        "[camera]\neye = {:?}\ntarget = [0.0, 0.0, 0.0]\nup = {:?}\nfov = 30.0\n\n[film]\nwidth = 16\nheight = 16\n\n\
         [render]\nspp = 32\n\n[[material]]\nname = \"white\"\ntype = \"diffuse\"\nalbedo = [{ALBEDO}, {ALBEDO}, {ALBEDO}]\n\n\
         [[mesh]]\nshape = \"{shape}\"\ntransform = {{ rotate = {rotate:?} }}\nmaterial = \"white\"\n\n\
         [environment]\nradiance = [1.0, 1.0, 1.0]\n",
        eye.to_array(),
        up.to_array()
    );
    write(dir, &format!("{shape}-{}.toml", rotate[3]), &text)
}

#[test]
fn slivers_and_planes_turned_onto_an_axis_do_not_shadow_themselves() {
    let dir = scratch("slivers");
    // A disk is a fan of 4096 slivers; a quarter turn in f32 leaves coordinates of ~1e-8.
    let turns =
        [[1.0, 0.0, 0.0, -90.0], [0.0, 0.0, 1.0, 90.0], [1.0, 0.3, 0.0, -60.0], [0.2, 0.3, 1.0, -33.0]];
    for (shape, rotate) in ["disk", "rectangle"].iter().flat_map(|s| turns.map(|t| (*s, t))) {
        let scene = furnace_on_a_turned_shape(&dir, shape, rotate);
        for method in [Method::Light, Method::Mis] {
            let result =
                render_with(&scene, &RenderSection { method: Some(method), ..Default::default() }, 2);
            let estimates: Vec<_> = (0..16)
                .flat_map(|y| (0..16).map(move |x| (x, y)))
                .map(|(x, y)| pixel(&result, x, y))
                .collect();
            let what = format!("{shape} turned by {rotate:?}, {method:?}");
            for estimate in &estimates {
                let low = ALBEDO - 6.0 * estimate.standard_error.x as f64;
                assert!(estimate.mean.x as f64 >= low, "{what}: a pixel at {} < {low}", estimate.mean.x);
            }
            let mean = estimates.iter().map(|e| e.mean.x as f64).sum::<f64>() / 256.0;
            let error =
                estimates.iter().map(|e| (e.standard_error.x as f64).powi(2)).sum::<f64>().sqrt() / 256.0;
            assert!((mean - ALBEDO).abs() <= 5.0 * error, "{what}: mean {mean} vs {ALBEDO} ± {error}");
        }
    }
}
