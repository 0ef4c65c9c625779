//! Fixed-step integrators. They know nothing of cables or controllers: they advance a
//! [`BodyState`] with the rates a [`Dynamics`] gives them.
//!
//! - **RK4**, classical fourth order, the quaternion integrated as four numbers and normalised at
//!   the end of each step (a projection that keeps the order). Stable while `ω_max h ≤ 2.83`.
//! - **Semi-implicit**: linearised backward Euler on the velocities (Baraff & Witkin 1998;
//!   MuJoCo's `implicit` integrator treats its damping the same way). With the mass matrix `M`, the
//!   stiffness `K = −∂w/∂x` and the damping `D = −∂w/∂ξ` at the start of the step,
//!   `(M + h D + h² K) Δξ = h (M ξ̇ − h K ξ)`, then `ξ ← ξ + Δξ` and the pose moves with the new
//!   twist (`q ← exp(h ω) q`). Unconditionally stable for the linearised cables, first order: for
//!   stiff cables and long steps, not for accuracy.

use nalgebra::{Matrix6, UnitQuaternion, Vector6};

use super::state::{BodyRate, BodyState};

/// Which integrator advances the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegratorKind {
    /// Classical fourth-order Runge–Kutta.
    Rk4,
    /// Linearised backward Euler on the velocities.
    SemiImplicit,
}

impl IntegratorKind {
    /// `rk4` or `semi-implicit`.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Rk4 => "rk4",
            IntegratorKind::SemiImplicit => "semi-implicit",
        }
    }
}

impl std::str::FromStr for IntegratorKind {
    type Err = crate::Error;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "rk4" => Ok(IntegratorKind::Rk4),
            "semi-implicit" => Ok(IntegratorKind::SemiImplicit),
            other => Err(crate::Error::Invalid(format!(
                "unknown integrator '{other}'; use rk4 or semi-implicit"
            ))),
        }
    }
}

/// The linear part of the dynamics at a state, for the semi-implicit integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearisation {
    /// Mass matrix `M` about the platform origin, world frame.
    pub mass: Matrix6<f64>,
    /// `K = −∂w/∂x`.
    pub stiffness: Matrix6<f64>,
    /// `D = −∂w/∂ξ`.
    pub damping: Matrix6<f64>,
}

/// Why a simulation cannot go on (the run ends with [`super::SimStatus::Diverged`] and this,
/// in words, as its reason).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Divergence {
    /// The pose has no inverse kinematics (a cable of zero length, ...).
    #[error(transparent)]
    Kinematics(#[from] crate::Error),
    /// A winch paid in its whole cable.
    #[error("cable {cable}: the winch's unstretched length reached {length:.3e} m")]
    WinchLength {
        /// The cable, from 1.
        cable: usize,
        /// Its unstretched length, m.
        length: f64,
    },
    /// The semi-implicit step's linear system has no solution.
    #[error("the semi-implicit step's matrix is singular")]
    SingularStep,
    /// The state stopped being finite numbers.
    #[error("the state became non-finite")]
    NonFinite,
    /// The platform's origin left the frame's box.
    #[error("the platform left the frame at ({:.3}, {:.3}, {:.3}) m", .0[0], .0[1], .0[2])]
    LeftFrame([f64; 3]),
}

/// What produces the rates: the simulation's force stages.
pub trait Dynamics {
    /// `ẋ` at time `t` and state `x`; an error (a cable of zero length, ...) ends the run.
    fn rate(&mut self, t: f64, x: &BodyState) -> Result<BodyRate, Divergence>;
    /// `M`, `K`, `D` at the state of the last [`Dynamics::rate`] call.
    fn linearisation(&self, x: &BodyState) -> Linearisation;
}

/// One step of `h` from `(t, x)`, given `k1 = rate(t, x)` (the caller evaluated it already, to
/// read the forces at the step's start).
pub fn step<D: Dynamics>(
    kind: IntegratorKind,
    dynamics: &mut D,
    t: f64,
    h: f64,
    x: &BodyState,
    k1: &BodyRate,
) -> Result<BodyState, Divergence> {
    match kind {
        IntegratorKind::Rk4 => {
            let k2 = dynamics.rate(t + 0.5 * h, &x.advanced(k1, 0.5 * h))?;
            let k3 = dynamics.rate(t + 0.5 * h, &x.advanced(&k2, 0.5 * h))?;
            let k4 = dynamics.rate(t + h, &x.advanced(&k3, h))?;
            let sum = k1
                .combine(1.0, &k2, 2.0)
                .combine(1.0, &k3.combine(2.0, &k4, 1.0), 1.0);
            Ok(x.advanced(&sum, h / 6.0).normalised())
        }
        IntegratorKind::SemiImplicit => {
            let lin = dynamics.linearisation(x);
            let xi = x.twist();
            let acc = Vector6::new(
                k1.acceleration.x,
                k1.acceleration.y,
                k1.acceleration.z,
                k1.angular_acceleration.x,
                k1.angular_acceleration.y,
                k1.angular_acceleration.z,
            );
            let a = lin.mass + lin.damping * h + lin.stiffness * (h * h);
            let rhs = (lin.mass * acc - lin.stiffness * xi * h) * h;
            let dxi = a.lu().solve(&rhs).ok_or(Divergence::SingularStep)?;
            let xi = xi + dxi;
            let v = xi.fixed_rows::<3>(0).into_owned();
            let w = xi.fixed_rows::<3>(3).into_owned();
            let q = UnitQuaternion::from_scaled_axis(w * h)
                * UnitQuaternion::new_normalize(x.orientation);
            Ok(BodyState {
                position: x.position + v * h,
                orientation: *q.quaternion(),
                velocity: v,
                angular_velocity: w,
            })
        }
    }
}
