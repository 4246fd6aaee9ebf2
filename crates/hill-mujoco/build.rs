//! Compile the MuJoCo side of the plugin (`src/plugin.c`) against the MuJoCo headers in
//! `mujoco/include`, link it into the plugin library (the cdylib) only — the rlib and the
//! unit tests stay free of MuJoCo symbols — and pass `mjVERSION_HEADER` to the Rust side.

use std::path::PathBuf;

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let include = root.join("mujoco").join("include");
    let header = include.join("mujoco").join("mujoco.h");
    for path in ["src/plugin.c", "src/hill_mujoco.h", "mujoco/include"] {
        println!("cargo:rerun-if-changed={path}");
    }
    let text = std::fs::read_to_string(&header).expect("mujoco/include/mujoco/mujoco.h exists");
    let version = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("#define mjVERSION_HEADER"))
        .map(str::trim)
        .expect("mujoco.h defines mjVERSION_HEADER");
    println!("cargo:rustc-env=HILL_MUJOCO_HEADER_VERSION={version}");

    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    cc::Build::new()
        .file("src/plugin.c")
        .include(&include)
        .include("src")
        .std("c11")
        .warnings(true)
        .extra_warnings(true)
        // mju_error unwinds through the callbacks when the caller (MuJoCo's Python
        // bindings) turns errors into exceptions.
        .flag_if_supported("-fexceptions")
        .cargo_metadata(false)
        .compile("hill_mujoco_plugin");
    // Whole archive: nothing in Rust refers to plugin.c, whose constructor registers the
    // plugin when the library is loaded.
    let archive = out.join("libhill_mujoco_plugin.a");
    println!("cargo:rustc-link-arg-cdylib=-Wl,--whole-archive");
    println!("cargo:rustc-link-arg-cdylib={}", archive.display());
    println!("cargo:rustc-link-arg-cdylib=-Wl,--no-whole-archive");
}
