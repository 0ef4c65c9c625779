//! Controllers: what the winches (or the cables' force control) are told, once per control period.
//!
//! At each control instant `t_k` a controller looks at the plan and the measured state and commands
//! what the cables should do until `t_k + Δ` (Δ the control period, a whole number of integration
//! steps):
//!
//! - **lengths** (what real winches do, open loop): the unstretched length that carries the planned
//!   tension at the planned length, `L0 = l / (1 + τ/EA)` at `t_k + Δ` (pretension compensation).
//! - **tensions** (force control, as the seed's Gazebo plugin did): the planned tensions, linearly
//!   from `τ(t_k)` to `τ(t_k + Δ)`.
//! - **computed torque**: a task-space PD on the pose error plus the inverse-dynamics feed-forward,
//!   `[a; α]_des = [a; α]_plan + K_p e + K_d ė` (`e` the position error and the rotation vector of
//!   `R_plan Rᵀ`, `ė` the twist error), the tension distribution of the planned body at the measured
//!   pose and twist, then length commands as for `lengths` at the lengths predicted for `t_k + Δ`.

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
    axial_stiffness: &[f64],
    t: f64,
    t_end: f64,
    state: &BodyState,
) -> Result<Command> {
    match controller {
        Controller::Lengths => {
            let p = plan.at(t_end)?;
            Ok(Command::Lengths(unstretched(
                &p.lengths,
                &p.tensions,
                axial_stiffness,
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
            Ok(Command::Lengths(unstretched(
                &predicted,
                &tensions,
                axial_stiffness,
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
