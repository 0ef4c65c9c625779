//! Controllers: what the winches (or the cables' force control) are told, once per control period.
//!
//! At each control instant `t_k` a controller looks at the plan and the measured state and commands
//! what the cables should do until `t_k + Δ` (Δ the control period, a whole number of integration
//! steps):
//!
//! - **lengths** (what real winches do, open loop): the unstretched length whose spring and damper
//!   carry the planned tension at the planned length, `k (l − L0) + c (l̇ − L̇0) = τ` at `t_k + Δ`:
//!   the static `L0 = l / (1 + τ/EA)` (pretension compensation) with its stretch `l − L0` lagged
//!   by the cable's time constant `c/k` ([`DampedStretch`]), so that the damper's `c ė` does not
//!   pull more than planned while the tensions change. At rest and without damping the two are
//!   the same.
//! - **tensions** (force control, as the seed's Gazebo plugin did): the planned tensions, linearly
//!   from `τ(t_k)` to `τ(t_k + Δ)`.
//! - **computed torque**: a task-space PD on the pose error plus the inverse-dynamics feed-forward,
//!   `[a; α]_des = [a; α]_plan + K_p e + K_d ė` (`e` the position error and the rotation vector of
//!   `R_plan Rᵀ`, `ė` the twist error), the tension distribution of the planned body at the measured
//!   pose and twist, then length commands as for `lengths` (the damper compensated the same way) at
//!   the lengths predicted for `t_k + Δ`.

use nalgebra::{Vector3, Vector6};

use super::cable::unstretched_length;
use super::forward::DriveMode;
use super::plan::Plan;
use super::state::BodyState;
use crate::error::Result;

/// PD gains of computed torque per task-space axis `[x, y, z, rx, ry, rz]`: `K_p` in 1/s², `K_d`
/// in 1/s (accelerations per unit of error).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Proportional gains, 1/s².
    pub kp: Vector6<f64>,
    /// Derivative gains, 1/s.
    pub kd: Vector6<f64>,
}

impl Default for Gains {
    /// A critically damped 10 Hz loop on every axis: `K_p = ω²`, `K_d = 2ω`, ω = 20π rad/s.
    /// (A load that differs from the planned one by `Δw` leaves a steady error of about
    /// `Δw / (m K_p)`: with these gains less than the sag of open-loop length control on
    /// seed8's 6 mm Dyneema, whose stiffness per unit mass is about 2000 1/s² vertically.)
    fn default() -> Self {
        let w = 20.0 * std::f64::consts::PI;
        Self {
            kp: Vector6::repeat(w * w),
            kd: Vector6::repeat(2.0 * w),
        }
    }
}

/// Which controller drives the cables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Controller {
    /// Open-loop unstretched lengths from the plan.
    Lengths,
    /// The planned tensions, applied directly.
    Tensions,
    /// Task-space PD + inverse dynamics, then lengths.
    ComputedTorque(Gains),
}

impl Controller {
    /// `lengths`, `tensions`, `computed-torque`.
    pub fn name(&self) -> &'static str {
        match self {
            Controller::Lengths => "lengths",
            Controller::Tensions => "tensions",
            Controller::ComputedTorque(_) => "computed-torque",
        }
    }

    /// How this controller drives the cables.
    pub fn drive_mode(&self) -> DriveMode {
        match self {
            Controller::Tensions => DriveMode::Tensions,
            _ => DriveMode::Winches,
        }
    }
}

/// A controller's command for one control period.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Unstretched lengths to reach at the end of the period, m.
    Lengths(Vec<f64>),
    /// Tensions at the start and at the end of the period, N.
    Tensions(Vec<f64>, Vec<f64>),
}

