//! Every integration test in one binary, linked once: one module per area, helpers in `support`.

mod bad_input;
mod batch;
mod batch_concurrency;
mod bsdf_sampling;
mod cli_bench_rays;
mod embree_discovery;
mod embree_memory;
mod embree_queries;
mod environment_sampling;
mod fuzz_corpus;
mod image_headers;
mod light_sampling;
mod light_tree;
mod mitsuba_import;
mod mitsuba_objects;
mod obj_reader;
mod ply_reader;
mod renderer;
mod session;
mod slurm;
mod support;
mod surface;
mod tracer_emitter_triangles;
mod tracer_spheres;
mod xml_limits;
mod xml_parameters;
