//! The library's version at compile time (`SF_VERSION_MAJOR`, `_MINOR`,
//! `_PATCH` in the header) and at run time (`sf_version`,
//! `sf_version_number`).
//!
//! cbindgen writes only literal constants into the header, so the three
//! numbers are literals here; the assertions below fail the build when they
//! differ from the crate's version in Cargo.toml (bump both together).

use core::ffi::{c_char, CStr};

/// The major version the header was made from (0 for 0.1.0). The shared
/// library's SONAME is `libshorefix.so.<major>`: it changes only when the ABI
/// changes incompatibly (docs/c-abi.md, "ABI policy").
pub const SF_VERSION_MAJOR: u32 = 0;
/// The minor version the header was made from (1 for 0.1.0): a newer minor
/// version of the same major only adds to the ABI.
pub const SF_VERSION_MINOR: u32 = 1;
/// The patch version the header was made from (0 for 0.1.0): fixes only, the
/// ABI unchanged.
pub const SF_VERSION_PATCH: u32 = 0;
/// `SF_VERSION_MAJOR * 10000 + SF_VERSION_MINOR * 100 + SF_VERSION_PATCH`
/// (100 for 0.1.0): what `sf_version_number()` returns for the library this
/// header belongs to, and a number to compare in `#if`.
pub const SF_VERSION_NUMBER: u32 =
    SF_VERSION_MAJOR * 10000 + SF_VERSION_MINOR * 100 + SF_VERSION_PATCH;

/// A decimal version component of Cargo's environment, at compile time.
const fn parse(s: &str) -> u32 {
    let mut rest = s.as_bytes();
    let mut n: u32 = 0;
    while let [d, tail @ ..] = rest {
        assert!(
            d.is_ascii_digit(),
            "a version component is not a decimal number"
        );
        n = n * 10 + (*d - b'0') as u32;
        rest = tail;
    }
    n
}

const _: () = assert!(
    SF_VERSION_MAJOR == parse(env!("CARGO_PKG_VERSION_MAJOR")),
    "SF_VERSION_MAJOR is not the crate's major version: update src/version.rs"
);
const _: () = assert!(
    SF_VERSION_MINOR == parse(env!("CARGO_PKG_VERSION_MINOR")),
    "SF_VERSION_MINOR is not the crate's minor version: update src/version.rs"
);
const _: () = assert!(
    SF_VERSION_PATCH == parse(env!("CARGO_PKG_VERSION_PATCH")),
    "SF_VERSION_PATCH is not the crate's patch version: update src/version.rs"
);
// Two decimal digits each for minor and patch in the packed number.
const _: () = assert!(SF_VERSION_MINOR < 100 && SF_VERSION_PATCH < 100);

/// The library version as a NUL-terminated string (same as `shorefix_core::VERSION`).
const VERSION_C: &CStr =
    match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
        Ok(s) => s,
        Err(_) => c"unknown",
    };

/// The linked library's version, e.g. `"0.1.0"`: a static NUL-terminated
/// string that the caller must not free. Never NULL.
///
/// Threads: safe to call from any thread at any time (a constant).
#[no_mangle]
pub extern "C" fn sf_version() -> *const c_char {
    VERSION_C.as_ptr()
}

/// The linked library's version as one number, `major * 10000 +
/// minor * 100 + patch` (100 for 0.1.0), to compare with the header's
/// `SF_VERSION_NUMBER`: a program built against a header of version H runs
/// with a library of version L when both have the same major version and L's
/// minor version is at least H's (docs/c-abi.md, "ABI policy").
///
/// Threads: safe to call from any thread at any time (a constant).
#[no_mangle]
pub extern "C" fn sf_version_number() -> u32 {
    SF_VERSION_NUMBER
}
