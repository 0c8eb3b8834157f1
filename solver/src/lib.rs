//! # legsight-solver
//!
//! Forward geometry of the *hidden robot* of a Gough-Stewart platform that is controlled by
//! observing three (or more) of its leg directions: a virtual 3-UPS robot whose forward
//! geometric model is a univariate octic.
//!
//! Modules, in the order a reader meets them:
//! - [`legs`]: leg numbering and observed leg sets;
//! - [`robot`]: the six-leg geometry, the DeltaLab preset, robot files;
//! - [`pose`]: positions and unit quaternions;
//! - [`kinematics`]: inverse geometry, the GS Jacobians (eqs. 3-5), `M_n^T` (eq. 10), local FK;
//! - [`poly`], [`laguerre`], [`companion`]: small polynomials and their roots, by Laguerre's
//!   method with deflation (fast) and by a companion eigensolver (robust fallback);
//! - [`hidden`]: the hidden 3-UPS forward model (octic, back-substitution, polishing);
//! - [`rigid`]: rigid fits of platform points;
//! - [`batch`]: the JSON-lines batch input format;
//! - [`camera`]: legs seen by a camera as image lines: projection, visibility, reconstruction of
//!   the directions from limbs, and the edge-noise covariance of the rebuilt directions;
//! - [`singularity`]: Type 1 / Type 2 singularities of an observed leg set and a unit-free
//!   proximity measure;
//! - [`accuracy`]: maximal pose errors under observation errors (eq. 15);
//! - [`map`]: accuracy maps over an (x, y) grid (Fig. 4);
#![deny(missing_docs)]

pub mod accuracy;
pub mod batch;
pub mod camera;
pub mod companion;
pub mod error;
pub mod hidden;
pub mod kinematics;
pub mod laguerre;
pub mod legs;
pub mod map;
pub mod poly;
pub mod pose;
pub mod rigid;
pub mod robot;
pub mod select;
pub mod servo;
pub mod singularity;
pub mod track;

#[cfg(test)]
mod testutil;

pub use error::{Result, SolverError};
pub use legs::{LegSet, LegTriple};
pub use pose::Pose;
pub use robot::Robot;
