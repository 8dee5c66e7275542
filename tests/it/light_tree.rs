//! The light BVH: from any point and normal, the probabilities of choosing each emitter sum to
//! one, the emitters it samples follow them (chi-square), and the probability a sample reports
//! is the one the BSDF technique's MIS weight gets for the same emitter.

use crate::support::chi_square;

use glam::{Vec2, Vec3};
use veach::light::{Emitter, PointLight, Receiver, SamplingMode, SphereLight, TriangleLight};
use veach::light_selection::{EmitterChoice, LightSampler};
use veach::sampling::{LightValues, PointValues, Rng};
use veach::LightSelection;

/// 400 small triangles of random places, orientations and colours, 3 spheres and 2 points.
fn many_emitters(rng: &mut Rng) -> Vec<Emitter> {
    let in_box = |rng: &mut Rng, half: f32| {
        (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0) * half
    };
    let mut emitters = Vec::new();
    while emitters.len() < 400 {
        let corner = in_box(rng, 4.0);
        let vertices = [corner, corner + in_box(rng, 0.3), corner + in_box(rng, 0.3)];
        let radiance = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 5.0;
        if let Some(light) = TriangleLight::new(vertices, radiance) {
            emitters.push(Emitter::Triangle(light));
        }
    }
    for k in 0..3 {
        emitters.push(Emitter::Sphere(SphereLight {
            center: in_box(rng, 4.0),
            radius: 0.1 + 0.1 * k as f32,
            radiance: Vec3::splat(2.0),
        }));
    }
    emitters.push(Emitter::Point(PointLight { position: in_box(rng, 4.0), intensity: Vec3::ONE }));
    emitters.push(Emitter::Point(PointLight { position: in_box(rng, 4.0), intensity: Vec3::splat(2.0) }));
    emitters
}

fn random_receiver(rng: &mut Rng, half: f32) -> Receiver {
    let point = (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0) * half;
    let normal = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5).normalize();
    Receiver { point, normal }
}

#[test]
fn probabilities_over_all_emitters_sum_to_one() {
    let mut rng = Rng::new(3, 4);
    let emitters = many_emitters(&mut rng);
    let sampler = LightSampler::new(&emitters, LightSelection::Bvh, SamplingMode::default());
    let mut checked = 0;
    for index in 0..600 {
        // Inside the lights' bounds, well outside them, and with no surface.
        let mut receiver = random_receiver(&mut rng, if index % 2 == 0 { 4.0 } else { 40.0 });
        if index % 5 == 0 {
            receiver.normal = Vec3::ZERO;
        }
        let total: f64 = (0..emitters.len()).map(|e| sampler.selection_probability(receiver, e) as f64).sum();
        let beside = 2.0 / 3.0;
        if (total - beside).abs() < 1e-6 {
            // Nothing in the tree reaches this point: its share gives no sample.
            assert!(sampler.select(receiver, 0.9).is_none(), "{receiver:?}");
            continue;
        }
        assert!((total - 1.0).abs() < 1e-5, "{receiver:?}: probabilities sum to {total}");
        checked += 1;
    }
    // Receivers reflect from one side only: far away, the side of a random normal often
    // faces away from every emitter (checked apart, in `an_emitter_never_chosen_sends_no_light`).
    assert!(checked > 450, "only {checked} of 600 points see a light of the tree");
}

