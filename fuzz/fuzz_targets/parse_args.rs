#![no_main]
//! Fuzz target `parse_args`: see [`legsight_fuzz::parse_args`].

libfuzzer_sys::fuzz_target!(|data: &[u8]| legsight_fuzz::parse_args(data));
