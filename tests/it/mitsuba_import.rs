//! Mitsuba 3 scene files: imported to veach scene files that render the same bits, each
//! transform form and fov axis as Mitsuba defines it, parameters, includes and references.

use std::path::{Path, PathBuf};

use glam::Vec3;

use crate::support::common::{scratch, stderr, veach, write};
use crate::support::mitsuba::{bundled, close, imported, path, triple};

#[test]
fn the_thesis_scene_and_its_import_render_the_same_bits() {
    let dir = scratch("thesis-xml");
    for scene in ["thesis-mis.xml", "shapes-and-lights.xml", "envmap.xml", "disk-crop.xml", "instances.xml"] {
        let xml = bundled(scene);
        let (from_xml, from_toml) = (dir.join("xml.exr"), dir.join("toml.exr"));
        // A -D the scene does not read is refused, so width is given only where it is read.
        let reads_width = std::fs::read_to_string(&xml).unwrap().contains("$width");
        let small: &[&str] = if reads_width { &["-D", "spp=4", "-D", "width=48"] } else { &["-D", "spp=4"] };
        let run = veach(&[&["render", path(&xml), "-o", path(&from_xml)], small].concat());
        assert!(run.status.success(), "{}", stderr(&run));
        let toml = dir.join(scene.replace(".xml", ".toml"));
        // Written beside the XML's meshes' folder names: the import names them from `dir`.
        let import = veach(&[&["import", path(&xml), "-o", path(&toml)], small].concat());
        assert!(import.status.success(), "{}", stderr(&import));
        let run = veach(&["render", path(&toml), "-o", path(&from_toml)]);
        assert!(run.status.success(), "{}", stderr(&run));
        assert!(
            std::fs::read(&from_xml).unwrap() == std::fs::read(&from_toml).unwrap(),
            "{scene}: same bits"
        );
    }
    let thesis = imported(
        &{
            let copy = dir.join("thesis.xml");
            let text = std::fs::read_to_string(bundled("thesis-mis.xml")).unwrap();
            std::fs::write(
                &copy,
                text.replace("../../scenes", &format!("{}/scenes", env!("CARGO_MANIFEST_DIR"))),
            )
            .unwrap();
            copy
        },
        &[],
    );
    let lights = thesis["light"].as_array().unwrap();
    let radii: Vec<f64> = lights.iter().map(|l| l["radius"].as_float().unwrap()).collect();
    assert_eq!(radii, [0.03, 0.1, 0.3, 0.9]);
    let alphas: Vec<f64> =
        thesis["material"].as_array().unwrap().iter().filter_map(|m| m.get("alpha")?.as_float()).collect();
    assert_eq!(alphas, [0.2, 0.07, 0.02, 0.005]);
    assert_eq!(thesis["render"]["spp"].as_integer(), Some(16), "the <default> spp");
}

const SENSOR_HEAD: &str = "<scene version=\"3.0.0\">\n<sensor type=\"perspective\">\n";
const SENSOR_TAIL: &str = "<film type=\"hdrfilm\"><integer name=\"width\" value=\"300\"/><integer name=\"height\" value=\"200\"/><rfilter type=\"box\"/></film>\n</sensor>\n</scene>\n";

fn camera_of(dir: &Path, name: &str, sensor: &str) -> toml::Table {
    let xml = write(dir, &format!("{name}.xml"), &format!("{SENSOR_HEAD}{sensor}{SENSOR_TAIL}"));
    imported(&xml, &[])["camera"].as_table().unwrap().clone()
}

