//! Puts memory.x on the linker's search path (cortex-m-rt's link.x includes it)
//! and links the prebuilt static library `libshorefix_ffi.a`.
//!
//! The library's folder is `SHOREFIX_FFI_LIB_DIR`, by default the one
//! `scripts/test-ffi.sh` builds into:
//! `../../target/ffi/thumbv7em-none-eabihf/release`, made by
//! `cargo rustc -p shorefix-ffi --release --target thumbv7em-none-eabihf
//! --target-dir target/ffi --lib --crate-type staticlib --features panic-handler`.

use std::env;
use std::fs;
use std::path::PathBuf;

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR is set by cargo"));
    fs::copy("memory.x", out.join("memory.x")).expect("memory.x is readable");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");

    let manifest = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let lib_dir = match env::var_os("SHOREFIX_FFI_LIB_DIR") {
        Some(d) => PathBuf::from(d),
        None => manifest.join("../../target/ffi/thumbv7em-none-eabihf/release"),
    };
    let lib = lib_dir.join("libshorefix_ffi.a");
    assert!(
        lib.exists(),
        "{} not found: build it first (see build.rs docs) or set SHOREFIX_FFI_LIB_DIR",
        lib.display()
    );
    println!("cargo:rustc-link-search=native={}", lib_dir.display());
    println!("cargo:rustc-link-lib=static=shorefix_ffi");
    println!("cargo:rerun-if-changed={}", lib.display());
    println!("cargo:rerun-if-env-changed=SHOREFIX_FFI_LIB_DIR");
}
