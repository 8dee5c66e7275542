//! Scene files and OBJ/MTL as specified: the MTL mapping, shading normals, overrides.

use glam::Vec3;
use veach::bsdf::{Diffuse, Distribution, Material, Microfacet, RoughConductor, Ward};
use veach::integrator::Integrator;
use veach::light::Emitter;
use veach::math::ray::Ray;
use veach::scene::Origin;
use veach::scene::Scene;
use veach::settings::Method;
use veach::settings::RenderSection;
use veach::settings::RenderSettings;

use crate::support::common::{scratch, write};

const HEADER: &str = "[camera]\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\n[film]\nwidth = 8\nheight = 8\n";

#[test]
fn mtl_materials_map_as_specified() {
    let dir = scratch("mtl");
    write(
        &dir,
        "m.mtl",
        "newmtl matte\nKd 0.2 0.3 0.4\n\nnewmtl ward\nKd 0.1 0.1 0.1\nKs 0.5 0.5 0.5\nNs 48\n\nnewmtl metal\nKs 0.9 0.8 0.7\nPr 0.3\n\nnewmtl lamp\nKd 0 0 0\nKe 4 5 6\n",
    );
    let quad = |y: f32| format!("v -1 {y} -1\nv -1 {y} 1\nv 1 {y} 1\nv 1 {y} -1\n");
    let obj = format!(
        "mtllib m.mtl\n{}{}{}{}o a\nusemtl matte\nf 1 2 3\no b\nusemtl ward\nf 5 6 7\no c\nusemtl metal\nf 9 10 11\no d\nusemtl lamp\nf 13 14 15 16\n",
        quad(0.0),
        quad(1.0),
        quad(2.0),
        quad(3.0)
    );
    write(&dir, "m.obj", &obj);
    let scene = write(&dir, "scene.toml", &format!("{HEADER}\n[[mesh]]\nfile = \"m.obj\"\n"));
    let scene = Scene::load(&scene).unwrap().scene;
    let has = |m: &Material| scene.materials.iter().any(|s| s.bsdf == *m && !s.one_sided);
    assert!(has(&Material::Diffuse(Diffuse { albedo: Vec3::new(0.2, 0.3, 0.4) })));
    assert!(has(&Material::Ward(Ward {
        diffuse: Vec3::splat(0.1),
        specular: Vec3::splat(0.5),
        alpha: (2.0f32 / 50.0).sqrt()
    })));
    assert!(has(&Material::RoughConductor(RoughConductor {
        reflectance: Vec3::new(0.9, 0.8, 0.7),
        ior: None,
        microfacet: Microfacet { distribution: Distribution::Ggx, alpha: 0.3 * 0.3 },
    })));
    // The lamp quad (wound to face +y) is two emissive triangles of radiance Ke, seen from above.
    let lamps: Vec<&Emitter> = scene.emitters.iter().collect();
    assert_eq!(lamps.len(), 2);
    for lamp in lamps {
        assert_eq!(
            lamp.radiance(Vec3::ZERO, -Vec3::Y),
            Vec3::new(4.0, 5.0, 6.0),
            "a ray going down sees the front"
        );
        assert_eq!(lamp.radiance(Vec3::ZERO, Vec3::Y), Vec3::ZERO, "the back emits nothing");
    }
}

#[test]
fn obj_vertex_normals_are_the_shading_normals() {
    let dir = scratch("normals");
    let tilted = Vec3::new(1.0, 1.0, 0.0).normalize();
    write(
        &dir,
        "n.obj",
        &format!(
            "v -1 0 -1\nv -1 0 1\nv 1 0 1\nvn {0} {1} 0\nvn {0} {1} 0\nvn {0} {1} 0\nf 1//1 2//2 3//3\n",
            tilted.x, tilted.y
        ),
    );
    let path = write(&dir, "scene.toml", &format!("{HEADER}\n[[mesh]]\nfile = \"n.obj\"\n"));
    let scene = Scene::load(&path).unwrap().scene;
    let ray = Ray::new(Vec3::new(-0.5, 1.0, 0.5), -Vec3::Y);
    let hit = scene.tracer.intersect(&ray).expect("the triangle is hit");
    let point = scene.surface(&ray, &hit);
    assert!((point.shading.normal - tilted).length() < 1e-5, "{}", point.shading.normal);
    assert!((point.geometric_normal - Vec3::Y).length() < 1e-5);
    assert!((point.position - Vec3::new(-0.5, 0.0, 0.5)).length() < 1e-5);
}

