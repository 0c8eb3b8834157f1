//! End-to-end tests of the `legsight` binary, one test binary (one link for `cargo test`).

mod accuracy;
mod bad_input;
mod batch;
mod certify;
mod fk;
mod select;
mod track;
