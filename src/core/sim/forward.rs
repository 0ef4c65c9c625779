//! Forward dynamics in named stages, each reading the model and writing the data (as MuJoCo's
//! `mj_fwdPosition` → `mj_fwdVelocity` → `mj_fwdActuation` → `mj_fwdAcceleration`):
//!
//! 1. **position**: inverse kinematics at the pose: lengths `l`, `J_inv`, platform points.
//! 2. **velocity**: cable speeds `l̇ = J_inv ξ`.
//! 3. **actuation**: the tensions: from the stretch of each cable over the unstretched length the
//!    winch holds at this instant ([`super::cable::tension`]), or the commanded ones when the
//!    cables are force controlled.
//! 4. **acceleration**: the wrench on the body `w = −J_invᵀ T + w_gravity + w_applied` (cables pull
//!    towards their exit points) and `M [a; α] = w − b(ω)`.
//!
//! The last stage does not factor the 6×6 `M`: about the centre of mass Newton–Euler decouples,
//! `m a_c = f` and `I α + ω × I ω = m_o − r_c × f`, with `I⁻¹ = R I_c⁻¹ Rᵀ`, and then
//! `a = a_c − α × r_c − ω × (ω × r_c)`. That is the same equation (tested against `M` and `b`).

use nalgebra::{Matrix6, Vector3, Vector6};

use super::cable::tension;
use super::integrator::{Dynamics, Linearisation};
use super::model::SimModel;
use super::state::{quaternion_rate, BodyRate, BodyState};
use crate::core::kinematics::CableState;
use crate::core::pose::Pose;
use crate::core::stiffness::{cable_stiffness, load_stiffness};

/// How the cables are driven during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveMode {
    /// Winches set the unstretched lengths; the tensions come from the stretch.
    Winches,
    /// The cables apply the commanded tensions (force control).
    Tensions,
}

/// The drive over one step: per cable a value at `t0`, its rate and a curvature, so that the
/// stages see `value + rate (t − t0) + curvature (t − t0)²`: unstretched lengths (m, m/s, m/s²)
/// or tensions (N, N/s, N/s²). The curvature is zero but where force control replays a plan's
/// tensions exactly (the parabola through the plan at a step's three RK4 times).
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// Winches or tensions.
    pub mode: DriveMode,
    /// When `values` hold, s.
    pub t0: f64,
    /// Unstretched lengths (m) or tensions (N) at `t0`.
    pub values: Vec<f64>,
    /// Their rates, per s.
    pub rates: Vec<f64>,
    /// Their curvatures, per s².
    pub curvatures: Vec<f64>,
}

/// The mutable data the stages write: the results of the last evaluation.
#[derive(Debug, Clone)]
pub struct SimData<'m> {
    model: &'m SimModel,
    /// What drives the cables this step.
    pub drive: Drive,
    /// Inverse kinematics of the last evaluation.
    pub cables: CableState,
    /// Cable speeds `l̇`, m/s.
    pub speeds: Vec<f64>,
    /// Unstretched lengths at the last evaluation, m (in force control: the lengths that would
    /// carry the tensions, `l / (1 + T/EA)`).
    pub unstretched: Vec<f64>,
    /// Tensions, N.
    pub tensions: Vec<f64>,
    /// Spring rates `EA/L0` of the taut cables (0 for a slack one), N/m.
    pub spring_rates: Vec<f64>,
    /// Damping coefficients of the taut cables (0 for a slack one), N·s/m.
    pub damping: Vec<f64>,
    /// Each cable's damping coefficient for the current step (from `L0` at its start: the
    /// square root once per step, not per stage), N·s/m.
    coefficients: Vec<f64>,
    /// The total wrench on the body, world frame, about the platform origin.
    pub wrench: Vector6<f64>,
    /// The pose of the last evaluation.
    pub pose: Pose,
}

impl<'m> SimData<'m> {
    /// Data for `model`, driven by `drive`.
    pub fn new(model: &'m SimModel, drive: Drive) -> Self {
        let n = model.n_cables();
        let mut data = Self {
            model,
            drive,
            cables: CableState::with_capacity(n),
            speeds: vec![0.0; n],
            unstretched: vec![0.0; n],
            tensions: vec![0.0; n],
            spring_rates: vec![0.0; n],
            damping: vec![0.0; n],
            coefficients: vec![0.0; n],
            wrench: Vector6::zeros(),
            pose: Pose::identity(),
        };
        if data.drive.mode == DriveMode::Winches {
            data.start_step();
        }
        data
    }

    /// Sets the damping coefficients for the step ahead from the unstretched lengths at its
    /// start (`drive.values`); call once per step before the stages in winch mode.
    pub fn start_step(&mut self) {
        let m = self.model;
        for ((c, l0), ea) in self
            .coefficients
            .iter_mut()
            .zip(&self.drive.values)
            .zip(&m.axial_stiffness)
        {
            *c = m.options.damping.coefficient(ea / l0, m.mass_share);
        }
    }

    /// Stage 1: inverse kinematics.
    fn position_stage(&mut self, x: &BodyState) -> Result<(), String> {
        self.pose = x.pose();
        self.model
            .packed
            .ik_into(&self.pose, &mut self.cables)
            .map_err(|e| e.to_string())
    }

