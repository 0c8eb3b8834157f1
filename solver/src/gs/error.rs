//! Typed errors of the GS forward geometry (the same one-line style as
//! [`crate::SolverError`], which converts into [`GsError::Solver`]).

use crate::error::SolverError;
use thiserror::Error;

/// Every way a GS forward-geometry call can refuse its input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GsError {
    /// Leg lengths that are not six, not finite or not positive.
    #[error("invalid leg lengths: {0}")]
    InvalidLengths(String),
    /// A robot description that is malformed or degenerate (coincident legs, zero size ...).
    #[error("invalid robot: {0}")]
    InvalidRobot(String),
    /// A pose that is not finite or whose quaternion is not unit.
    #[error("invalid pose: {0}")]
    InvalidPose(String),
    /// A malformed input record (batch line).
    #[error("{0}")]
    InvalidInput(String),
    /// An error of the shared solver code (robot files, poses, hidden-robot solves).
    #[error(transparent)]
    Solver(#[from] SolverError),
}

/// Shorthand for results of the GS module.
pub type GsResult<T> = std::result::Result<T, GsError>;
