//! End-to-end tests of the `legsight` binary, one module per command (docs/cli.md), all run
//! through the one process runner of [`runner`]. One test binary, so that `cargo test` links it
//! once: `cargo test --test cli` runs them all, `cargo test --test cli fk::` one command's.

mod runner;

mod accuracy;
mod bad_input;
mod batch;
mod certify;
mod demo;
mod fk;
mod gsfk;
mod map;
mod observe;
mod plan;
mod select;
mod simulate;
mod track;
