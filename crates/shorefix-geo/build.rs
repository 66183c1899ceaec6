//! Links the system PROJ (libproj, at least 9.1) found by pkg-config.
//!
//! proj-sys is used with its `nobuild` feature (its pre-generated bindings,
//! no build script), so this crate says where libproj is. A PROJ older than
//! 9.1, or none, is a build error saying what to install.

/// The oldest PROJ whose C API has every function this crate calls
/// (Debian 12's libproj-dev is 9.1.1).
const MIN_PROJ: &str = "9.1";

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=PKG_CONFIG_PATH");
    match pkg_config::Config::new()
        .atleast_version(MIN_PROJ)
        .probe("proj")
    {
        Ok(_) => {}
        Err(e) => {
            eprintln!(
                "shorefix-geo needs the PROJ library, version {MIN_PROJ} or later, found by \
                 pkg-config as `proj`: install libproj-dev (Debian, Ubuntu) or proj (Homebrew); \
                 pkg-config said: {e}"
            );
            std::process::exit(1);
        }
    }
}
