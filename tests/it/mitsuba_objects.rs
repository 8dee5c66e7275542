//! Mitsuba 3 objects as the importer makes them: environment maps, crops, disks, instances and
//! shape groups, spot and directional emitters, hidden emitters and masks.

use glam::Vec3;

use crate::support::common::{scratch, stderr, veach, write};
use crate::support::mitsuba::{bundled, close, imported, path, triple};

fn numbers(value: &toml::Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_float().or(v.as_integer().map(|i| i as f64)).unwrap())
        .collect()
}

#[test]
fn envmaps_crops_disks_and_instances_import_as_mitsuba_defines_them() {
    let envmap = imported(&bundled("envmap.xml"), &[]);
    let environment = &envmap["environment"];
    assert_eq!(environment["interpolation"].as_str(), Some("bilinear"), "Mitsuba reads maps bilinearly");
    assert!(environment["file"].as_str().unwrap().ends_with("sky.exr"));
    assert_eq!(environment["scale"].as_float(), Some(1.5));
    assert_eq!(envmap["render"]["compensation"].as_bool(), Some(false), "Mitsuba's default");
    // scale x = -1, then rotate 70° clockwise about y; the translation is dropped.
    let (c, s) = ((-70f64).to_radians().cos(), (-70f64).to_radians().sin());
    let expected = [-c, 0.0, s, 0.0, 0.0, 1.0, 0.0, 0.0, s, 0.0, c, 0.0, 0.0, 0.0, 0.0, 1.0];
    let matrix = numbers(&environment["transform"]["matrix"]);
    assert!(matrix.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-6), "{matrix:?}");

    let disk = imported(&bundled("disk-crop.xml"), &[]);
    assert_eq!(numbers(&disk["film"]["crop"]), [24.0, 16.0, 64.0, 48.0]);
    assert_eq!(
        (disk["film"]["width"].as_integer(), disk["film"]["height"].as_integer()),
        (Some(96), Some(72))
    );
    let shapes: Vec<&str> =
        disk["mesh"].as_array().unwrap().iter().filter_map(|m| m["shape"].as_str()).collect();
    assert_eq!(shapes, ["disk", "disk", "cube"]);

    let instances = imported(&bundled("instances.xml"), &[]);
    let placed = instances["instance"].as_array().unwrap();
    let names: Vec<&str> = placed.iter().map(|i| i["mesh"].as_str().unwrap()).collect();
    assert_eq!(names, ["statue/0", "statue/1"]);
    for instance in placed {
        let transforms = instance["transforms"].as_array().unwrap();
        assert_eq!(transforms.len(), 3, "one per <shape type=\"instance\">");
        assert_eq!(numbers(&transforms[0]["matrix"])[3], -0.9, "the first instance moves by x = -0.9");
    }
    let named = instances["mesh"].as_array().unwrap().iter().filter(|m| m.get("name").is_some()).count();
    assert_eq!(named, 2, "the group's two shapes, each with its own to_world");
}

