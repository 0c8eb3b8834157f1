#![no_main]
//! Fuzz target `batch_line`: see [`legsight_fuzz::batch_line`].

libfuzzer_sys::fuzz_target!(|data: &[u8]| legsight_fuzz::batch_line(data));
