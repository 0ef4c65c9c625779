//! Forward dynamics of the platform on elastic cables, driven by winches and a controller.
//!
//! The shape follows MuJoCo: an immutable [`SimModel`] (the body that really moves, its cables'
//! axial stiffness, damping, winch limits, the step and the integrator) and mutable data
//! ([`forward::SimData`]: what the named stages computed last) around a [`BodyState`] that the
//! integrator advances without knowing what produces the forces.
//!
//! - [`cable`]: the unilateral spring-damper `T = max(0, k (l − L0) + c (l̇ − L̇0))`, `k = EA/L0`.
//! - [`winch`]: `L0` follows its command with optional speed and acceleration limits.
//! - [`forward`]: the stages position → velocity → actuation → acceleration, ending in
//!   `M [a; α] = w_cables + w_gravity + w_applied − b(ω)` with `w_cables = −J_invᵀ T`.
//! - [`integrator`]: fixed-step RK4 (default, dt = 0.5 ms) or semi-implicit (linearised backward
//!   Euler), and [`stable_step`]: the largest step RK4 is stable for on the stiffest cables.
//! - [`plan`], [`control`]: the planned motion with its inverse dynamics, and the controllers
//!   `lengths`, `tensions`, `computed-torque`.
//! - [`run`]: the loop, samples, slack events and divergence.

pub mod cable;
pub mod control;
pub mod forward;
pub mod integrator;
pub mod model;
pub mod plan;
pub mod run;
pub mod state;
pub mod winch;

pub use cable::Damping;
pub use control::{Controller, Gains};
pub use integrator::{Divergence, IntegratorKind};
pub use model::{SimModel, SimOptions, DEFAULT_DAMPING_RATIO, DEFAULT_DT};
pub use plan::{Hold, Plan, PlanPoint};
pub use run::{simulate, RunOptions, SimResult, SimSample, SimStatus, SlackEvent};
pub use state::BodyState;
pub use winch::{CommandStats, WinchLimits};

use crate::error::Result;
use crate::kinematics::CableState;

/// The energy of the body on its cables, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    /// `½ m |v_c|² + ½ ωᵀ I ω`.
    pub kinetic: f64,
    /// `−m g · p_c` (zero at the world origin).
    pub gravity: f64,
    /// `Σ ½ k_i max(0, l_i − L0_i)²`, `k_i = EA_i / L0_i`.
    pub elastic: f64,
}

impl Energy {
    /// The sum.
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravity + self.elastic
    }
}

/// The energy of `state` with the winches at `unstretched` (m).
pub fn energy(model: &SimModel, state: &BodyState, unstretched: &[f64]) -> Result<Energy> {
    let pose = state.pose();
    let mut cables = CableState::with_capacity(model.n_cables());
    model.packed.ik_into(&pose, &mut cables)?;
    let body = &model.body;
    let elastic = cables
        .lengths
        .iter()
        .zip(unstretched)
        .zip(&model.axial_stiffness)
        .map(|((l, l0), ea)| cable::elastic_energy(l - l0, ea / l0))
        .sum();
    let p_c = pose.position + body.com_offset(&pose);
    Ok(Energy {
        kinetic: body.kinetic_energy(&pose, &state.velocity, &state.angular_velocity),
        gravity: -body.mass * model.robot.gravity.dot(&p_c),
        elastic,
    })
}

/// The stable-step estimate along a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StableStep {
    /// The highest natural frequency met, rad/s.
    pub omega_max: f64,
    /// The largest step the integrator is stable for, s (infinite for semi-implicit).
    pub dt_max: f64,
    /// When along the plan the stiffest state is, s.
    pub at: f64,
}

/// The largest stable step along `plan` (checked at `samples` + 1 evenly spaced instants): the
/// highest natural frequency of the body on cables that hold the planned tensions at the planned
/// poses, and the integrator's stability limit for it ([`SimModel::largest_stable_step`]).
pub fn stable_step(model: &SimModel, plan: &mut Plan, samples: usize) -> Result<StableStep> {
    let duration = plan.motion.duration().max(0.0);
    let mut worst = StableStep {
        omega_max: 0.0,
        dt_max: f64::INFINITY,
        at: 0.0,
    };
    let samples = samples.max(1);
    for j in 0..=samples {
        let t = duration * j as f64 / samples as f64;
        let p = plan.at(t)?;
        let l0 = control::unstretched(&p.lengths, &p.tensions, &model.axial_stiffness);
        let pose = p.state.pose;
        let omega = model.highest_frequency(&pose, &l0)?;
        let k_max = l0
            .iter()
            .zip(&model.axial_stiffness)
            .map(|(l0, ea)| ea / l0)
            .fold(0.0, f64::max);
        let dt_max = model.largest_stable_step(omega, k_max);
        if omega > worst.omega_max {
            worst = StableStep {
                omega_max: omega,
                dt_max,
                at: t,
            };
        }
        if duration == 0.0 {
            break;
        }
    }
    Ok(worst)
}
