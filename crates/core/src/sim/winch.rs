//! Winches: each sets its cable's unstretched length `L0`, following a reference.
//!
//! A winch is a position-controlled drive that turns at one speed over every integration step,
//! so `L0(t) = L0_k + L̇0_k (t − t_k)` within the step (the stages see `L0` at their own times).
//! Its controller hands it a reference `r(t)`: where `L0` should be at the start and at the end
//! of the step. The winch follows it as a feed-forward-plus-catch-up loop with its limits as
//! saturations (the usual servo structure; a real drive takes position, speed and acceleration
//! references and saturates its speed and torque):
//!
//! ```text
//! v = v_ff + v_fb,   v_ff = (r(t_k + dt) − r(t_k)) / dt,   v_fb = sign(e) · v_stop(|e|),   e = r(t_k) − L0_k
//! v ← clamp(v, v_{k−1} ± a_max dt),   v ← clamp(v, ±v_max)
//! ```
//!
//! - `v_ff` is the reference's own speed over the step: the one speed that moves a winch that is
//!   on its reference to the reference's next value. A reference within the limits (`|ṙ| ≤ v_max`
//!   and its speed changing by at most `a_max dt` from step to step, i.e. `|r̈| ≤ a_max`) is
//!   therefore followed exactly: the error stays zero, no saturation acts.
//! - `v_fb` brings an error back to zero as fast as the limits allow and without overshoot: the
//!   time-optimal (bang-bang) law of the discrete winch. Relative to the reference the winch may
//!   change its speed by `δ = a' dt` per step, `a' = a_max − |r̈|` (what is left once the reference
//!   is followed; at least a tenth of `a_max`). From a relative speed of `q δ` (q = n + f) the
//!   shortest stop covers `n q − n(n+1)/2` steps of `δ dt`, so the largest speed from which an error
//!   of `ε δ dt` can still be met exactly solves `q + n q − n(n+1)/2 = ε`:
//!   `n = ⌊(√(1 + 8ε) − 1)/2⌋`, `q = (ε + n(n+1)/2)/(n + 1)` ([`stopping_speed`]). Following it, `q`
//!   falls by exactly one each step and the last step lands on the reference (`q = ε < 1`).
//!   Without an acceleration limit the error is closed in one step, `v_fb = e / dt`.
//!
//! This replaces a law that aimed at the command at the end of the control period and clipped the
//! speed to `√(2 a_max |error|)`, so that a winch following a moving command was held to a crawl
//! (the error to a moving command is only `v dt`).

// `!(x > 0.0)` on purpose: unlike `x <= 0.0` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::error::{Error, Result};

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

    /// Whether either limit is finite.
    pub fn is_limited(&self) -> bool {
        self.max_speed.is_finite() || self.max_accel.is_finite()
    }
}

/// A winch's reference over one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// `r(t_k)`, m.
    pub start: f64,
    /// `r(t_k + dt)`, m.
    pub end: f64,
    /// The reference's acceleration, m/s² (the margin the catch-up leaves for following it).
    pub accel: f64,
}

impl Reference {
    /// The reference's speed over the step, m/s.
    pub fn speed(&self, dt: f64) -> f64 {
        (self.end - self.start) / dt
    }
}

/// The least share of `a_max` the catch-up may use, whatever the reference's acceleration.
const MIN_SPARE: f64 = 0.1;

/// The largest speed (m/s) from which a winch that may change its speed by `accel · dt` per step
/// can still cover exactly `distance` (m, ≥ 0) and stop (see the module docs); never more than
/// `distance / dt`, so the last step lands.
pub fn stopping_speed(distance: f64, accel: f64, dt: f64) -> f64 {
    if !(distance > 0.0) {
        return 0.0;
    }
    let quantum = accel * dt;
    let eps = distance / (quantum * dt);
    let mut n = ((1.0 + 8.0 * eps).sqrt() - 1.0).div_euclid(2.0).max(0.0);
    // The rounding of the square root may put n one off.
    while n > 0.0 && n * (n + 1.0) / 2.0 > eps {
        n -= 1.0;
    }
    while (n + 1.0) * (n + 2.0) / 2.0 <= eps {
        n += 1.0;
    }
    let q = (eps + n * (n + 1.0) / 2.0) / (n + 1.0);
    (q * quantum).min(distance / dt)
}

/// The speed (m/s) a winch at `l0`, turning at `previous` speed, takes for the next step of `dt`
/// to follow `reference` within `limits`.
pub fn winch_speed(
    l0: f64,
    previous: f64,
    reference: &Reference,
    dt: f64,
    limits: &WinchLimits,
) -> f64 {
    let feedforward = reference.speed(dt);
    let error = reference.start - l0;
    let catch_up = if limits.max_accel.is_finite() {
        let spare = (limits.max_accel - reference.accel.abs()).max(MIN_SPARE * limits.max_accel);
        error.signum() * stopping_speed(error.abs(), spare, dt)
    } else {
        error / dt
    };
    let mut v = feedforward + catch_up;
    if limits.max_accel.is_finite() {
        let dv = limits.max_accel * dt;
        v = v.clamp(previous - dv, previous + dv);
    }
    v.clamp(-limits.max_speed, limits.max_speed)
}

