//! The immutable model of a simulation: the body that really moves, its cables, winches and the
//! integrator's settings. Built once, read by every stage, never written during a run.

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::cable::Damping;
use super::integrator::IntegratorKind;
use super::winch::WinchLimits;
use crate::dynamics::RigidBody;
use crate::error::{Error, Result};
use crate::kinematics::{CableState, PackedCables};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::wrench::Wrench;

/// The default integration step, s.
pub const DEFAULT_DT: f64 = 0.5e-3;
/// The default damping ratio of the cables.
pub const DEFAULT_DAMPING_RATIO: f64 = 0.1;
/// RK4 is stable on the imaginary axis for `ω h ≤ 2√2 ≈ 2.83` (and on the negative real axis for
/// `ω h ≤ 2.79`); the largest step it may take is `RK4_STABILITY / ω_max`, a 10 % margin below.
pub const RK4_STABILITY: f64 = 2.5;

/// The settings of a simulation that are not the robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Integration step, s.
    pub dt: f64,
    /// How the body's state is advanced over one step.
    pub integrator: IntegratorKind,
    /// Cable damping.
    pub damping: Damping,
    /// Speed and acceleration limits of the winches.
    pub winch: WinchLimits,
    /// A constant external wrench on the platform besides gravity (world frame, about the
    /// platform origin).
    pub applied: Wrench,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            dt: DEFAULT_DT,
            integrator: IntegratorKind::Rk4,
            damping: Damping::Ratio(DEFAULT_DAMPING_RATIO),
            winch: WinchLimits::default(),
            applied: Wrench::zero(),
        }
    }
}

/// What is simulated: the robot as it really is (its actual payload, its cables' EA) and the
/// options. Built with [`SimModel::new`], which checks everything the stages rely on.
#[derive(Debug, Clone)]
pub struct SimModel {
    /// The robot that really moves.
    pub robot: Robot,
    /// Its platform + payload.
    pub body: RigidBody,
    /// Step, integrator, damping, winches, applied wrench.
    pub options: SimOptions,
    /// `I_c⁻¹` in platform axes.
    pub(crate) inverse_inertia: Matrix3<f64>,
    /// `1 / m`, 1/kg.
    pub(crate) inverse_mass: f64,
    /// The cable points packed for the fast inverse kinematics.
    pub(crate) packed: PackedCables,
    /// Each cable's EA, N.
    pub(crate) axial_stiffness: Vec<f64>,
    /// The share `m / N` of the moving mass per cable (for the damping ratio), kg.
    pub(crate) mass_share: f64,
    /// The frame's box (the platform origin leaving it ends a run), m.
    pub(crate) bounds: (Vector3<f64>, Vector3<f64>),
}

impl SimModel {
    /// Checks `robot` and `options` and builds the model.
    pub fn new(robot: &Robot, options: SimOptions) -> Result<Self> {
        let body = RigidBody::of_robot(robot);
        let inverse_inertia = body.inertia.cholesky().map(|c| c.inverse());
        let inverse_inertia = match inverse_inertia {
            Some(inv) if body.mass > 0.0 && inv.iter().all(|x| x.is_finite()) => inv,
            _ => {
                return Err(Error::Invalid(format!(
                    "robot {}: the moving body needs a positive mass and a positive definite inertia to be simulated (mass {} kg); give the platform an inertia in the robot file",
                    robot.name, body.mass
                )))
            }
        };
        let o = &options;
        if !(o.dt.is_finite() && o.dt > 0.0) {
            return Err(Error::Invalid(format!(
                "the time step must be a positive number of s, got {}",
                o.dt
            )));
        }
        let damping_ok = match o.damping {
            Damping::Ratio(z) => z.is_finite() && (0.0..=10.0).contains(&z),
            Damping::Coefficient(c) => c.is_finite() && c >= 0.0,
        };
        if !damping_ok {
            return Err(Error::Invalid(format!(
                "the cable damping must be a ratio in 0..10 or a non-negative coefficient, got {:?}",
                o.damping
            )));
        }
        o.winch.validate()?;
        if !o.applied.to_vector().iter().all(|x| x.is_finite()) {
            return Err(Error::Invalid("the applied wrench must be finite".into()));
        }
        Ok(Self {
            axial_stiffness: robot
                .cables
                .iter()
                .map(|c| c.properties.axial_stiffness)
                .collect(),
            mass_share: body.mass / robot.n_cables() as f64,
            packed: PackedCables::new(robot),
            bounds: robot.frame_bounds(),
            robot: robot.clone(),
            inverse_mass: 1.0 / body.mass,
            body,
            inverse_inertia,
            options,
        })
    }

    /// Number of cables N.
    pub fn n_cables(&self) -> usize {
        self.axial_stiffness.len()
    }

    /// Each cable's axial stiffness EA, N.
    pub fn axial_stiffness(&self) -> &[f64] {
        &self.axial_stiffness
    }

    /// The highest natural frequency `ω_max` (rad/s) of the platform on its cables at `pose`, with
    /// the unstretched lengths `unstretched` (every cable taut): `√λ_max(M⁻¹ K_e)` with the mass
    /// matrix `M` and the elastic stiffness `K_e = J_invᵀ diag(EA / L0) J_inv`.
    pub fn highest_frequency(&self, pose: &Pose, unstretched: &[f64]) -> Result<f64> {
        let mut cables = CableState::with_capacity(self.n_cables());
        self.packed.ik_into(pose, &mut cables)?;
        let mut k = Matrix6::zeros();
        for (i, l0) in unstretched.iter().enumerate() {
            let row = cables.jacobian.row(i);
            let j = nalgebra::Vector6::new(row[0], row[1], row[2], row[3], row[4], row[5]);
            k += j * j.transpose() * (self.axial_stiffness[i] / l0);
        }
        let m = self.body.mass_matrix(pose);
        let l_inv = m
            .cholesky()
            .and_then(|c| c.l().try_inverse())
            .ok_or_else(|| Error::Invalid("the mass matrix is not positive definite".into()))?;
        let a = l_inv * k * l_inv.transpose();
        let a = (a + a.transpose()) * 0.5;
        let lambda = a.symmetric_eigenvalues().max();
        Ok(lambda.max(0.0).sqrt())
    }

    /// The largest step the integrator is stable for with the highest frequency `omega` (rad/s):
    /// `RK4_STABILITY / (ω ρ)` for RK4, where `ρ = ζ + √(ζ² − 1)` for an overdamped cable
    /// (ζ > 1 moves a pole out along the negative real axis) and 1 otherwise; unbounded for the
    /// semi-implicit integrator (it is unconditionally stable for the linearised cables: a large
    /// step only damps their fast modes numerically).
    pub fn largest_stable_step(&self, omega: f64, spring_rate: f64) -> f64 {
        match self.options.integrator {
            IntegratorKind::SemiImplicit => f64::INFINITY,
            IntegratorKind::Rk4 => {
                let z = self.options.damping.ratio(spring_rate, self.mass_share);
                let rho = if z > 1.0 {
                    z + (z * z - 1.0).sqrt()
                } else {
                    1.0
                };
                if omega > 0.0 {
                    RK4_STABILITY / (omega * rho)
                } else {
                    f64::INFINITY
                }
            }
        }
    }
}
