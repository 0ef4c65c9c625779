//! The one error type of the solver core.
//!
//! Errors are for bad input: a malformed model, a pose the kinematics cannot serve, a problem whose
//! dimensions do not match. An infeasible tension distribution or a grasp that slips is *not* an
//! error: solvers report those as a status on their result.

use thiserror::Error;

/// Everything that can go wrong in the solver core because of its input.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The robot model (a TOML file, a built-in or an edited one) is not valid.
    #[error("invalid robot model{}: {message}", location.as_ref().map(|l| format!(" ({l})")).unwrap_or_default())]
    Model {
        /// Where: a file name, and line/column when the parser knows them.
        location: Option<String>,
        /// What is wrong, and what to do about it.
        message: String,
    },
    /// A number given by the user is NaN or infinite where a finite value is needed.
    #[error("{what} must be a finite number, got {}", Short(*value))]
    NonFinite {
        /// The quantity, e.g. "position x".
        what: String,
        /// The value as given.
        value: f64,
    },
    /// A list has the wrong number of entries.
    #[error("{what} needs {expected} values, got {got}")]
    WrongCount {
        /// The quantity, e.g. "cable lengths".
        what: String,
        /// How many are needed.
        expected: usize,
        /// How many were given.
        got: usize,
    },
    /// A quaternion of (near) zero norm cannot be a rotation.
    #[error("the quaternion (w, x, y, z) = {0:?} has zero norm; give a non-zero quaternion")]
    ZeroQuaternion([f64; 4]),
    /// The pose puts a platform point where the kinematics cannot serve it.
    #[error("{0}")]
    Pose(String),
    /// Any other invalid argument.
    #[error("{0}")]
    Invalid(String),
}

/// A number as messages show it: as Rust writes it between 1e-4 and 1e6 (and 0), in short
/// scientific form beyond (`1e300`, not three hundred digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Short(pub f64);

impl std::fmt::Display for Short {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// Result type of the solver core.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that `value` is finite; names it `what` in the error otherwise.
pub fn finite(what: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite {
            what: what.to_string(),
            value,
        })
    }
}
