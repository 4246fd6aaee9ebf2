//! Build the MuJoCo plugin library (`crates/hill-mujoco`, `libhill_mujoco.so`) and place it
//! in the Python package's sources (`python/hill/`), from where maturin ships it in the
//! wheel next to the extension module: one `pip install` (from the repository, the sdist
//! or a wheel) gives both `hill._hill` and the plugin `import hill.mujoco` loads.
//!
//! The plugin is its own shared library (MuJoCo `dlopen`s it, C programs load it too), so
//! it cannot be a dependency of this crate; it is built by a nested `cargo build --release`
//! for the same target, in its own target directory beside this build's (shared by every
//! profile, so `cargo clippy`, `cargo doc` and the wheel build reuse one plugin build).
//! Always optimised: the plugin runs inside every MuJoCo step. Linux only (the plugin's
//! link step uses GNU ld options); elsewhere the package builds without it.

use std::env;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The plugin library's file name.
const LIBRARY: &str = "libhill_mujoco.so";

fn main() {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let crates = manifest.parent().expect("crates/hill-py has a parent").to_path_buf();
    let plugin = crates.join("hill-mujoco");
    let package =
        crates.parent().expect("the crates folder has a parent").join("python").join("hill");
    for dir in ["hill-mujoco", "hill-core", "hill-ode"] {
        println!("cargo:rerun-if-changed={}", crates.join(dir).display());
    }
    let target = env::var("TARGET").expect("cargo sets it");
    if env::var("CARGO_CFG_TARGET_OS").as_deref() != Ok("linux") {
        println!("cargo:warning=the MuJoCo plugin is built for Linux only; skipped for {target}");
        return;
    }
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets it"));
    // OUT_DIR is <dir>/<profile>/build/<package>-<hash>/out; the plugin builds in <dir>.
    let target_dir = out.ancestors().nth(4).unwrap_or(&out).join("hill-mujoco-plugin");
    let cargo = env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "--lib", "--manifest-path"])
        .arg(plugin.join("Cargo.toml"))
        .args(["--target", &target, "--target-dir"])
        .arg(&target_dir)
        // This build's wrappers (clippy-driver under `cargo clippy`) and target settings
        // are not the plugin's.
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CARGO_TARGET_DIR")
        .env_remove("CARGO_BUILD_TARGET")
        .env_remove("CARGO_PRIMARY_PACKAGE")
        .stdout(Stdio::null())
        .status()
        .expect("cargo runs");
    assert!(status.success(), "building the MuJoCo plugin (crates/hill-mujoco) failed");
    let built = target_dir.join(&target).join("release").join(LIBRARY);
    let shipped = package.join(LIBRARY);
    copy_if_changed(&built, &shipped);
    // A removed or replaced copy is rebuilt.
    println!("cargo:rerun-if-changed={}", shipped.display());
}

/// Copy `from` to `to` unless `to` already has the same bytes; the new file replaces the
/// old by a rename, so a process that has the old one loaded keeps its copy.
fn copy_if_changed(from: &Path, to: &Path) {
    let new = std::fs::read(from).unwrap_or_else(|e| panic!("{}: {e}", from.display()));
    if std::fs::read(to).is_ok_and(|old| old == new) {
        return;
    }
    let partial = to.with_file_name(".libhill_mujoco.partial.so");
    std::fs::write(&partial, new).unwrap_or_else(|e| panic!("{}: {e}", partial.display()));
    std::fs::rename(&partial, to).unwrap_or_else(|e| panic!("{}: {e}", to.display()));
}
