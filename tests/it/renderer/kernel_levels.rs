//! The tile kernels compiled for each instruction-set level this CPU has, against the
//! baseline (x86-64) kernel: the same arithmetic in the same order, so the same bits.

use veach::render::RenderControl;
use veach::scene::Scene;
use veach::session::{Session, SessionOptions};
use veach::settings::Method;
use veach::settings::RenderSection;
use veach::simd::Isa;

use crate::support::common::{assert_lit, bits, bundled_scene, every_method, scratch};

#[test]
fn every_kernel_level_gives_the_baseline_bits() {
    let dir = scratch("kernel-levels");
    let levels = Isa::available();
    eprintln!("kernel levels on {}: {levels:?}", veach::simd::cpu_model());
    for name in ["cornell-box", "veach-mis", "env-spheres", "many-lights"] {
        let loaded = Scene::load(&bundled_scene(name, &dir, 24, 16)).unwrap();
        for packets in [true, false] {
            for configuration in every_method(2) {
                let overrides = RenderSection { packets: Some(packets), seed: Some(3), ..configuration };
                let settings =
                    loaded.settings.resolve(&overrides, &veach::scene::Origin::CommandLine).unwrap();
                let render = |isa: Isa| {
                    let control = RenderControl { threads: 2, isa, ..Default::default() };
                    let options = SessionOptions { control, ..Default::default() };
                    Session::new(&loaded.scene, settings, options).unwrap().run().unwrap()
                };
                let baseline = render(Isa::Baseline);
                assert_eq!(baseline.stats.kernels, "x86-64");
                // BSDF sampling alone finds the small lights in few pixels at 2 spp.
                if configuration.method != Some(Method::Bsdf) {
                    assert_lit(&baseline.result, 20, &format!("{name}, {configuration:?}"));
                }
                for &level in &levels[1..] {
                    let rendered = render(level);
                    assert_eq!(rendered.stats.kernels, level.name());
                    let what = format!("{name}, packets {packets}, {configuration:?}, {level}");
                    assert_eq!(bits(&rendered.result), bits(&baseline.result), "{what}");
                    assert_eq!(rendered.result.rays, baseline.result.rays, "{what}: ray counts");
                }
            }
        }
    }
}
