#![no_main]
//! Fuzz target `poly_roots`: see [`legsight_fuzz::poly_roots`].

libfuzzer_sys::fuzz_target!(|data: &[u8]| legsight_fuzz::poly_roots(data));
