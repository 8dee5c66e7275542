//! The render session as a program that embeds veach uses it: its README example, and one
//! render of two cancelled through its own token while the other finishes.

use veach::process::cancel::Cancel;
use veach::render::RenderControl;
use veach::scene::{Origin, Scene};
use veach::session::{OutputFiles, Session, SessionError, SessionOptions};
use veach::settings::RenderSection;

use crate::support::common::{assert_lit, bundled_scene, render_settings, scratch};

#[test]
fn the_readme_example_writes_its_image() {
    let dir = scratch("session-example");
    let path = bundled_scene("cornell-box", &dir, 32, 32);
    let loaded = Scene::load(&path).unwrap();
    let overrides = RenderSection { spp: Some(16), ..Default::default() };
    let settings = loaded.settings.resolve(&overrides, &Origin::CommandLine).unwrap();
    let control = RenderControl { threads: 2, cancel: Cancel::new(), ..Default::default() };
    let session =
        Session::new(&loaded.scene, settings, SessionOptions { control, ..Default::default() }).unwrap();
    let rendered = session.run().unwrap();
    assert_lit(&rendered.result, 50, "cornell-box");
    let exr = dir.join("box.exr");
    rendered.write(&OutputFiles { exr: Some(exr.clone()), ..Default::default() }).unwrap();
    let (width, height, pixels) = veach::files::image_file::read_exr(&exr).unwrap();
    assert_eq!((width, height), (32, 32));
    assert_eq!(pixels, rendered.result.film.means(), "the EXR holds the film's means");
}

#[test]
fn cancelling_one_render_leaves_another_to_finish_to_its_own_bits() {
    let dir = scratch("session-cancel-one");
    let loaded = Scene::load(&bundled_scene("cornell-box", &dir, 32, 32)).unwrap();
    let resolve = |spp| {
        let overrides = RenderSection { spp: Some(spp), samples_per_pass: Some(1), ..Default::default() };
        loaded.settings.resolve(&overrides, &Origin::CommandLine).unwrap()
    };
    let stop = Cancel::new();
    let (stopped, finished) = std::thread::scope(|threads| {
        let long = threads.spawn(|| {
            let control = RenderControl { threads: 1, cancel: stop.clone(), ..Default::default() };
            let options = SessionOptions { control, ..Default::default() };
            Session::new(&loaded.scene, resolve(1 << 24), options).unwrap().run()
        });
        let short = threads.spawn(|| {
            let control = RenderControl { threads: 1, ..Default::default() };
            let options = SessionOptions { control, ..Default::default() };
            Session::new(&loaded.scene, resolve(8), options).unwrap().run()
        });
        let finished = short.join().unwrap();
        stop.cancel();
        (long.join().unwrap(), finished)
    });
    match stopped {
        Err(SessionError::Stopped(stopped)) => assert!(stopped.end < 1 << 24, "{stopped}"),
        Err(other) => panic!("the long render failed instead: {other}"),
        Ok(_) => panic!("the long render finished all of its samples"),
    }
    let finished = finished.unwrap().result;
    let alone = render_settings(&loaded.scene, resolve(8), 2);
    assert_lit(&finished, 50, "cornell-box");
    assert!(finished.film == alone.film, "the other render's sums differ from a render alone");
}
