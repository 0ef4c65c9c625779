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

// `!(x > tol)` on purpose: unlike `x <= tol` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use nalgebra::{Matrix6, Vector3, Vector6};
use wide::{f64x4, CmpGt, CmpLe};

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
/// or tensions (N, N/s, N/s²). The curvature is used in force control only, where the run replays
/// a plan's tensions exactly (the parabola through the plan at a step's three RK4 times); winches
/// move at one speed within a step.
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

    /// Stage 2: cable speeds `J_inv ξ` (J_inv is column-major: four cables per SIMD operation).
    fn velocity_stage(&mut self, x: &BodyState) {
        let xi = x.twist();
        jinv_times(self.cables.jacobian.as_slice(), &xi, &mut self.speeds);
    }

    /// Stage 3: tensions. One branch-free pass per drive mode over equal-length slices (no
    /// bounds checks in the loop); a winch that reached a non-positive length is reported after it.
    fn actuation_stage(&mut self, t: f64) -> Result<(), String> {
        let m = self.model;
        let dt = t - self.drive.t0;
        let n = self.tensions.len();
        let (values, rates) = (&self.drive.values[..n], &self.drive.rates[..n]);
        let (ea, lengths) = (&m.axial_stiffness[..n], &self.cables.lengths[..n]);
        let (tensions, unstretched) = (&mut self.tensions[..n], &mut self.unstretched[..n]);
        let (spring_rates, damping) = (&mut self.spring_rates[..n], &mut self.damping[..n]);
        match self.drive.mode {
            DriveMode::Winches => {
                let (speeds, coefficients) = (&self.speeds[..n], &self.coefficients[..n]);
                // Four cables per operation (the same arithmetic, lane by lane, as the scalar
                // loop below, which takes the last N mod 4): a lane is slack when its stretch is
                // not positive or its spring-damper force is not.
                let full = n - n % 4;
                let dtv = f64x4::splat(dt);
                // All lanes false (a mask is the lanes' bits).
                let mut bad = f64x4::ZERO;
                for g in (0..full).step_by(4) {
                    let l0 = lanes(&values[g..g + 4]) + lanes(&rates[g..g + 4]) * dtv;
                    bad |= l0.cmp_le(f64x4::ZERO) | l0.is_nan();
                    let k = lanes(&ea[g..g + 4]) / l0;
                    let c = lanes(&coefficients[g..g + 4]);
                    let stretch = lanes(&lengths[g..g + 4]) - l0;
                    let rate = lanes(&speeds[g..g + 4]) - lanes(&rates[g..g + 4]);
                    let force = (k * stretch + c * rate).max(f64x4::ZERO);
                    let tau = stretch.cmp_gt(f64x4::ZERO).blend(force, f64x4::ZERO);
                    let taut = tau.cmp_gt(f64x4::ZERO);
                    tensions[g..g + 4].copy_from_slice(&tau.to_array());
                    unstretched[g..g + 4].copy_from_slice(&l0.to_array());
                    spring_rates[g..g + 4].copy_from_slice(&taut.blend(k, f64x4::ZERO).to_array());
                    damping[g..g + 4].copy_from_slice(&taut.blend(c, f64x4::ZERO).to_array());
                }
                let mut shortest = if bad.any() { f64::NAN } else { f64::INFINITY };
                for i in full..n {
                    let l0 = values[i] + rates[i] * dt;
                    // `min` would drop a NaN: keep it visible to the check below.
                    shortest = if l0 < shortest || l0.is_nan() {
                        l0
                    } else {
                        shortest
                    };
                    let k = ea[i] / l0;
                    let c = coefficients[i];
                    let tau = tension(lengths[i] - l0, speeds[i] - rates[i], k, c);
                    tensions[i] = tau;
                    unstretched[i] = l0;
                    let taut = tau > 0.0;
                    spring_rates[i] = if taut { k } else { 0.0 };
                    damping[i] = if taut { c } else { 0.0 };
                }
                if !(shortest > 0.0) {
                    let i = unstretched.iter().position(|l0| !(*l0 > 0.0)).unwrap_or(0);
                    return Err(format!(
                        "cable {}: the winch's unstretched length reached {:.3e} m",
                        i + 1,
                        unstretched[i]
                    ));
                }
            }
            DriveMode::Tensions => {
                let curvatures = &self.drive.curvatures[..n];
                for i in 0..n {
                    let tau = (values[i] + (rates[i] + curvatures[i] * dt) * dt).max(0.0);
                    tensions[i] = tau;
                    unstretched[i] = super::cable::unstretched_length(lengths[i], tau, ea[i]);
                    spring_rates[i] = 0.0;
                    damping[i] = 0.0;
                }
            }
        }
        Ok(())
    }

    /// Stage 4: the wrench and the accelerations.
    fn acceleration_stage(&mut self, x: &BodyState) -> BodyRate {
        let m = self.model;
        let n = self.tensions.len();
        let w = -jinv_transpose_times(self.cables.jacobian.as_slice(), &self.tensions[..n]);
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

/// Four lanes of a slice of exactly 4 (what `chunks_exact(4)` yields).
#[inline(always)]
fn lanes(x: &[f64]) -> f64x4 {
    f64x4::new([x[0], x[1], x[2], x[3]])
}

/// `J_inv ξ` into `out` (length N) for the column-major N×6 `jac`: per column one multiply-add
/// over four cables at a time (`wide::f64x4`), the last N mod 4 cables scalar.
fn jinv_times(jac: &[f64], xi: &Vector6<f64>, out: &mut [f64]) {
    let n = out.len();
    let full = n - n % 4;
    let cols: [&[f64]; 6] = std::array::from_fn(|c| &jac[c * n..(c + 1) * n]);
    for (g, o) in out[..full].chunks_exact_mut(4).enumerate() {
        let i = 4 * g;
        let mut acc = f64x4::ZERO;
        for (col, &x) in cols.iter().zip(xi.as_slice()) {
            acc += lanes(&col[i..i + 4]) * f64x4::splat(x);
        }
        o.copy_from_slice(&acc.to_array());
    }
    for (i, o) in out.iter_mut().enumerate().skip(full) {
        *o = cols
            .iter()
            .zip(xi.as_slice())
            .map(|(col, x)| col[i] * x)
            .sum();
    }
}

/// `J_invᵀ t` (6) for the column-major N×6 `jac` and `t` (length N): each column's dot product
/// with four lanes of partial sums.
fn jinv_transpose_times(jac: &[f64], t: &[f64]) -> Vector6<f64> {
    let n = t.len();
    let mut w = [0.0; 6];
    for (c, wc) in w.iter_mut().enumerate() {
        let col = &jac[c * n..(c + 1) * n];
        let mut acc = f64x4::ZERO;
        let (cols, ts) = (col.chunks_exact(4), t.chunks_exact(4));
        let rest: f64 = cols
            .remainder()
            .iter()
            .zip(ts.remainder())
            .map(|(j, x)| j * x)
            .sum();
        for (cj, tj) in cols.zip(ts) {
            acc += lanes(cj) * lanes(tj);
        }
        *wc = acc.reduce_add() + rest;
    }
    Vector6::from(w)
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
