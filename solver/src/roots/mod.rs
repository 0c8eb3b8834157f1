//! Roots of real polynomials of small degree, and the choice between the two root finders of the
//! hidden forward model.
//!
//! - [`laguerre`]: Laguerre's method with deflation — fast; the default first try.
//! - [`companion`]: the eigenvalues of the balanced companion matrix by a Francis double-shift
//!   QR — the reference method, robust on clustered and multiple roots; the automatic fallback
//!   of the default and the only method of [`RootFinder::Companion`].
//!
//! Both take the coefficients in ascending order (`c_0 + c_1 x + ... + c_n x^n`, `c_n != 0`)
//! and write the `n` complex roots into a caller's buffer.
//!
//! ```
//! use legsight_solver::roots::{companion, laguerre};
//! use num_complex::Complex64;
//! // (x - 1)(x - 2)(x - 3) = x^3 - 6x^2 + 11x - 6
//! let c = [-6.0, 11.0, -6.0, 1.0];
//! let mut out = [Complex64::new(0.0, 0.0); 3];
//! for n in [laguerre::roots_into(&c, &mut out, true).unwrap(), companion::roots_into(&c, &mut out).unwrap()] {
//!     assert_eq!(n, 3);
//!     let mut re: Vec<f64> = out.iter().map(|z| z.re).collect();
//!     re.sort_by(f64::total_cmp);
//!     assert!((re[0] - 1.0).abs() < 1e-12 && (re[2] - 3.0).abs() < 1e-12);
//! }
//! ```

pub mod companion;
pub mod laguerre;

/// Which root finder solves the octic of the hidden forward model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RootFinder {
    /// Laguerre's method first; when it fails, or its solutions do not pass the checks of the
    /// solver (a lost or duplicated solution, a Newton run that does not converge), the
    /// companion eigensolver, then the recovery of [`crate::hidden`].
    #[default]
    Laguerre,
    /// The companion eigensolver from the start (then the same recovery).
    Companion,
}

impl RootFinder {
    /// The name used on the command line: `laguerre` or `companion`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Laguerre => "laguerre",
            Self::Companion => "companion",
        }
    }
}

impl std::str::FromStr for RootFinder {
    type Err = crate::SolverError;

    fn from_str(s: &str) -> crate::Result<Self> {
        match s {
            "laguerre" => Ok(Self::Laguerre),
            "companion" => Ok(Self::Companion),
            other => Err(crate::SolverError::InvalidParameter(format!(
                "unknown root finder '{other}' (expected laguerre or companion)"
            ))),
        }
    }
}
