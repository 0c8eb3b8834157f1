//! Integration tests of the solver library from outside, as a user calls it: the properties of
//! the hidden forward model over random robots, poses and leg triples ([`properties`]), and the
//! cross-check against the independent homotopy solver PHCpack ([`phcpack`]); the same for the
//! GS platform's own forward geometry ([`gs_properties`], [`gs_phcpack`]). One test binary,
//! so that `cargo test` links it once.

#[path = "../common/mod.rs"]
mod common;

mod gs_phcpack;
mod gs_properties;
mod phcpack;
mod properties;