    /// Stage 2: cable speeds `J_inv ξ` (J_inv is column-major: one pass per column).
    fn velocity_stage(&mut self, x: &BodyState) {
        let xi = x.twist();
        let n = self.speeds.len();
        let jac = self.cables.jacobian.as_slice();
        self.speeds.fill(0.0);
        for (c, &xc) in xi.iter().enumerate() {
            for (s, j) in self.speeds.iter_mut().zip(&jac[c * n..(c + 1) * n]) {
                *s += j * xc;
            }
        }
    }

    /// Stage 3: tensions.
    fn actuation_stage(&mut self, t: f64) -> Result<(), String> {
        let m = self.model;
        let dt = t - self.drive.t0;
        for i in 0..self.tensions.len() {
            let value =
                self.drive.values[i] + (self.drive.rates[i] + self.drive.curvatures[i] * dt) * dt;
            let ea = m.axial_stiffness[i];
            let l = self.cables.lengths[i];
            match self.drive.mode {
                DriveMode::Winches => {
                    if value.is_nan() || value <= 0.0 {
                        return Err(format!(
                            "cable {}: the winch's unstretched length reached {value:.3e} m",
                            i + 1
                        ));
                    }
                    let k = ea / value;
                    let c = self.coefficients[i];
                    let rate = self.speeds[i] - self.drive.rates[i];
                    let t = tension(l - value, rate, k, c);
                    self.tensions[i] = t;
                    self.unstretched[i] = value;
                    let taut = t > 0.0;
                    self.spring_rates[i] = if taut { k } else { 0.0 };
                    self.damping[i] = if taut { c } else { 0.0 };
                }
                DriveMode::Tensions => {
                    let t = value.max(0.0);
                    self.tensions[i] = t;
                    self.unstretched[i] = super::cable::unstretched_length(l, t, ea);
                    self.spring_rates[i] = 0.0;
                    self.damping[i] = 0.0;
                }
            }
        }
        Ok(())
    }

    /// Stage 4: the wrench and the accelerations.
    fn acceleration_stage(&mut self, x: &BodyState) -> BodyRate {
        let m = self.model;
        let n = self.tensions.len();
        let jac = self.cables.jacobian.as_slice();
        let mut w = Vector6::zeros();
        for c in 0..6 {
            let col = &jac[c * n..(c + 1) * n];
            w[c] = -col
                .iter()
                .zip(&self.tensions)
                .map(|(j, t)| j * t)
                .sum::<f64>();
        }
        let rot = self.pose.rotation.to_rotation_matrix().into_inner();
        let r_c = rot * m.body.center_of_mass;
        let weight = m.robot.gravity * m.body.mass;
        let applied = &m.options.applied;
        let force = Vector3::new(w[0], w[1], w[2]) + weight + applied.force;
        let moment = Vector3::new(w[3], w[4], w[5]) + r_c.cross(&weight) + applied.moment;
        self.wrench = Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
        let (a, alpha) = body_acceleration(m, &rot, &r_c, &x.angular_velocity, &force, &moment);
        BodyRate {
            velocity: x.velocity,
            orientation: quaternion_rate(&x.orientation, &x.angular_velocity),
            acceleration: a,
            angular_acceleration: alpha,
        }
    }
}

/// Newton–Euler about the centre of mass (see the module doc): the accelerations `(a, α)` of the
/// platform origin under the wrench `(force, moment)` about it.
pub(crate) fn body_acceleration(
    m: &SimModel,
    rot: &nalgebra::Matrix3<f64>,
    r_c: &Vector3<f64>,
    omega: &Vector3<f64>,
    force: &Vector3<f64>,
    moment: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let a_c = force / m.body.mass;
    let moment_c = moment - r_c.cross(force);
    let i_omega = rot * (m.body.inertia * (rot.transpose() * omega));
    let alpha = rot * (m.inverse_inertia * (rot.transpose() * (moment_c - omega.cross(&i_omega))));
    let a = a_c - alpha.cross(r_c) - omega.cross(&omega.cross(r_c));
    (a, alpha)
}

impl Dynamics for SimData<'_> {
    fn rate(&mut self, t: f64, x: &BodyState) -> Result<BodyRate, String> {
        self.position_stage(x)?;
        self.velocity_stage(x);
        self.actuation_stage(t)?;
        Ok(self.acceleration_stage(x))
    }

    fn linearisation(&self, x: &BodyState) -> Linearisation {
        let m = self.model;
        let pose = x.pose();
        let mut stiffness = cable_stiffness(
            &self.cables,
            &pose.position,
            &self.tensions,
            &self.spring_rates,
        );
        stiffness += load_stiffness(&(m.robot.gravity * m.body.mass), &m.body.com_offset(&pose));
        let mut damping = Matrix6::zeros();
        for (i, &c) in self.damping.iter().enumerate() {
            if c > 0.0 {
                let row = self.cables.jacobian.row(i);
                let j = Vector6::new(row[0], row[1], row[2], row[3], row[4], row[5]);
                damping += j * j.transpose() * c;
            }
        }
        Linearisation {
            mass: m.body.mass_matrix(&pose),
            stiffness,
            damping,
        }
    }
}
