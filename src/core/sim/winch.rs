//! Winches: each sets its cable's unstretched length `L0`, following a command.
//!
//! A command says which `L0` to reach at the end of the control period. Over every integration
//! step the winch turns at one speed, so `L0(t) = L0_k + L̇0_k (t − t_k)` within the step (the
//! stages see `L0` at their own times). Without limits the speed is the one that reaches the
//! command exactly at its time, so `L0` interpolates the commands linearly. With limits it is
//! clipped: to `±max_speed`, to a change of at most `max_accel · dt` per step, and to
//! `√(2 max_accel |error|)` so that the winch can stop at its command without overshooting.

use crate::core::error::{Error, Result};

/// Speed and acceleration limits of every winch (m/s, m/s² of unstretched length; infinite: none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchLimits {
    /// Greatest `|L̇0|`, m/s.
    pub max_speed: f64,
    /// Greatest `|L̈0|`, m/s².
    pub max_accel: f64,
}

impl Default for WinchLimits {
    fn default() -> Self {
        Self {
            max_speed: f64::INFINITY,
            max_accel: f64::INFINITY,
        }
    }
}

impl WinchLimits {
    /// Both limits positive (infinite allowed).
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("winch speed limit", self.max_speed),
            ("winch acceleration limit", self.max_accel),
        ] {
            if v.is_nan() || v <= 0.0 {
                return Err(Error::Invalid(format!(
                    "the {name} must be positive, got {v}"
                )));
            }
        }
        Ok(())
    }
}

/// The speed (m/s) a winch at `l0`, turning at `previous` speed, takes for the next step of `dt`
/// to reach `target` in `time_left` (≥ dt) seconds, within `limits`.
pub fn winch_speed(
    l0: f64,
    previous: f64,
    target: f64,
    time_left: f64,
    dt: f64,
    limits: &WinchLimits,
) -> f64 {
    let error = target - l0;
    let mut v = error / time_left.max(dt);
    if limits.max_accel.is_finite() {
        let stop = (2.0 * limits.max_accel * error.abs()).sqrt();
        v = v.clamp(-stop, stop);
    }
    v = v.clamp(-limits.max_speed, limits.max_speed);
    if limits.max_accel.is_finite() {
        let dv = limits.max_accel * dt;
        v = v.clamp(previous - dv, previous + dv);
    }
    v
}
