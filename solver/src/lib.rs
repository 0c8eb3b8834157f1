//! # legsight-solver
//!
//! Forward geometry of the *hidden robot* of a Gough-Stewart platform that is controlled by
//! observing three (or more) of its leg directions: a virtual 3-UPS robot whose forward
//! geometric model is a univariate octic.
//!
//! The data flow reads top down: observations -> the hidden forward model -> tracking and
//! accuracy -> selection -> simulation. Modules, in that order:
//!
//! - [`legs`]: leg numbering (1..6 to the user), observed leg sets and triples;
//! - [`robot`]: the six-leg geometry, the DeltaLab preset, robot files (TOML / JSON);
//! - [`pose`]: platform poses (position and unit quaternion);
//! - [`kinematics`]: inverse geometry, the GS Jacobians (eqs. 3-5), `M_n^T` (eq. 10), local FK;
//! - [`hidden`]: the hidden 3-UPS forward model (eq. 14): all 8 assembly modes, their
//!   certificates ([`hidden::certified`]) and redundant (4-6 leg) observations;
//! - [`gs`]: the Gough-Stewart platform's own forward geometry (all 40 assembly modes,
//!   certified) and its comparison with the hidden robot's;
//! - [`roots`]: the two root finders of its octic and the [`RootFinder`] choice;
//! - [`rigid`]: the pose that carries platform points onto measured points;
//! - [`batch`]: the JSON-lines batch input of `legsight fk --batch`;
//! - [`track`]: assembly modes followed along a motion (continuation, collisions);
//! - [`camera`]: legs seen by a camera as image lines: projection, visibility, reconstruction of
//!   the directions from limbs, and the edge-noise covariance of the rebuilt directions;
//! - [`singularity`]: Type 1 / Type 2 singularities of an observed leg set and a unit-free
//!   proximity measure;
//! - [`accuracy`]: maximal pose errors under observation errors (eq. 15);
//! - [`map`]: accuracy maps over an (x, y) grid (Fig. 4);
//! - [`select`]: which legs to observe for a motion (Section IV.B);
//! - [`servo`]: the visual servo simulated on the real robot (Sections II.C, V);
//! - [`trajectory`]: quintic pose trajectories through waypoints and the leg directions they
//!   ask for; [`plan`]: which legs to observe along a trajectory, and where to switch;
//! - [`error`]: the error type of every fallible call.
//!
//! The user's path is re-exported at the root: [`Robot`], [`Pose`], [`LegSet`],
//! [`LegTriple`], [`RootFinder`], [`SolverError`] and [`Result`].
//!
//! ```
//! use legsight_solver::{LegTriple, Pose, Robot, hidden};
//! let robot = Robot::deltalab();
//! let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
//! let fk = hidden::solve_at_pose(&robot, legs, &Pose::from_position(-0.1, 0.1, 0.3)).unwrap();
//! assert_eq!((fk.solutions.len(), fk.n_real()), (8, 2));
//! ```
#![deny(missing_docs)]

pub mod accuracy;
pub mod batch;
pub mod camera;
pub mod error;
// Index loops over small fixed-size arrays read as the formulas do (docs/gs.md).
#[allow(clippy::needless_range_loop, clippy::manual_memcpy)]
pub mod gs;
pub mod hidden;
pub mod kinematics;
pub mod legs;
pub mod map;
pub mod plan;
pub(crate) mod poly;
pub mod pose;
pub mod rigid;
pub mod robot;
pub mod roots;
pub mod select;
pub mod servo;
pub mod singularity;
pub mod track;
pub mod trajectory;

#[cfg(test)]
mod testutil;

pub use error::{Result, SolverError};
pub use legs::{LegSet, LegTriple};
pub use pose::Pose;
pub use robot::Robot;
pub use roots::RootFinder;