/// The winch references of a run, per step: the speed `Δr / dt`, its change (acceleration) and the
/// change of that (jerk); all zero under force control.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CommandStats {
    /// Greatest `|ṙ|`, m/s.
    pub max_speed: f64,
    /// Greatest `|r̈|`, m/s².
    pub max_accel: f64,
    /// Greatest `|r⃛|`, m/s³.
    pub max_jerk: f64,
    /// Greatest rate of change of a planned tension between control instants (length control),
    /// N/s.
    pub max_tension_rate: f64,
}

/// The winches of a run and their reference: linear over each control period, from where the
/// last period's reference ended (`from`, at `t_from`) to the new command (`target`, at
/// `t_command`); past the last command (the plan has ended) it holds the last target.
#[derive(Debug, Clone)]
pub struct Winches {
    from: Vec<f64>,
    target: Vec<f64>,
    t_from: f64,
    t_command: f64,
    speeds: Vec<f64>,
    feedforward: Vec<f64>,
    /// Each reference's acceleration over the last step, m/s².
    accels: Vec<f64>,
    steps: usize,
    stats: CommandStats,
}

impl Winches {
    /// Winches at rest at `l0` (m), on their reference.
    pub fn new(l0: &[f64]) -> Self {
        Self {
            from: l0.to_vec(),
            target: l0.to_vec(),
            t_from: 0.0,
            t_command: 0.0,
            speeds: vec![0.0; l0.len()],
            feedforward: vec![0.0; l0.len()],
            accels: vec![0.0; l0.len()],
            steps: 0,
            stats: CommandStats::default(),
        }
    }

    /// A command given at `t`: reach `target` (m) at `t_end`.
    pub fn command(&mut self, t: f64, t_end: f64, target: Vec<f64>) {
        self.from = std::mem::replace(&mut self.target, target);
        self.t_from = t;
        self.t_command = t_end;
    }

    /// The reference at `t`, m.
    pub fn reference(&self, i: usize, t: f64) -> f64 {
        let period = self.t_command - self.t_from;
        if !(period > 0.0) {
            return self.target[i];
        }
        let f = ((t - self.t_from) / period).min(1.0);
        self.from[i] + (self.target[i] - self.from[i]) * f
    }

    /// Sets the winches moving at their reference's speed over `[t, t + dt]` (within the speed
    /// limit): for a run that starts in motion, or in the plan's state, on its reference.
    pub fn start_on_reference(&mut self, t: f64, dt: f64, limits: &WinchLimits) {
        for i in 0..self.speeds.len() {
            let ff = (self.reference(i, t + dt) - self.reference(i, t)) / dt;
            self.speeds[i] = ff.clamp(-limits.max_speed, limits.max_speed);
            self.feedforward[i] = ff;
        }
    }

    /// The speeds (m/s) for the step `[t, t + dt]` of winches at `l0` (m) within `limits`; its
    /// reference counts in the stats when the step is `taken` (the speeds at a run's last instant
    /// only rate the damper for the forces reported there).
    pub fn step_speeds(
        &mut self,
        l0: &[f64],
        t: f64,
        dt: f64,
        limits: &WinchLimits,
        taken: bool,
    ) -> &[f64] {
        for (i, &l0) in l0.iter().enumerate() {
            let (start, end) = (self.reference(i, t), self.reference(i, t + dt));
            let ff = (end - start) / dt;
            let accel = (ff - self.feedforward[i]) / dt;
            self.feedforward[i] = ff;
            let st = &mut self.stats;
            if taken {
                st.max_speed = st.max_speed.max(ff.abs());
                st.max_accel = st.max_accel.max(accel.abs());
                if self.steps > 0 {
                    st.max_jerk = st.max_jerk.max(((accel - self.accels[i]) / dt).abs());
                }
            }
            self.accels[i] = accel;
            let reference = Reference { start, end, accel };
            self.speeds[i] = winch_speed(l0, self.speeds[i], &reference, dt, limits);
        }
        self.steps += 1;
        &self.speeds
    }

    /// The references' greatest speed, acceleration and jerk so far (the jerk from the second
    /// step on: the first step's acceleration is measured from the speed the winches started at).
    pub fn command_stats(&self) -> CommandStats {
        self.stats
    }

    /// The speeds of the last step, m/s.
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stopping speed is the discrete bang-bang law: from it, decelerating by `a dt` a step
    /// and landing with the last step, the winch covers the distance exactly.
    #[test]
    fn stopping_speed_covers_the_distance_exactly() {
        let (a, dt) = (5.0, 1e-3);
        for &d in &[1e-9, 3.3e-6, 5e-6, 1.2e-4, 0.01, 0.37, 2.0] {
            let mut v = stopping_speed(d, a, dt);
            let mut left = d;
            let mut steps = 0;
            while left > 0.0 && steps < 100_000 {
                left -= v * dt;
                let next = stopping_speed(left, a, dt);
                assert!(v - next <= a * dt * (1.0 + 1e-9), "{d}: {v} -> {next}");
                v = next;
                steps += 1;
            }
            assert!(left.abs() < 1e-12 * d.max(1e-6), "{d}: {left}");
        }
    }
}