#[test]
fn every_fov_axis_and_camera_transform_is_mitsubas() {
    let dir = scratch("xml-camera");
    let fov = |axis: &str| -> f64 {
        let sensor =
            format!("<float name=\"fov\" value=\"60\"/><string name=\"fov_axis\" value=\"{axis}\"/>\n");
        camera_of(&dir, axis, &sensor)["fov"].as_float().unwrap()
    };
    let vertical =
        |tangent_ratio: f64| 2.0 * ((30f64).to_radians().tan() * tangent_ratio).atan().to_degrees();
    let close_fov = |a: f64, b: f64| (a - b).abs() < 1e-4;
    assert!(close_fov(fov("y"), 60.0));
    assert!(close_fov(fov("x"), vertical(200.0 / 300.0)));
    assert!(close_fov(fov("smaller"), 60.0));
    assert!(close_fov(fov("larger"), vertical(200.0 / 300.0)));
    assert!(close_fov(fov("diagonal"), vertical(200.0 / (300f64.hypot(200.0)))));
    // Mitsuba's default axis is x.
    let default = camera_of(&dir, "default", "<float name=\"fov\" value=\"60\"/>\n");
    assert!(close_fov(default["fov"].as_float().unwrap(), vertical(200.0 / 300.0)));

    // No fov: Mitsuba's 50 mm lens, 39.5978° across this 300 x 200 film (its x_fov), and its clip
    // planes; the clip planes and focus distance as given.
    let lens = camera_of(&dir, "lens", "<float name=\"focus_distance\" value=\"3\"/>\n");
    let x_fov = 2.0 * ((lens["fov"].as_float().unwrap().to_radians() / 2.0).tan() * 1.5).atan().to_degrees();
    assert!(close_fov(x_fov, 39.59775161743164), "{x_fov}");
    assert_eq!((lens["near_clip"].as_float(), lens["far_clip"].as_float()), (Some(0.01), Some(1e4)));
    let clipped = camera_of(&dir, "clip", "<float name=\"fov\" value=\"40\"/><float name=\"near_clip\" value=\"10\"/><float name=\"far_clip\" value=\"2800\"/>\n");
    assert_eq!((clipped["near_clip"].as_float(), clipped["far_clip"].as_float()), (Some(10.0), Some(2800.0)));

    let lookat = "<float name=\"fov\" value=\"40\"/><transform name=\"to_world\"><lookat origin=\"1, 2, 3\" target=\"1, 2, 0\" up=\"0, 1, 0\"/></transform>\n";
    let camera = camera_of(&dir, "lookat", lookat);
    assert!(close(triple(&camera["eye"]), Vec3::new(1.0, 2.0, 3.0)));
    assert!(close(triple(&camera["target"]), Vec3::new(1.0, 2.0, 2.0)));
    assert!(close(triple(&camera["up"]), Vec3::Y));
    // The same camera from steps: the default camera looks down +z; turned 180° about y, it
    // looks down -z, then moved to (1, 2, 3).
    let steps = "<float name=\"fov\" value=\"40\"/><transform name=\"to_world\"><rotate y=\"1\" angle=\"180\"/><translate x=\"1\" y=\"2\" z=\"3\"/></transform>\n";
    let camera = camera_of(&dir, "steps", steps);
    assert!(close(triple(&camera["eye"]), Vec3::new(1.0, 2.0, 3.0)));
    assert!(close(triple(&camera["target"]), Vec3::new(1.0, 2.0, 2.0)));
    let matrix = "<float name=\"fov\" value=\"40\"/><transform name=\"to_world\"><matrix value=\"-1 0 0 1  0 1 0 2  0 0 -1 3  0 0 0 1\"/></transform>\n";
    let camera = camera_of(&dir, "matrix", matrix);
    assert!(close(triple(&camera["target"]), Vec3::new(1.0, 2.0, 2.0)));
    let mirrored = write(&dir, "mirror.xml", &format!("{SENSOR_HEAD}<float name=\"fov\" value=\"40\"/><transform name=\"to_world\"><scale x=\"-1\"/></transform>\n{SENSOR_TAIL}"));
    let run = veach(&["import", path(&mirrored), "-o", path(&dir.join("mirror.toml"))]);
    assert!(
        stderr(&run)
            .ends_with(":2: the sensor's to_world must be a rotation and translation (no mirror, no shear)"),
        "{}",
        stderr(&run)
    );
}

#[test]
fn shape_transforms_compose_in_mitsubas_order() {
    let dir = scratch("xml-shapes");
    let xml = write(
        &dir,
        "scene.xml",
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>\n\
         <shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"2\"/><translate x=\"1\"/></transform></shape>\n\
         <shape type=\"rectangle\"><transform name=\"to_world\"><translate x=\"1\"/><scale value=\"2\"/></transform></shape>\n\
         <shape type=\"rectangle\"><transform name=\"to_world\"><rotate z=\"1\" angle=\"90\"/><translate x=\"1\"/></transform></shape>\n\
         </scene>\n",
    );
    let scene = imported(&xml, &[]);
    let meshes = scene["mesh"].as_array().unwrap();
    let matrix = |index: usize| -> Vec<f64> {
        meshes[index]["transform"]["matrix"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_float().unwrap())
            .collect()
    };
    // Each step multiplies from the left: scale then translate moves by 1, translate then scale by 2.
    assert_eq!(matrix(0)[3], 1.0);
    assert_eq!(matrix(1)[3], 2.0);
    let rotated = matrix(2);
    assert!((rotated[4] - 1.0).abs() < 1e-6 && rotated[0].abs() < 1e-6, "x turns into y: {rotated:?}");
    assert_eq!(meshes[0]["shape"].as_str(), Some("rectangle"));
    assert_eq!(scene["material"][0]["albedo"].as_array().unwrap().len(), 3, "Mitsuba's default BSDF");
}