/// The command of `controller` at `t` for the period until `t_end`, with the body at `state`.
pub fn command(
    controller: &Controller,
    plan: &mut Plan,
    reference: &mut DampedStretch,
    axial_stiffness: &[f64],
    t: f64,
    t_end: f64,
    state: &BodyState,
) -> Result<Command> {
    match controller {
        Controller::Lengths => {
            let p = plan.at(t_end)?;
            let static_l0 = unstretched(&p.lengths, &p.tensions, axial_stiffness);
            Ok(Command::Lengths(reference.advance(
                &p.lengths,
                &static_l0,
                axial_stiffness,
                t_end - t,
            )))
        }
        Controller::Tensions => {
            let start = plan.at(t)?.tensions.clone();
            let end = plan.at(t_end)?.tensions.clone();
            Ok(Command::Tensions(start, end))
        }
        Controller::ComputedTorque(g) => {
            let planned = plan.at(t)?.state;
            let pose = state.pose();
            let e_p = planned.pose.position - pose.position;
            let e_r = (planned.pose.rotation * pose.rotation.inverse()).scaled_axis();
            let e_v = planned.velocity - state.velocity;
            let e_w = planned.angular_velocity - state.angular_velocity;
            let pd = |k: usize, e: &Vector3<f64>, de: &Vector3<f64>, off: usize| {
                g.kp[off + k] * e[k] + g.kd[off + k] * de[k]
            };
            let a = planned.acceleration + Vector3::from_fn(|k, _| pd(k, &e_p, &e_v, 0));
            let alpha =
                planned.angular_acceleration + Vector3::from_fn(|k, _| pd(k, &e_r, &e_w, 3));
            let (tensions, lengths, speeds) =
                plan.tensions_for(&pose, &state.velocity, &state.angular_velocity, &a, &alpha)?;
            let h = t_end - t;
            let predicted: Vec<f64> = lengths
                .iter()
                .zip(&speeds)
                .map(|(l, s)| l + s * h)
                .collect();
            // As for `lengths`: the stretch that carries the tensions with the damper's pull
            // compensated, at the lengths predicted for the period's end.
            let static_l0 = unstretched(&predicted, &tensions, axial_stiffness);
            Ok(Command::Lengths(reference.advance(
                &predicted,
                &static_l0,
                axial_stiffness,
                h,
            )))
        }
    }
}

/// `L0_i = l_i / (1 + τ_i / EA_i)`, with a negative tension taken as zero.
pub fn unstretched(lengths: &[f64], tensions: &[f64], axial_stiffness: &[f64]) -> Vec<f64> {
    lengths
        .iter()
        .zip(tensions)
        .zip(axial_stiffness)
        .map(|((l, t), ea)| unstretched_length(*l, t.max(0.0), *ea))
        .collect()
}

/// The stretch the lengths controller commands, with the cables' damping compensated: the
/// stretch `e = l − L0` whose spring and damper together carry the planned tension,
/// `k e + c ė = τ`, a first-order lag of the static stretch `e_s = τ / k` with the time constant
/// `T = c / k` (a few ms), integrated exactly for `e_s` linear over each control period:
/// `e₁ = e_s1 − r T + (e₀ − e_s0 + r T) e^{−h/T}`, `r = (e_s1 − e_s0) / h`. Without damping it
/// is the static stretch.
#[derive(Debug, Clone, PartialEq)]
pub struct DampedStretch {
    damping: super::cable::Damping,
    mass_share: f64,
    /// The commanded stretch at the last control instant, m.
    stretch: Vec<f64>,
    /// The static stretch there, m.
    static_stretch: Vec<f64>,
}

impl DampedStretch {
    /// Starts on the static stretch of `lengths` held by `unstretched` (at rest or in steady
    /// motion the two agree).
    pub fn new(
        damping: super::cable::Damping,
        mass_share: f64,
        lengths: &[f64],
        unstretched: &[f64],
    ) -> Self {
        let e: Vec<f64> = lengths
            .iter()
            .zip(unstretched)
            .map(|(l, l0)| l - l0)
            .collect();
        Self {
            damping,
            mass_share,
            stretch: e.clone(),
            static_stretch: e,
        }
    }

