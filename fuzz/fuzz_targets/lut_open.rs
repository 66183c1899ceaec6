//! `shorefix_fuzz::checks::lut_open` on every input (see there for what is checked).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| shorefix_fuzz::checks::lut_open(data));