#[test]
fn parameters_includes_and_references_resolve() {
    let dir = scratch("xml-parameters");
    write(&dir, "materials.xml", "<scene version=\"3.0.0\">\n<bsdf type=\"diffuse\" id=\"paint\"><rgb name=\"reflectance\" value=\"$grey\"/></bsdf>\n</scene>\n");
    let xml = write(
        &dir,
        "scene.xml",
        "<scene version=\"3.0.0\">\n<default name=\"grey\" value=\"0.25\"/>\n<default name=\"spp\" value=\"8\"/>\n<include filename=\"materials.xml\"/>\n\
         <sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/><sampler type=\"independent\"><integer name=\"sample_count\" value=\"$spp\"/></sampler></sensor>\n\
         <shape type=\"cube\"><ref id=\"paint\"/></shape>\n\
         <shape type=\"rectangle\"><bsdf type=\"twosided\"><ref id=\"paint\"/></bsdf></shape>\n</scene>\n",
    );
    let scene = imported(&xml, &["-D", "spp=32"]);
    assert_eq!(scene["render"]["spp"].as_integer(), Some(32), "-D wins over <default>");
    assert_eq!(triple(&scene["material"][0]["albedo"]), Vec3::splat(0.25), "the included, referenced BSDF");
    let albedo_of = |name: &str| {
        let materials = scene["material"].as_array().unwrap();
        triple(&materials.iter().find(|m| m["name"].as_str() == Some(name)).unwrap()["albedo"])
    };
    let wrapped = scene["mesh"][1]["material"].as_str().unwrap();
    assert_eq!(
        albedo_of(wrapped),
        Vec3::splat(0.25),
        "a twosided BSDF holding a reference is the referenced BSDF"
    );
    // An area emitter defined at the top and referred to by a shape, as Mitsuba's cbox-rgb.xml does.
    let glowing = write(&dir, "glowing.xml", "<scene version=\"3.0.0\">\n<emitter type=\"area\" id=\"glow\"><rgb name=\"radiance\" value=\"4, 3, 2\"/></emitter>\n\
         <sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>\n<shape type=\"rectangle\"><ref id=\"glow\"/></shape>\n</scene>\n");
    assert_eq!(triple(&imported(&glowing, &[])["mesh"][0]["emission"]), Vec3::new(4.0, 3.0, 2.0));
    // An emitter's BSDF is dropped; a note says so unless it is black, as exporters write it.
    for (bsdf, noted) in [
        ("", true),
        ("<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.2\"/></bsdf>", true),
        ("<bsdf type=\"twosided\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0, 0, 0\"/></bsdf></bsdf>", false),
        ("<bsdf type=\"diffuse\"><float name=\"reflectance\" value=\"0\"/></bsdf>", false),
        ("<bsdf type=\"conductor\"/>", true),
    ] {
        let lamp = write(&dir, "lamp.xml", &format!("<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>\n\
             <shape type=\"sphere\">{bsdf}<emitter type=\"area\"/></shape>\n</scene>\n"));
        let run = veach(&["import", path(&lamp), "-o", path(&dir.join("lamp.toml"))]);
        assert!(run.status.success(), "{}", stderr(&run));
        assert_eq!(stderr(&run).contains("an emitter reflects nothing in veach"), noted, "{bsdf}");
    }
    // Any object kind defined at the top and referred to inside another, as Mitsuba's
    // documentation scenes define their sampler.
    let sampled = write(&dir, "sampled.xml", "<scene version=\"3.0.0\">\n<sampler type=\"independent\" id=\"mine\"><integer name=\"sample_count\" value=\"16\"/></sampler>\n\
         <sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/><ref id=\"mine\"/></sensor>\n</scene>\n");
    let sampled = imported(&sampled, &[]);
    assert_eq!(sampled["render"]["spp"].as_integer(), Some(16));
    assert_eq!(sampled["film"]["filter"].as_str(), Some("gaussian"), "Mitsuba's default rfilter");
    for (rfilter, radius) in [
        ("<rfilter type=\"tent\"/>", 1.0),
        ("<rfilter type=\"tent\"><float name=\"radius\" value=\"1.5\"/></rfilter>", 1.5),
    ] {
        let tent = write(
            &dir,
            "tent.xml",
            &format!(
                "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>\
             <film type=\"hdrfilm\">{rfilter}</film></sensor>\n</scene>\n"
            ),
        );
        let film = imported(&tent, &[])["film"].clone();
        assert_eq!((film["filter"].as_str(), film["filter_radius"].as_float()), (Some("tent"), Some(radius)));
    }
    let undefined = write(&dir, "undefined.xml", "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"$fov\"/></sensor>\n</scene>\n");
    let run = veach(&["import", path(&undefined), "-o", path(&dir.join("u.toml"))]);
    assert_eq!(
        stderr(&run),
        format!(
            "veach: {}:2: $fov is not defined: add <default name=\"fov\" value=\"...\"/> or -D fov=VALUE",
            undefined.display()
        )
    );
}

