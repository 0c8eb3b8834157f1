//! # legsight-solver
//!
//! Forward geometry of the *hidden robot* of a Gough-Stewart platform that is controlled by
//! observing three (or more) of its leg directions: a virtual 3-UPS robot whose forward
//! geometric model is a univariate octic.
#![deny(missing_docs)]

pub mod companion;
pub mod error;

pub use error::SolverError;
