//! Typed errors of the solver crate.

use thiserror::Error;

/// Every way a solver call can refuse its input or fail to produce an answer.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolverError {
    /// The input is malformed or outside the domain of the model.
    #[error("invalid input: {0}")]
    InvalidInput(String),
}
