//! The ray-query yardstick: Embree build time and Mrays/s for primary, secondary and shadow
//! rays, as single rays and packets, on one thread and on many.

use std::time::Instant;

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use crate::math::frame::Frame;
use crate::math::ray::Ray;
use crate::mesh::TriangleMesh;
use crate::sampling::{warp, Rng};
use crate::scene::Camera;
pub use crate::tracer::throughput::Target;
use crate::tracer::throughput::{answer, QueryForm};
use crate::tracer::{thread_pool, Bvh, Tracer, TracerBuilder, TracerError};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RayKind {
    /// Camera rays through an image in 8 × 8 tiles: coherent (with `--scene`: the render's camera rays).
    Primary,
    /// Cosine-distributed bounces from the primary hits: incoherent (with `--scene`: its BSDF rays).
    Secondary,
    /// From the primary hits to random points of a quad above the mesh; any-hit queries.
    Shadow,
}

/// Memory per primary ray: the ray and its secondary and shadow rays.
pub const BYTES_PER_RAY: f64 = 3.0 * std::mem::size_of::<Ray>() as f64;

#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// Thread counts to measure, e.g. `[1, 2]`.
    pub thread_counts: Vec<usize>,
    /// Side of the square primary image, in pixels (rays = side²).
    pub image_side: u32,
    /// Timed passes per figure; the median is reported.
    pub repeats: usize,
}

#[derive(Debug, Clone)]
pub struct Throughput {
    pub kind: RayKind,
    pub form: QueryForm,
    pub rays: usize,
    /// Rays that hit (closest-hit kinds) or were occluded (shadow rays).
    pub answered: usize,
    /// Million rays per second, one per entry of `BenchOptions::thread_counts`.
    pub mrays_per_second: Vec<f64>,
}

#[derive(Debug, Clone)]
pub struct BenchReport {
    pub triangles: usize,
    pub build_seconds: f64,
    pub throughputs: Vec<Throughput>,
}

pub fn run(mesh: &TriangleMesh, options: &BenchOptions) -> Result<BenchReport, TracerError> {
    let start = Instant::now();
    let mut builder = TracerBuilder::new(Bvh::Balanced)?;
    builder.add_mesh(mesh, false)?;
    let tracer = builder.commit()?;
    let build_seconds = start.elapsed().as_secs_f64();

    let ray_sets = RaySets::new(&tracer, mesh, options.image_side);
    let throughputs =
        measure_rays(&tracer, ray_sets.all().map(|(kind, rays)| (kind, Target::Scene, rays)), options);
    Ok(BenchReport { triangles: mesh.triangles.len(), build_seconds, throughputs })
}

/// Every form of query on each set of rays, against the scene that set is traced in.
pub fn measure_rays(
    tracer: &Tracer,
    sets: [(RayKind, Target, &[Ray]); 3],
    options: &BenchOptions,
) -> Vec<Throughput> {
    let mut throughputs = Vec::new();
    for (kind, target, rays) in sets {
        for form in QueryForm::available() {
            throughputs.push(measure(tracer, target, kind, form, rays, options));
        }
    }
    throughputs
}

fn measure(
    tracer: &Tracer,
    target: Target,
    kind: RayKind,
    form: QueryForm,
    rays: &[Ray],
    options: &BenchOptions,
) -> Throughput {
    let mut answered = 0;
    let mut mrays_per_second = Vec::new();
    for &threads in &options.thread_counts {
        let Ok(pool) = thread_pool(threads) else {
            mrays_per_second.push(f64::NAN);
            continue;
        };
        let pass = || {
            pool.install(|| {
                rays.par_chunks(1024)
                    .map(|chunk| answer(tracer, target, form, kind == RayKind::Shadow, chunk))
                    .sum()
            })
        };
        answered = pass(); // untimed: starts the pool's threads and warms the caches
        let mut seconds: Vec<f64> = (0..options.repeats.max(1))
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(pass());
                start.elapsed().as_secs_f64()
            })
            .collect();
        seconds.sort_by(f64::total_cmp);
        mrays_per_second.push(rays.len() as f64 / seconds[seconds.len() / 2] / 1e6);
    }
    Throughput { kind, form, rays: rays.len(), answered, mrays_per_second }
}

/// The three ray sets, made once and shared by every measurement.
struct RaySets {
    primary: Vec<Ray>,
    secondary: Vec<Ray>,
    shadow: Vec<Ray>,
}

impl RaySets {
    fn new(tracer: &Tracer, mesh: &TriangleMesh, image_side: u32) -> Self {
        let (lo, hi) = mesh.bounds().unwrap_or((Vec3::ZERO, Vec3::ONE));
        let centre = (lo + hi) / 2.0;
        let extent = (hi - lo).max_element().max(1e-6);
        let eye = centre + Vec3::new(0.0, 0.55, 0.7) * extent;
        let primary = Camera::new(eye, centre, Vec3::Y, 50.0, image_side.max(1), image_side.max(1))
            .map(|camera| primary_rays(&camera))
            .unwrap_or_default();

        let offset = 1e-4 * extent;
        let light_height = hi.y + 0.5 * extent;
        let mut rng = Rng::new(0x5eed, 0);
        let (mut secondary, mut shadow) = (Vec::new(), Vec::new());
        for ray in &primary {
            let Some(hit) = tracer.intersect(ray) else {
                continue;
            };
            let normal = hit.geometric_normal * -hit.geometric_normal.dot(ray.direction).signum();
            let origin = ray.at(hit.t) + offset * normal;
            let bounce = warp::cosine_hemisphere(rng.next_vec2()).direction;
            secondary.push(Ray::new(origin, Frame::from_normal(normal).to_world(bounce)));
            let on_quad = lo.lerp(hi, rng.next_f32());
            let target = Vec3::new(on_quad.x, light_height, lo.z + (hi.z - lo.z) * rng.next_f32());
            shadow.push(Ray::segment(origin, target - origin, 0.0, 1.0 - 1e-4));
        }
        RaySets { primary, secondary, shadow }
    }

    fn all(&self) -> [(RayKind, &[Ray]); 3] {
        [
            (RayKind::Primary, &self.primary),
            (RayKind::Secondary, &self.secondary),
            (RayKind::Shadow, &self.shadow),
        ]
    }
}

/// One ray per pixel centre, in 8 × 8 tiles so that consecutive rays are neighbours.
fn primary_rays(camera: &Camera) -> Vec<Ray> {
    const TILE: u32 = 8;
    let (width, height) = (camera.width(), camera.height());
    let mut rays = Vec::with_capacity((width * height) as usize);
    for tile_y in (0..height).step_by(TILE as usize) {
        for tile_x in (0..width).step_by(TILE as usize) {
            for y in tile_y..(tile_y + TILE).min(height) {
                for x in tile_x..(tile_x + TILE).min(width) {
                    rays.push(camera.ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5)));
                }
            }
        }
    }
    rays
}
