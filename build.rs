//! Finds Debian's Embree, binds the headers that were found, compiles the C shim and
//! checks that the Rust layouts of the shared structs equal the C compiler's.

#[path = "ffi/discover.rs"]
mod discover;

use std::env;
use std::path::{Path, PathBuf};
use std::process::{self, Command};

fn main() {
    for var in ["EMBREE_DIR", "EMBREE_VERSION", "LIBCLANG_PATH"] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    for file in ["ffi/veach_embree.h", "ffi/shim.c", "ffi/size_probe.c", "ffi/discover.rs"] {
        println!("cargo:rerun-if-changed={file}");
    }

    let embree_dir = env::var_os("EMBREE_DIR").map(PathBuf::from);
    let forced = env::var("EMBREE_VERSION").ok();
    let system: Vec<PathBuf> = discover::SYSTEM_INCLUDE_DIRS.iter().map(PathBuf::from).collect();
    let install = match discover::discover(embree_dir.as_deref(), forced.as_deref(), &system) {
        Ok(install) => install,
        Err(message) => fail(&message),
    };
    println!("cargo:rerun-if-changed={}", install.header().display());

    let out_dir = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let major_define = format!("VEACH_EMBREE_MAJOR={}", install.major);

    link(&install);
    compile_shim(&install);
    generate_bindings(&install, &major_define, &out_dir);
    write_c_sizes(&install, &major_define, &out_dir);
    println!("cargo:rustc-env=VEACH_EMBREE_MAJOR={}", install.major);
}

fn fail(message: &str) -> ! {
    eprintln!("{message}");
    process::exit(1);
}

fn link(install: &discover::EmbreeInstall) {
    if let Some(lib_dir) = &install.lib_dir {
        println!("cargo:rustc-link-search=native={}", lib_dir.display());
        println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());
    }
    println!("cargo:rustc-link-lib=dylib={}", install.library_name());
}

fn compile_shim(install: &discover::EmbreeInstall) {
    cc::Build::new()
        .file("ffi/shim.c")
        .include("ffi")
        .include(&install.include_dir)
        .define("VEACH_EMBREE_MAJOR", Some(install.major.to_string().as_str()))
        .warnings(true)
        .flag_if_supported("-Wno-unused-parameter")
        .compile("veach_shim");
}

fn generate_bindings(install: &discover::EmbreeInstall, major_define: &str, out_dir: &Path) {
    let bindings = bindgen::Builder::default()
        .header("ffi/veach_embree.h")
        .clang_arg(format!("-I{}", install.include_dir.display()))
        .clang_arg(format!("-D{major_define}"))
        .allowlist_function("rtc.*|veach_.*")
        .allowlist_type("RTC.*")
        .allowlist_var("RTC.*")
        .default_enum_style(bindgen::EnumVariation::Rust { non_exhaustive: false })
        .derive_default(true)
        .layout_tests(false)
        .generate()
        .unwrap_or_else(|error| {
            fail(&format!("veach: bindgen failed on {}: {error}", install.header().display()))
        });
    bindings
        .write_to_file(out_dir.join("embree_bindings.rs"))
        .unwrap_or_else(|error| fail(&format!("veach: cannot write bindings: {error}")));
}

/// Compiles and runs `ffi/size_probe.c` with the build's C compiler.
fn write_c_sizes(install: &discover::EmbreeInstall, major_define: &str, out_dir: &Path) {
    let probe = out_dir.join("size_probe");
    let compiler = cc::Build::new().get_compiler();
    let status = compiler
        .to_command()
        .arg("ffi/size_probe.c")
        .arg("-Iffi")
        .arg(format!("-I{}", install.include_dir.display()))
        .arg(format!("-D{major_define}"))
        .arg("-o")
        .arg(&probe)
        .status()
        .unwrap_or_else(|error| fail(&format!("veach: cannot run the C compiler: {error}")));
    if !status.success() {
        fail("veach: ffi/size_probe.c did not compile against the Embree headers");
    }
    let output = Command::new(&probe)
        .output()
        .unwrap_or_else(|error| fail(&format!("veach: cannot run the size probe: {error}")));
    std::fs::write(out_dir.join("c_sizes.rs"), output.stdout)
        .unwrap_or_else(|error| fail(&format!("veach: cannot write c_sizes.rs: {error}")));
}
