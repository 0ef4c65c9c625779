//! Straight elastic cables: the unstretched length a winch must wind.
//!
//! A straight cable of unstretched length `L0` under tension `τ` stretches to `l = L0 (1 + τ/EA)`
//! (Hooke's law with the axial stiffness `EA`), so the winch must pay out `L0 = l / (1 + τ/EA)` to
//! reach the geometric length `l` at that tension. Over a frictionless pulley the tension is the
//! same along the wrapped arc, so the same formula holds for the whole winch length. The cable
//! directions (and so the statics) are those of the ideal model. A cable cannot push: a negative
//! tension (the pseudo-inverse can give one) is slack, reported as `L0 = l`.

use crate::robot::Robot;

/// `L0 = l / (1 + τ/EA)` for one cable; `τ < 0` counts as 0 (slack).
pub fn unstretched_length(length: f64, tension: f64, axial_stiffness: f64) -> f64 {
    length / (1.0 + tension.max(0.0) / axial_stiffness)
}

/// The unstretched lengths of `robot`'s cables at `lengths` (m) and `tensions` (N).
pub fn unstretched_lengths(robot: &Robot, lengths: &[f64], tensions: &[f64]) -> Vec<f64> {
    robot
        .cables
        .iter()
        .zip(lengths.iter().zip(tensions))
        .map(|(c, (&l, &t))| unstretched_length(l, t, c.properties.axial_stiffness))
        .collect()
}