#[test]
fn command_line_values_override_the_file_and_defaults_fill_the_rest() {
    let dir = scratch("overrides");
    write(&dir, "t.obj", "v -1 0 -1\nv -1 0 1\nv 1 0 1\nf 1 2 3\n");
    let text =
        format!("{HEADER}\n[render]\nspp = 16\nmethod = \"light\"\nseed = 7\n\n[[mesh]]\nfile = \"t.obj\"\n");
    let path = write(&dir, "scene.toml", &text);
    let loaded = Scene::load(&path).unwrap();
    let from_file = loaded.settings.resolve(&RenderSection::default(), &Origin::CommandLine).unwrap();
    assert_eq!((from_file.spp, from_file.method, from_file.seed), (16, Method::Light, 7));
    let counts = Integrator::new(&loaded.scene, from_file).estimator.counts;
    assert_eq!((counts.light, counts.bsdf), (1, 0));
    let overrides = RenderSection {
        spp: Some(4),
        method: Some(Method::Mis),
        bsdf_samples: Some(3),
        ..Default::default()
    };
    let merged = loaded.settings.resolve(&overrides, &Origin::CommandLine).unwrap();
    assert_eq!((merged.spp, merged.method, merged.seed), (4, Method::Mis, 7));
    let counts = Integrator::new(&loaded.scene, merged).estimator.counts;
    assert_eq!((counts.light, counts.bsdf), (1, 3));
    let nothing = RenderSection { method: Some(Method::Bsdf), bsdf_samples: Some(0), ..Default::default() };
    assert!(RenderSettings::new(&nothing).is_err());
    let error = loaded.settings.resolve(&nothing, &Origin::CommandLine).unwrap_err();
    assert_eq!(error.to_string(), "--bsdf-samples must be at least 1 for method bsdf");
}

#[test]
fn built_in_shapes_and_mesh_transforms_are_the_meshes_they_stand_for() {
    let dir = scratch("built-in-shapes");
    // Scale by 2 then move by whole numbers: every moved corner is exact in f32.
    let transform = "transform = { scale = [2.0, 2.0, 2.0], rotate = [1.0, 0.0, 0.0, -90.0], translate = [0.0, -1.0, 0.0] }";
    let light = "[[mesh]]\nfile = \"light.obj\"\nemission = [4.0, 4.0, 4.0]\n";
    write(&dir, "light.obj", "v -0.3 1 -0.3\nv 0.3 1 -0.3\nv 0.3 1 0.3\nf 1 2 3\n");
    let built_in = write(
        &dir,
        "built-in.toml",
        &format!("{HEADER}{light}[[mesh]]\nshape = \"rectangle\"\n{transform}\n"),
    );
    let loaded = Scene::load(&built_in).unwrap_or_else(|e| panic!("{e}"));
    let positions: Vec<Vec3> = loaded
        .scene
        .shapes
        .iter()
        .filter_map(|shape| match shape {
            veach::scene::Shape::Mesh(mesh) => Some(mesh.mesh.positions.iter().copied()),
            _ => None,
        })
        .flatten()
        .collect();
    // The rectangle's corners (±1, ±1, 0), scaled by 2, turned -90° about x (y → -z), moved down 1.
    let expected = [
        Vec3::new(-2.0, -1.0, 2.0),
        Vec3::new(2.0, -1.0, 2.0),
        Vec3::new(2.0, -1.0, -2.0),
        Vec3::new(-2.0, -1.0, -2.0),
    ];
    for (corner, want) in positions[3..].iter().zip(expected) {
        assert!((*corner - want).length() < 1e-6, "{corner} against {want}");
    }
    let cube = write(&dir, "cube.toml", &format!("{HEADER}{light}[[mesh]]\nshape = \"cube\"\n"));
    assert_eq!(Scene::load(&cube).unwrap().scene.triangle_count, 1 + 12);
    let both =
        write(&dir, "both.toml", &format!("{HEADER}[[mesh]]\nshape = \"cube\"\nfile = \"light.obj\"\n"));
    let message = Scene::load(&both).err().expect("refused").to_string();
    assert!(message.ends_with(":9: a [[mesh]] needs exactly one of `file` and `shape`"), "{message}");
}