#[test]
fn a_shapegroup_no_instance_places_is_not_drawn_and_is_named() {
    let dir = scratch("xml-unplaced");
    let xml = write(
        &dir,
        "scene.xml",
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>\n\
         <shape type=\"shapegroup\" id=\"g\"><shape type=\"cube\"/></shape>\n<shape type=\"rectangle\"/>\n</scene>\n",
    );
    let out = dir.join("scene.toml");
    let run = veach(&["import", path(&xml), "-o", path(&out)]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(
        stderr(&run).contains(&format!("{}:3: shapegroup \"g\" has no instance", xml.display())),
        "{}",
        stderr(&run)
    );
    let scene: toml::Table = std::fs::read_to_string(&out).unwrap().parse().unwrap();
    let shapes: Vec<&str> =
        scene["mesh"].as_array().unwrap().iter().filter_map(|m| m["shape"].as_str()).collect();
    assert_eq!(shapes, ["rectangle"]);
}

#[test]
fn spot_and_directional_emitters_take_mitsubas_frames_and_defaults() {
    let dir = scratch("xml-delta-lights");
    let xml = write(
        &dir,
        "scene.xml",
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>\n\
         <shape type=\"rectangle\"/>\n\
         <emitter type=\"spot\"><rgb name=\"intensity\" value=\"2, 3, 4\"/>\n\
         <transform name=\"to_world\"><lookat origin=\"1, 2, 3\" target=\"1, 2, 0\" up=\"0, 1, 0\"/></transform></emitter>\n\
         <emitter type=\"directional\"><transform name=\"to_world\"><rotate x=\"1\" angle=\"90\"/></transform></emitter>\n\
         <emitter type=\"directional\"><vector name=\"direction\" value=\"0, 0, -2\"/>\
         <rgb name=\"irradiance\" value=\"5\"/></emitter>\n</scene>\n",
    );
    let scene = imported(&xml, &[]);
    let lights = scene["light"].as_array().unwrap();
    assert_eq!(lights[0]["type"].as_str(), Some("spot"));
    assert!(close(triple(&lights[0]["position"]), Vec3::new(1.0, 2.0, 3.0)));
    assert!(close(triple(&lights[0]["direction"]), Vec3::new(0.0, 0.0, -1.0)));
    assert!(close(triple(&lights[0]["intensity"]), Vec3::new(2.0, 3.0, 4.0)));
    assert_eq!(lights[0]["cutoff_angle"].as_float(), Some(20.0));
    assert_eq!(lights[0]["beam_width"].as_float(), Some(15.0), "3/4 of the cutoff");
    // Rotated 90° about x, the z axis the light travels along becomes −y.
    assert!(close(triple(&lights[1]["direction"]), Vec3::new(0.0, -1.0, 0.0)));
    assert!(close(triple(&lights[1]["irradiance"]), Vec3::ONE), "Mitsuba's default irradiance");
    assert!(close(triple(&lights[2]["direction"]), Vec3::new(0.0, 0.0, -2.0)));
    assert!(close(triple(&lights[2]["irradiance"]), Vec3::splat(5.0)));
}

#[test]
fn hide_emitters_is_imported_into_the_render_settings_and_booleans_ignore_case() {
    let dir = scratch("xml-hide-emitters");
    let scene = |integrator: &str| {
        let text = format!(
            "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>\n\
             <shape type=\"rectangle\"/>\n{integrator}\n</scene>\n"
        );
        imported(&write(&dir, "scene.xml", &text), &[])["render"].as_table().unwrap().clone()
    };
    let hidden =
        scene("<integrator type=\"direct\"><boolean name=\"hide_emitters\" value=\"true\"/></integrator>");
    assert_eq!(hidden["hide_emitters"].as_bool(), Some(true));
    let shown = scene("<integrator type=\"direct\"/>");
    assert!(shown.get("hide_emitters").is_none(), "the default is left out");
}

#[test]
fn a_mask_becomes_the_opacity_of_the_material_it_holds_with_a_note() {
    let dir = scratch("xml-mask");
    let xml = write(
        &dir,
        "scene.xml",
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>\n\
         <shape type=\"rectangle\"><bsdf type=\"mask\"><float name=\"opacity\" value=\"0.3\"/>\n\
         <bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf></bsdf></shape>\n\
         <shape type=\"cube\"><bsdf type=\"twosided\"><bsdf type=\"mask\">\n\
         <texture name=\"opacity\" type=\"checkerboard\"/><bsdf type=\"diffuse\"/></bsdf></bsdf></shape>\n\
         <shape type=\"disk\"><bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf></shape>\n</scene>\n",
    );
    let out = dir.join("scene.toml");
    let run = veach(&["import", path(&xml), "-o", path(&out)]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(
        stderr(&run).contains(&format!("{}:3: a mask cuts its surface out", xml.display())),
        "{}",
        stderr(&run)
    );
    let scene: toml::Table = std::fs::read_to_string(&out).unwrap().parse().unwrap();
    let materials = scene["material"].as_array().unwrap();
    assert_eq!(materials[0]["opacity"].as_float(), Some(0.3));
    assert!(materials[0].get("one_sided").is_none(), "the mask's twosided holds the diffuse");
    let texture = materials[1]["opacity_texture"].as_str().unwrap();
    assert_eq!(scene["texture"].as_array().unwrap()[0]["name"].as_str(), Some(texture));
    assert_eq!(materials[2]["opacity"].as_float(), Some(0.5), "Mitsuba's default opacity");
    assert_eq!(materials[2]["one_sided"].as_bool(), Some(true));
}
