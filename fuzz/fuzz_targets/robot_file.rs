#![no_main]
//! Fuzz target `robot_file`: see [`legsight_fuzz::robot_file`].

libfuzzer_sys::fuzz_target!(|data: &[u8]| legsight_fuzz::robot_file(data));
