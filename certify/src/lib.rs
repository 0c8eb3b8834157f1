//! # legsight-certify
//!
//! Rigorous certification of zeros of small square systems of equations, real (`ℝᴺ`) or
//! complex (`ℂᴺ`), by the Krawczyk operator over outward-rounded interval arithmetic.
//!
//! - [`interval`]: [`Interval`], a portable interval type; every operation widens its result by
//!   one ulp outward with `f64::next_down` / `f64::next_up`, so it needs no rounding-mode control
//!   and no special CPU flags.
//! - [`complex`]: [`ComplexInterval`], rectangular complex intervals.
//! - [`linalg`]: const-generic interval vectors/matrices on the stack and the floating-point
//!   matrix inverse used as preconditioner.
//! - [`system`]: the [`IntervalSystem`] and [`ComplexIntervalSystem`] traits, and the real form
//!   [`RealForm`] of a complex system.
//! - [`krawczyk`]: the operator `K(X) = y − C f(y) + (I − C F'(X))(X − y)` and the test
//!   `K(X) ⊆ interior(X)` ⇒ exactly one zero in `X`.
//! - [`certificate`]: [`certify`] / [`certify_complex`] (ε-inflation from an approximate zero to a
//!   [`Certificate`]), realness proofs, disjointness and the completeness check
//!   [`check_solution_set`] against a caller-supplied Bézout bound.
//! - [`poly`]: [`ComplexQuadraticSystem`], dense quadratic systems.
//!
//! The crate knows nothing about the application: it proves "these boxes are pairwise
//! disjoint and each holds exactly one zero"; what the zeros mean is the caller's business.
//!
//! ```
//! use legsight_certify::{certify_complex, check_solution_set, CertifyOptions,
//!                        ComplexQuadraticSystem, Realness};
//! use num_complex::Complex64;
//! // z² + 1 = 0 as a 1×1 quadratic system: roots ±i, Bézout number 2.
//! let c = |re, im| Complex64::new(re, im);
//! let sys = ComplexQuadraticSystem::new([[[c(1.0, 0.0)]]], [[c(0.0, 0.0)]], [c(1.0, 0.0)]);
//! let o = CertifyOptions::default();
//! let certs = [certify_complex(&sys, &[c(0.0, 1.0)], &o), certify_complex(&sys, &[c(0.0, -1.0)], &o)];
//! assert!(certs.iter().all(|k| k.realness == Realness::ProvedNonReal));
//! assert!(check_solution_set(&certs, 2).complete);
//! ```
#![deny(missing_docs)]
// Small fixed-size linear algebra reads best with explicit indices over several arrays.
#![allow(clippy::needless_range_loop)]

pub mod certificate;
pub mod complex;
pub mod error;
pub mod interval;
pub mod krawczyk;
pub mod linalg;
pub mod poly;
mod scalar;
pub mod system;

pub use certificate::{
    CertStatus, Certificate, CertifiedBox, CertifyOptions, ComplexCertificate, NotProvedReason,
    Realness, SolutionSetReport, boxes_disjoint, certify, certify_complex, check_solution_set,
    complex_boxes_disjoint,
};
pub use complex::ComplexInterval;
pub use error::{IntervalError, KrawczykError};
pub use interval::Interval;
pub use poly::ComplexQuadraticSystem;
pub use system::{ComplexIntervalSystem, IntervalSystem, RealForm};