    /// The unstretched lengths for the end of a period of `h` s, whose lengths are `lengths` and
    /// static unstretched lengths `static_l0`.
    pub fn advance(
        &mut self,
        lengths: &[f64],
        static_l0: &[f64],
        axial_stiffness: &[f64],
        h: f64,
    ) -> Vec<f64> {
        let mut out = Vec::with_capacity(lengths.len());
        for (i, ((l, l0s), ea)) in lengths
            .iter()
            .zip(static_l0)
            .zip(axial_stiffness)
            .enumerate()
        {
            let es1 = l - l0s;
            let k = ea / l0s;
            let tc = self.damping.coefficient(k, self.mass_share) / k;
            let (e0, es0) = (self.stretch[i], self.static_stretch[i]);
            let e1 = if tc > 1e-9 * h && h > 0.0 {
                let r = (es1 - es0) / h;
                let a = (-h / tc).exp();
                es1 - r * tc + (e0 - es0 + r * tc) * a
            } else {
                es1
            };
            self.stretch[i] = e1;
            self.static_stretch[i] = es1;
            out.push(l - e1);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::cable::Damping;
    use super::DampedStretch;

    /// A cable of spring rate `k` held at `L0s = 1` m whose static stretch is `es(t)`: the
    /// commanded stretch at each step of `h` over `n` steps.
    fn follow(c: f64, k: f64, h: f64, n: usize, es: impl Fn(f64) -> f64) -> Vec<f64> {
        let mut d = DampedStretch::new(Damping::Coefficient(c), 1.0, &[1.0 + es(0.0)], &[1.0]);
        (1..=n)
            .map(|j| {
                let l = 1.0 + es(j as f64 * h);
                l - d.advance(&[l], &[1.0], &[k], h)[0]
            })
            .collect()
    }

    /// On a ramp of the static stretch the commanded stretch is the exact first-order lag,
    /// `e(t) = e_s(t) − r T (1 − e^{−t/T})`, whatever the step; without damping it is the static
    /// stretch.
    #[test]
    fn a_ramp_is_lagged_exactly_and_no_damping_is_the_static_stretch() {
        let (k, c, r) = (6.0e4, 240.0, 0.02); // T = 4 ms, 20 mm/s
        let tc = c / k;
        for h in [5e-4, 3e-3] {
            let e = follow(c, k, h, 40, |t| 1e-3 + r * t);
            for (j, e) in e.iter().enumerate() {
                let t = (j + 1) as f64 * h;
                let exact = 1e-3 + r * t - r * tc * (1.0 - (-t / tc).exp());
                assert!((e - exact).abs() < 1e-15, "h {h}, t {t}: {e} vs {exact}");
            }
        }
        let e = follow(0.0, k, 1e-3, 10, |t| 1e-3 + r * t);
        for (j, e) in e.iter().enumerate() {
            assert!((e - (1e-3 + r * (j + 1) as f64 * 1e-3)).abs() < 1e-15);
        }
    }

    /// Spring and damper together carry the planned tension: `k e + c ė = k e_s` along a smooth
    /// static stretch (ė by central differences, O(h²)), where the static stretch alone would be
    /// off by `c ė_s`.
    #[test]
    fn spring_and_damper_carry_the_planned_tension() {
        let (k, c, h) = (6.0e4, 240.0, 1e-4);
        let es = |t: f64| 1e-3 + 5e-4 * (8.0 * t).sin();
        let e = follow(c, k, h, 5000, es);
        let mut worst: f64 = 0.0;
        let mut uncompensated: f64 = 0.0;
        for j in 1000..4998 {
            let t = (j + 1) as f64 * h;
            let rate = (e[j + 1] - e[j - 1]) / (2.0 * h);
            worst = worst.max((k * e[j] + c * rate - k * es(t)).abs());
            uncompensated = uncompensated.max((c * 5e-4 * 8.0 * (8.0 * t).cos()).abs());
        }
        // Measured 1.6e-6 N against 0.96 N.
        assert!(
            worst < 1e-4 && uncompensated > 0.9,
            "{worst} vs {uncompensated}"
        );
    }
}