/// Files are found as Mitsuba's resolver finds them: the newest `<path>` folder that holds the
/// file first, then the scene's own folder; an include too.
#[test]
fn search_paths_find_files_newest_first() {
    let dir = scratch("xml-search-paths");
    for folder in ["older", "newer", "parts"] {
        std::fs::create_dir_all(dir.join(folder)).unwrap();
    }
    let triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    for file in ["a.obj", "b.obj", "older/a.obj", "older/b.obj", "newer/a.obj"] {
        write(&dir, file, triangle);
    }
    write(&dir, "parts/lens.xml", "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n</scene>\n");
    let xml = write(
        &dir,
        "scene.xml",
        "<scene version=\"3.0.0\">\n<path value=\"older\"/>\n<path value=\"newer\"/>\n<path value=\"parts\"/>\n<include filename=\"lens.xml\"/>\n\
         <shape type=\"obj\"><string name=\"filename\" value=\"a.obj\"/></shape>\n\
         <shape type=\"obj\"><string name=\"filename\" value=\"b.obj\"/></shape>\n</scene>\n",
    );
    let scene = imported(&xml, &[]);
    let file = |index: usize| PathBuf::from(scene["mesh"][index]["file"].as_str().unwrap());
    assert_eq!(file(0), std::path::absolute(dir.join("newer/a.obj")).unwrap());
    assert_eq!(
        file(1),
        std::path::absolute(dir.join("older/b.obj")).unwrap(),
        "older, before the scene's own folder"
    );
    let missing =
        write(&dir, "missing.xml", "<scene version=\"3.0.0\">\n<path value=\"nowhere\"/>\n</scene>\n");
    let run = veach(&["import", path(&missing), "-o", path(&dir.join("m.toml"))]);
    assert_eq!(stderr(&run), format!("veach: {}:2: <path>: folder \"nowhere\" not found", missing.display()));
}

#[test]
fn a_path_traced_scene_renders_its_direct_illumination_only_when_asked() {
    let dir = scratch("xml-direct-only");
    let text = std::fs::read_to_string(bundled("shapes-and-lights.xml")).unwrap().replace(
        "<integrator type=\"direct\"/>",
        "<integrator type=\"path\"><integer name=\"max_depth\" value=\"8\"/></integrator>",
    );
    std::fs::copy(bundled("floor.obj"), dir.join("floor.obj")).unwrap();
    let xml = write(&dir, "path.xml", &text);
    let out = dir.join("o.exr");
    let refused = veach(&["render", path(&xml), "-o", path(&out), "-D", "spp=1"]);
    assert!(stderr(&refused).ends_with(":9: <integrator type=\"path\"> with max_depth 8: veach renders direct illumination (max_depth 2); --direct-only renders this scene's direct illumination"), "{}", stderr(&refused));
    let stats = dir.join("stats.json");
    let flags = ["-D", "spp=1", "--direct-only", "--stats", path(&stats)];
    let run = veach(&[&["render", path(&xml), "-o", path(&out)], &flags[..]].concat());
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(String::from_utf8_lossy(&run.stdout)
        .contains("the direct illumination of a path-traced scene (--direct-only)"));
    let recorded: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    assert_eq!(recorded["direct_only"], true, "--stats says so too");
}

