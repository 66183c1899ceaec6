//! `shorefix_fuzz::checks::points` on every input (see there for what is checked).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| shorefix_fuzz::checks::points(data));