#[test]
fn sampled_emitters_follow_their_probabilities() {
    let mut rng = Rng::new(5, 6);
    let emitters = many_emitters(&mut rng);
    let sampler = LightSampler::new(&emitters, LightSelection::Bvh, SamplingMode::default());
    for case in 0..4 {
        let receiver = random_receiver(&mut rng, 5.0);
        let expected: Vec<f64> =
            (0..emitters.len()).map(|e| sampler.selection_probability(receiver, e) as f64).collect();
        let n = 400_000;
        let mut observed = vec![0.0; emitters.len()];
        // Where u fell within the chosen share: uniform, as the point on the light takes it.
        let mut remapped = vec![0.0; 16];
        for _ in 0..n {
            let Some(choice) = sampler.select(receiver, rng.next_f32()) else { continue };
            let (emitter, probability) = (choice.emitter, choice.probability);
            assert!((0.0..1.0).contains(&choice.remapped), "remapped to {}", choice.remapped);
            remapped[(choice.remapped * 16.0) as usize] += 1.0;
            let again = expected[emitter] as f32;
            assert!(
                (probability - again).abs() <= 1e-5 * again,
                "case {case}: sampled with {probability}, walked {again}"
            );
            observed[emitter] += 1.0;
        }
        let expected_counts: Vec<f64> = expected.iter().map(|p| p * n as f64).collect();
        chi_square::assert_fits(&observed, &expected_counts, &format!("light BVH, receiver {case}"));
        let uniform = vec![remapped.iter().sum::<f64>() / 16.0; 16];
        chi_square::assert_fits(&remapped, &uniform, &format!("remapped u, receiver {case}"));
    }
}

#[test]
fn one_light_is_chosen_without_importance_and_only_points_still_sample() {
    let triangle = TriangleLight::new([Vec3::ZERO, Vec3::X, Vec3::Z], Vec3::ONE).unwrap();
    let one = vec![Emitter::Triangle(triangle)];
    let sampler = LightSampler::new(&one, LightSelection::Bvh, SamplingMode::default());
    let below = Receiver { point: Vec3::new(0.2, -1.0, 0.2), normal: Vec3::Y };
    let above = Receiver { point: Vec3::new(0.2, 1.0, 0.2), normal: Vec3::NEG_Y };
    for receiver in [above, below] {
        assert_eq!(
            sampler.select(receiver, 0.5),
            Some(EmitterChoice { emitter: 0, probability: 1.0, remapped: 0.5 })
        );
        assert_eq!(sampler.selection_probability(receiver, 0), 1.0);
    }
    // The one-sided triangle itself refuses the side it does not light.
    let values = LightValues { select: 0.5, point: PointValues::Drawn(Vec2::splat(0.3)) };
    let lit: Vec<bool> = [above, below].iter().map(|&r| sampler.sample(&one, r, values).is_some()).collect();
    assert_eq!(lit.iter().filter(|&&lit| lit).count(), 1, "lit from one side only: {lit:?}");
    let points = vec![Emitter::Point(PointLight { position: Vec3::Y, intensity: Vec3::ONE }); 3];
    let sampler = LightSampler::new(&points, LightSelection::Bvh, SamplingMode::default());
    let choice = sampler.select(below, 0.7).unwrap();
    assert_eq!((choice.emitter, choice.probability), (2, 1.0 / 3.0));
    assert!((choice.remapped - 0.1).abs() < 1e-6, "0.7 is 0.1 into the third share: {}", choice.remapped);
}

#[test]
fn the_two_triangles_of_a_quad_are_chosen_by_power_from_everywhere() {
    // One box and one normal: importance cannot tell them apart, so no importance is evaluated.
    let corners = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, 1.0), Vec3::Z];
    let dim = TriangleLight::new([corners[0], corners[2], corners[1]], Vec3::ONE).unwrap();
    let bright = TriangleLight::new([corners[0], corners[3], corners[2]], Vec3::splat(3.0)).unwrap();
    let quad = vec![Emitter::Triangle(dim), Emitter::Triangle(bright)];
    let [dim_axis, bright_axis] = [0, 1].map(|e| quad[e].light_bounds().unwrap().axis);
    assert_eq!(dim_axis, bright_axis, "one normal");
    let sampler = LightSampler::new(&quad, LightSelection::Bvh, SamplingMode::default());
    // The side the quad lights.
    let facing = dim_axis;
    let receivers = [
        Receiver { point: Vec3::new(0.9, 0.5, 0.1) * facing.y.signum(), normal: -facing },
        Receiver { point: Vec3::new(0.1, 2.0 * facing.y, 0.9), normal: Vec3::ZERO },
        // Behind the one-sided quad: no child has importance, yet the choice is still by power.
        Receiver { point: Vec3::new(0.5, -facing.y, 0.5), normal: facing },
    ];
    for receiver in receivers {
        let probabilities = [0, 1].map(|e| sampler.selection_probability(receiver, e));
        assert_eq!(probabilities, [0.25, 0.75], "from {receiver:?}");
        let choice = sampler.select(receiver, 0.5).expect("a choice from every receiver");
        assert_eq!((choice.emitter, choice.probability), (1, 0.75), "from {receiver:?}");
    }
    // From behind, the triangle itself refuses: the choice costs a sample, never light.
    let values = LightValues { select: 0.5, point: PointValues::Drawn(Vec2::splat(0.3)) };
    assert!(sampler.sample(&quad, receivers[2], values).is_none());
    assert!(sampler.sample(&quad, receivers[0], values).is_some());
}

