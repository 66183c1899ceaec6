//! Gives the shared library its SONAME on Linux and the other ELF systems:
//! `libshorefix.so.<major>` (`libshorefix.so.0` for 0.1.0), the name the
//! installed library carries (the CMake build at the repository root installs
//! `libshorefix_ffi.so` as `libshorefix.so.<version>` with the links
//! `libshorefix.so.<major>` and `libshorefix.so`). Programs linked against it
//! record that name and run with any later library of the same major
//! version (docs/c-abi.md, "ABI policy").

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let elf = matches!(
        os.as_str(),
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd" | "dragonfly"
    );
    if elf {
        let major = std::env::var("CARGO_PKG_VERSION_MAJOR").unwrap_or_else(|_| "0".into());
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libshorefix.so.{major}");
    }
}
