#![no_main]
//! Fuzz target `certify_boxes`: see [`legsight_fuzz::certify_boxes`].

libfuzzer_sys::fuzz_target!(|data: &[u8]| legsight_fuzz::certify_boxes(data));