/// An `aov` or `moment` integrator renders as the integrator it holds, the same bits, with a note.
#[test]
fn wrapped_integrators_render_as_the_one_they_hold() {
    let dir = scratch("xml-wrapped");
    std::fs::copy(bundled("floor.obj"), dir.join("floor.obj")).unwrap();
    let text = std::fs::read_to_string(bundled("shapes-and-lights.xml")).unwrap();
    let plain = write(&dir, "plain.xml", &text);
    let render = |xml: &Path, out: &str| {
        let run = veach(&["render", path(xml), "-o", path(&dir.join(out)), "-D", "spp=2"]);
        assert!(run.status.success(), "{}", stderr(&run));
        (stderr(&run), std::fs::read(dir.join(out)).unwrap())
    };
    let (_, expected) = render(&plain, "plain.exr");
    for (kind, inside) in [("aov", "<string name=\"aovs\" value=\"dd.y:depth\"/>"), ("moment", "")] {
        let wrapped = text.replace(
            "<integrator type=\"direct\"/>",
            &format!("<integrator type=\"{kind}\">{inside}<integrator type=\"direct\"/></integrator>"),
        );
        let xml = write(&dir, &format!("{kind}.xml"), &wrapped);
        let (notes, image) = render(&xml, &format!("{kind}.exr"));
        assert!(image == expected, "{kind}: the held integrator's bits");
        assert!(
            notes.contains(&format!("<integrator type=\"{kind}\"> rendered as the integrator it holds")),
            "{notes}"
        );
    }
}

/// A mesh file without normals is shaded smooth, as Mitsuba computes them, unless
/// `face_normals` asks for facets.
#[test]
fn meshes_without_normals_get_mitsubas_vertex_normals() {
    let dir = scratch("xml-vertex-normals");
    // A tent of two triangles meeting at a ridge: facets are lit alike on each side, smooth
    // normals vary across them.
    write(
        &dir,
        "tent.obj",
        "v -1 0 -1\nv -1 0 1\nv 0 0.5 1\nv 0 0.5 -1\nv 1 0 1\nv 1 0 -1\nf 1 2 3\nf 1 3 4\nf 4 3 5\nf 4 5 6\n",
    );
    let scene = |face_normals: &str| {
        format!("<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"50\"/><transform name=\"to_world\"><lookat origin=\"0, 3, 0.01\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform><film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/><integer name=\"height\" value=\"8\"/></film></sensor>\n\
             <shape type=\"obj\"><string name=\"filename\" value=\"tent.obj\"/>{face_normals}</shape>\n<emitter type=\"constant\"/>\n</scene>\n")
    };
    let smooth = write(&dir, "smooth.xml", &scene(""));
    let faceted = write(&dir, "faceted.xml", &scene("<boolean name=\"face_normals\" value=\"true\"/>"));
    assert_eq!(imported(&smooth, &[])["mesh"][0]["compute_normals"].as_bool(), Some(true));
    assert_eq!(imported(&faceted, &[])["mesh"][0].get("compute_normals"), None);
    let render = |xml: &Path| {
        let out = xml.with_extension("exr");
        let run = veach(&["render", path(xml), "-o", path(&out), "--spp", "4"]);
        assert!(run.status.success(), "{}", stderr(&run));
        std::fs::read(out).unwrap()
    };
    assert!(render(&smooth) != render(&faceted), "computed normals shade the tent smooth");
}

#[test]
fn batch_renders_a_mitsuba_scene_as_render_does() {
    let dir = scratch("xml-batch");
    std::fs::copy(bundled("floor.obj"), dir.join("floor.obj")).unwrap();
    std::fs::copy(bundled("shapes-and-lights.xml"), dir.join("scene.xml")).unwrap();
    let jobs =
        write(&dir, "jobs.toml", "[[job]]\nname = \"xml\"\nscene = \"scene.xml\"\nrender = { spp = 4 }\n");
    let out = dir.join("out");
    let run = veach(&["batch", path(&jobs), "-o", path(&out)]);
    assert!(run.status.success(), "{}", stderr(&run));
    let alone = dir.join("alone.exr");
    assert!(veach(&["render", path(&dir.join("scene.xml")), "--spp", "4", "-o", path(&alone)])
        .status
        .success());
    assert!(std::fs::read(&alone).unwrap() == std::fs::read(out.join("xml/image.exr")).unwrap());
}
