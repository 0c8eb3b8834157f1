//! Error types.

use thiserror::Error;

/// Errors of interval construction and checked interval operations.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum IntervalError {
    /// The endpoints do not describe a non-empty set of reals (NaN, `lo > hi`, `lo = +∞` or
    /// `hi = -∞`).
    #[error("invalid interval bounds [{lo}, {hi}]")]
    InvalidBounds {
        /// Requested lower endpoint.
        lo: f64,
        /// Requested upper endpoint.
        hi: f64,
    },
    /// The divisor interval contains zero.
    #[error("interval division by an interval containing zero")]
    DivisionByZero,
}

/// Why a Krawczyk operator could not be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum KrawczykError {
    /// The expansion point `y` is not in the box `X` (the mean-value argument needs `y ∈ X`).
    #[error("expansion point outside the box")]
    PointOutsideBox,
    /// The box, the point or an evaluation of the system is not finite.
    #[error("non-finite box, point or system value")]
    NonFinite,
    /// The point Jacobian `F'(y)` is numerically singular, so no preconditioner was built.
    #[error("point Jacobian numerically singular")]
    Singular,
}
