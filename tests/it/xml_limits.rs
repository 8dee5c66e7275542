//! Mitsuba XML under hostile input: limits that hold in total, not only in depth (nesting,
//! includes that repeat, elements and their line numbers), and objects told apart by their
//! place in the document, not their line.

use std::time::{Duration, Instant};

use crate::support::common::{scratch, stderr, veach, write};

fn import_error(xml: &std::path::Path) -> (String, Duration) {
    let out = xml.with_extension("toml");
    let start = Instant::now();
    let run = veach(&["import", xml.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let elapsed = start.elapsed();
    assert!(!run.status.success(), "{} should be refused", xml.display());
    assert!(!out.exists(), "nothing written for a refused scene");
    (stderr(&run), elapsed)
}

#[test]
fn deep_nesting_is_refused_before_it_is_walked() {
    let dir = scratch("xml-deep");
    for depth in [65, 10_000] {
        let text =
            format!("<scene version=\"3.0.0\">{}{}</scene>", "<a>".repeat(depth), "</a>".repeat(depth));
        let xml = write(&dir, &format!("deep{depth}.xml"), &text);
        let (error, _) = import_error(&xml);
        assert_eq!(error, format!("veach: {}:1: elements nest more than 64 deep", xml.display()));
    }
}

#[test]
fn includes_that_repeat_are_counted_in_total() {
    let dir = scratch("xml-include-bomb");
    // Each file includes the next four times: 4^15 reads unless the total is bounded.
    for i in 0..16 {
        let next =
            if i < 15 { format!("<include filename=\"b{}.xml\"/>", i + 1).repeat(4) } else { String::new() };
        write(&dir, &format!("b{i}.xml"), &format!("<scene version=\"3.0.0\">{next}</scene>"));
    }
    let (error, elapsed) = import_error(&dir.join("b0.xml"));
    assert!(
        error.ends_with("the scene reads more than 1024 files in all (includes that repeat?)"),
        "{error}"
    );
    assert!(elapsed < Duration::from_secs(10), "{elapsed:?}");
}

#[test]
fn many_siblings_take_linear_time_and_the_last_line_is_named() {
    let dir = scratch("xml-wide");
    let siblings = 200_000;
    let text = format!(
        "<scene version=\"3.0.0\">\n{}<bad/>\n</scene>\n",
        "<default name=\"a\" value=\"1\"/>\n".repeat(siblings)
    );
    let xml = write(&dir, "wide.xml", &text);
    let (error, elapsed) = import_error(&xml);
    assert_eq!(
        error,
        format!("veach: {}:{}: <bad>: not imported (veach has no equivalent)", xml.display(), siblings + 2)
    );
    assert!(elapsed < Duration::from_secs(10), "{elapsed:?}: line numbers from one pass");
}

#[test]
fn one_line_files_keep_each_shape_its_own_bsdf() {
    let dir = scratch("xml-one-line");
    write(&dir, "t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let xml = write(
        &dir,
        "mini.xml",
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>\
         <bsdf type=\"diffuse\" id=\"red\"><rgb name=\"reflectance\" value=\"1, 0, 0\"/></bsdf>\
         <bsdf type=\"diffuse\" id=\"green\"><rgb name=\"reflectance\" value=\"0, 1, 0\"/></bsdf>\
         <shape type=\"obj\"><string name=\"filename\" value=\"t.obj\"/><ref id=\"green\"/></shape>\
         <shape type=\"obj\"><string name=\"filename\" value=\"t.obj\"/><ref id=\"red\"/></shape></scene>",
    );
    let out = dir.join("mini.toml");
    let run = veach(&["import", xml.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let scene: toml::Table = std::fs::read_to_string(&out).unwrap().parse().unwrap();
    let albedo_of = |mesh: usize| {
        let name = scene["mesh"][mesh]["material"].as_str().unwrap();
        let materials = scene["material"].as_array().unwrap();
        materials.iter().find(|m| m["name"].as_str() == Some(name)).unwrap()["albedo"].clone()
    };
    assert_eq!(albedo_of(0), toml::Value::try_from([0.0, 1.0, 0.0]).unwrap(), "green");
    assert_eq!(albedo_of(1), toml::Value::try_from([1.0, 0.0, 0.0]).unwrap(), "red");
}

#[test]
fn file_names_with_newlines_quotes_and_hashes_stay_names() {
    let dir = scratch("xml-odd-names");
    let include = "i\nlight_selection = \"uniform\"\n#\".xml";
    write(&dir, include, "<scene version=\"3.0.0\"><shape type=\"cube\"/></scene>");
    let scene = format!(
        "<scene version=\"3.0.0\"><include filename=\"{}\"/>\
         <sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor></scene>",
        include.replace('\n', "&#10;").replace('"', "&quot;")
    );
    let xml = write(&dir, "s\nx #\".xml", &scene);
    let out = dir.join("s.toml");
    let run = veach(&["import", xml.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let text = std::fs::read_to_string(&out).unwrap();
    let table: toml::Table = text.parse().unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert!(!text.lines().any(|line| line.starts_with("light_selection")), "{text}");
    assert!(table.get("light_selection").is_none() && table["render"].get("light_selection").is_none());
    assert_eq!(table["mesh"].as_array().unwrap().len(), 1, "the included cube");
}

#[test]
fn a_scene_without_an_integrator_is_imported_with_a_note() {
    let dir = scratch("xml-no-integrator");
    let xml = write(
        &dir,
        "s.xml",
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor></scene>",
    );
    let out = dir.join("s.toml");
    let run = veach(&["import", xml.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let note = format!(
        "veach: note: {}:1: no <integrator>: Mitsuba's default is a path tracer; veach renders the direct illumination",
        xml.display()
    );
    assert!(stderr(&run).lines().any(|line| line == note), "{}", stderr(&run));
}
