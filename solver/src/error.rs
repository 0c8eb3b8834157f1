//! Typed errors of the solver crate.

use thiserror::Error;

/// Every way a solver call can refuse its input or fail to produce an answer.
///
/// The messages are one line and name the offending item, so a command-line front end can
/// print them as they are.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolverError {
    /// A leg number outside 1..=6, a repeated leg, or a leg set of the wrong size.
    #[error("invalid leg set: {0}")]
    InvalidLegs(String),
    /// A leg direction that is zero, not finite or not a unit vector.
    #[error("invalid direction: {0}")]
    InvalidDirection(String),
    /// A pose that is not finite or whose quaternion is not (close to) unit.
    #[error("invalid pose: {0}")]
    InvalidPose(String),
    /// A robot description that is malformed or geometrically degenerate.
    #[error("invalid robot: {0}")]
    InvalidRobot(String),
    /// A camera description that is malformed or degenerate, or image lines that are not
    /// lines (see [`crate::camera`]).
    #[error("invalid camera: {0}")]
    InvalidCamera(String),
    /// Image lines given as limbs that are not usable: not lines, or two limbs that cannot
    /// make a leg direction.
    #[error("invalid limbs: {0}")]
    InvalidLimbs(String),
    /// A leg that the camera cannot observe (hidden, outside the image, behind the camera).
    #[error("not observable: leg {leg}: {reason}")]
    Unobservable {
        /// 1-based leg number.
        leg: usize,
        /// Why (e.g. which limb shows how many pixels).
        reason: String,
    },
    /// A malformed input record (batch line, file).
    #[error("{0}")]
    InvalidInput(String),
    /// A numerical parameter outside its domain (a tolerance, a gain, a grid size ...).
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// The input describes a degenerate configuration for which the model is undefined.
    #[error("degenerate configuration: {0}")]
    Degenerate(String),
    /// The requested motion cannot be made by the controller or followed by continuation
    /// (e.g. a leg that starts 90 degrees or more from its goal direction).
    #[error("unreachable: {0}")]
    Unreachable(String),
    /// An iterative method did not converge within its iteration cap.
    #[error("no convergence: {0}")]
    NoConvergence(String),
    /// A picture or data file could not be drawn or written.
    #[error("output: {0}")]
    Output(String),
}

impl From<std::io::Error> for SolverError {
    /// An I/O error while writing an output file.
    fn from(e: std::io::Error) -> Self {
        SolverError::Output(e.to_string())
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, SolverError>;
