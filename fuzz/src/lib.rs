//! The fuzz targets' checks, one function per target. `checks.rs` is also
//! compiled into the stable test `crates/shorefix-lut/tests/fuzz_regressions.rs`,
//! which replays the saved inputs of `tests/data/fuzz/` through the same checks.

pub mod checks;
