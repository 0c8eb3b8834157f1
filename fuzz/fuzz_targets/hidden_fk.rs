#![no_main]
//! Fuzz target `hidden_fk`: see [`legsight_fuzz::hidden_fk`].

libfuzzer_sys::fuzz_target!(|data: &[u8]| legsight_fuzz::hidden_fk(data));