/// Facades: rows of small one-sided quads in a plane, their normals tilted by up to 1e-4 rad.
fn facades(rng: &mut Rng) -> Vec<Emitter> {
    let mut emitters = Vec::new();
    for (origin, along, up, normal) in [
        (Vec3::new(0.0, 0.0, 0.0), Vec3::X, Vec3::Y, Vec3::NEG_Z),
        (Vec3::new(0.0, 0.0, 3.0), Vec3::X, Vec3::Y, Vec3::Z),
        (Vec3::new(-0.5, 0.0, 0.0), Vec3::Z, Vec3::Y, Vec3::NEG_X),
    ] {
        for k in 0..120 {
            let corner = origin + along * (0.3 * (k % 12) as f32) + up * (0.5 * (k / 12) as f32);
            let tilt = (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5) * 2e-4;
            let (a, b) = (corner + tilt, corner + along * 0.2);
            let c = corner + along * 0.2 + up * 0.3;
            // Wound so that the triangle's normal is `normal`.
            let vertices = if along.cross(up).dot(normal) > 0.0 { [a, b, c] } else { [a, c, b] };
            emitters.push(Emitter::Triangle(TriangleLight::new(vertices, Vec3::splat(4.0)).unwrap()));
        }
    }
    emitters
}

/// An emitter whose probability is zero from a receiver must send it nothing: every point
/// sampled on it is behind the emitter or below the receiver's surface. Receivers include
/// points a hair behind the facades' planes, where only the planes' test can tell.
#[test]
fn an_emitter_never_chosen_sends_no_light() {
    let mut rng = Rng::new(9, 10);
    let mut emitters = facades(&mut rng);
    emitters.extend(many_emitters(&mut rng));
    let sampler = LightSampler::new(&emitters, LightSelection::Bvh, SamplingMode::default());
    let (mut culled, mut lit) = (0, 0);
    for index in 0..300 {
        let mut receiver = random_receiver(&mut rng, 5.0);
        if index % 3 == 0 {
            // Just behind or in front of a facade.
            let offset = (rng.next_f32() - 0.5) * 0.004;
            receiver.point = Vec3::new(rng.next_f32() * 3.5, rng.next_f32() * 5.0, offset);
        }
        for (emitter, light) in emitters.iter().enumerate() {
            if sampler.selection_probability(receiver, emitter) > 0.0 {
                continue;
            }
            culled += 1;
            for _ in 0..16 {
                let u = glam::Vec2::new(rng.next_f32(), rng.next_f32());
                let Some(sample) = light.sample(receiver.point, u, SamplingMode::default()) else { continue };
                let arrives = sample.radiance.max_element() > 0.0 && sample.pdf_solid_angle > 0.0;
                let reflected = receiver.normal.dot(sample.direction) > 0.0;
                assert!(!(arrives && reflected), "emitter {emitter} lights {receiver:?} with probability 0");
                lit += arrives as usize;
            }
        }
    }
    assert!(culled > 10_000, "only {culled} emitter-receiver pairs culled");
    assert!(lit > 1000, "the culled emitters should include ones facing the receiver's back");
}
