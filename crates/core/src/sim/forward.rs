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
//! Under winch drive stages 1 to 3 and the cables' wrench run as one pass over the groups of
//! four cables (`SimData::winch_stages`: each group's `J_inv` rows go from the inverse kinematics
//! to its speeds, tensions and share of `J_invᵀ T` in registers), and the rotation matrix is
//! made from the state's quaternion without normalising it first: the evaluation is one long
//! chain of dependent operations (RK4's four per step), and these shorten it.
//!
//! The last stage does not factor the 6×6 `M`: about the centre of mass Newton–Euler decouples,
//! `m a_c = f` and `I α + ω × I ω = m_o − r_c × f`, with `I⁻¹ = R I_c⁻¹ Rᵀ`, and then
//! `a = a_c − α × r_c − ω × (ω × r_c)`. That is the same equation (tested against `M` and `b`).

// `!(x > tol)` on purpose: unlike `x <= tol` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use nalgebra::{Matrix6, Vector3, Vector6};

use super::integrator::{Divergence, Dynamics, Linearisation};
use super::model::SimModel;
use super::state::{quaternion_rate, BodyRate, BodyState};
use crate::kinematics::{CableState, GroupLanes, VisitGroup};
use crate::lanes::{self, dispatch, f64x4, mask64x4, Select, Simd, SimdBase, SimdFloat, SimdMask};
use crate::pose::Pose;
use crate::stiffness::{cable_stiffness, load_stiffness};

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

    /// Stage 1: inverse kinematics at `self.pose` (its rotation matrix `rot`).
    #[inline(always)]
    fn position_stage<S: Simd>(
        &mut self,
        simd: S,
        rot: &nalgebra::Matrix3<f64>,
    ) -> Result<(), Divergence> {
        self.model
            .packed
            .ik_simd(simd, &self.pose, rot, &mut self.cables, &mut ())
            .map_err(Divergence::from)
    }

    /// Stages 1 to 3 and the cables' wrench `J_invᵀ T` in one pass over the groups of four
    /// cables, for winch drive: each group's `J_inv` rows and lengths go from the inverse
    /// kinematics straight on, in registers, to its cable speeds `J_inv ξ`, its spring-damper
    /// tensions and its share of `J_invᵀ T` (the arithmetic of the stages one after the other,
    /// lane by lane; lanes past a short group's cables carry no tension). A winch that reached
    /// a non-positive length is reported after the pass.
    #[inline(always)]
    fn winch_stages<S: Simd>(
        &mut self,
        simd: S,
        t: f64,
        x: &BodyState,
        rot: &nalgebra::Matrix3<f64>,
    ) -> Result<Vector6<f64>, Divergence> {
        let m = self.model;
        let xi = x.twist();
        let splat = |v: f64| f64x4::splat(simd, v);
        let mut pass = WinchPass {
            xi: [
                splat(xi[0]),
                splat(xi[1]),
                splat(xi[2]),
                splat(xi[3]),
                splat(xi[4]),
                splat(xi[5]),
            ],
            dt: splat(t - self.drive.t0),
            values: &self.drive.values,
            rates: &self.drive.rates,
            ea: &m.axial_stiffness,
            coefficients: &self.coefficients,
            speeds: &mut self.speeds,
            tensions: &mut self.tensions,
            unstretched: &mut self.unstretched,
            spring_rates: &mut self.spring_rates,
            damping: &mut self.damping,
            bad: mask64x4::splat(simd, 0),
            wrench: [splat(0.0); 6],
        };
        m.packed
            .ik_simd(simd, &self.pose, rot, &mut self.cables, &mut pass)?;
        let (bad, w) = (pass.bad, pass.wrench);
        if bad.any_true() {
            let i = self
                .unstretched
                .iter()
                .position(|l0| !(*l0 > 0.0))
                .unwrap_or(0);
            return Err(Divergence::WinchLength {
                cable: i + 1,
                length: self.unstretched[i],
            });
        }
        let sum = |v: f64x4<S>| lanes::sum_lanes(lanes::to_array(v));
        Ok(Vector6::new(
            sum(w[0]),
            sum(w[1]),
            sum(w[2]),
            sum(w[3]),
            sum(w[4]),
            sum(w[5]),
        ))
    }

    /// Stage 2: cable speeds `J_inv ξ` (J_inv is column-major: four cables per SIMD operation).
    #[inline(always)]
    fn velocity_stage<S: Simd>(&mut self, simd: S, x: &BodyState) {
        let xi = x.twist();
        jinv_times(simd, self.cables.jacobian.as_slice(), &xi, &mut self.speeds);
    }

    /// Stage 3 under force control: the commanded tensions (never negative), and the lengths
    /// that would carry them.
    fn tension_stage(&mut self, t: f64) {
        let m = self.model;
        let dt = t - self.drive.t0;
        let n = self.tensions.len();
        let (values, rates) = (&self.drive.values[..n], &self.drive.rates[..n]);
        let curvatures = &self.drive.curvatures[..n];
        let (ea, lengths) = (&m.axial_stiffness[..n], &self.cables.lengths[..n]);
        for i in 0..n {
            let tau = (values[i] + (rates[i] + curvatures[i] * dt) * dt).max(0.0);
            self.tensions[i] = tau;
            self.unstretched[i] = super::cable::unstretched_length(lengths[i], tau, ea[i]);
            self.spring_rates[i] = 0.0;
            self.damping[i] = 0.0;
        }
    }

    /// Stage 4: the wrench (the cables' `J_invᵀ T` given) and the accelerations.
    fn acceleration_stage(
        &mut self,
        x: &BodyState,
        rot: &nalgebra::Matrix3<f64>,
        cable_wrench: &Vector6<f64>,
    ) -> BodyRate {
        let m = self.model;
        let w = -cable_wrench;
        let r_c = rot * m.body.center_of_mass;
        let weight = m.robot.gravity * m.body.mass;
        let applied = &m.options.applied;
        let force = Vector3::new(w[0], w[1], w[2]) + weight + applied.force;
        let moment = Vector3::new(w[3], w[4], w[5]) + r_c.cross(&weight) + applied.moment;
        self.wrench = Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
        let (a, alpha) = body_acceleration(m, rot, &r_c, &x.angular_velocity, &force, &moment);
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
    let a_c = force * m.inverse_mass;
    let moment_c = moment - r_c.cross(force);
    let i_omega = rot * (m.body.inertia * (rot.transpose() * omega));
    let alpha = rot * (m.inverse_inertia * (rot.transpose() * (moment_c - omega.cross(&i_omega))));
    let a = a_c - alpha.cross(r_c) - omega.cross(&omega.cross(r_c));
    (a, alpha)
}

/// The per-group work of [`SimData::winch_stages`]: what it reads and writes.
struct WinchPass<'a, S: Simd> {
    xi: [f64x4<S>; 6],
    dt: f64x4<S>,
    values: &'a [f64],
    rates: &'a [f64],
    ea: &'a [f64],
    coefficients: &'a [f64],
    speeds: &'a mut [f64],
    tensions: &'a mut [f64],
    unstretched: &'a mut [f64],
    spring_rates: &'a mut [f64],
    damping: &'a mut [f64],
    /// Lanes whose unstretched length is not positive, so far.
    bad: mask64x4<S>,
    /// `J_invᵀ T` so far, lane by lane.
    wrench: [f64x4<S>; 6],
}

impl<S: Simd> VisitGroup<S> for WinchPass<'_, S> {
    #[inline(always)]
    fn visit(&mut self, g: &GroupLanes<S>) {
        let (i, k) = (g.first, g.len);
        let simd = g.lengths.simd;
        let load = |v: &[f64], pad: f64| padded_lanes(simd, &v[i..i + k], pad);
        let zero = f64x4::splat(simd, 0.0);
        // `J_inv ξ` summed as a tree (three short chains, not one of six).
        let [c0, c1, c2, c3, c4, c5] = g.columns;
        let [x0, x1, x2, x3, x4, x5] = self.xi;
        let speed = (c0 * x0 + c1 * x1) + (c2 * x2 + c3 * x3) + (c4 * x4 + c5 * x5);
        let rate_l0 = load(self.rates, 0.0);
        // Padding lanes: a unit length, no stiffness, no damping: no tension.
        let l0 = load(self.values, 1.0) + rate_l0 * self.dt;
        // `!(L0 > 0)` also catches NaN.
        self.bad |= !l0.simd_gt(0.0);
        let kk = load(self.ea, 0.0) / l0;
        let c = load(self.coefficients, 0.0);
        let stretch = g.lengths - l0;
        let force = (kk * stretch + c * (speed - rate_l0)).max(zero);
        let tau = stretch.simd_gt(0.0).select(force, zero);
        let taut = tau.simd_gt(0.0);
        for (wc, col) in self.wrench.iter_mut().zip(&g.columns) {
            *wc += *col * tau;
        }
        lanes::store_lanes(&mut self.speeds[i..i + k], speed);
        lanes::store_lanes(&mut self.tensions[i..i + k], tau);
        lanes::store_lanes(&mut self.unstretched[i..i + k], l0);
        lanes::store_lanes(&mut self.spring_rates[i..i + k], taut.select(kk, zero));
        lanes::store_lanes(&mut self.damping[i..i + k], taut.select(c, zero));
    }
}

/// The rotation matrix of the quaternion `q` of any non-zero norm: that of `q / |q|`, from the
/// products of its components over `|q|²` (no square root).
#[inline(always)]
fn rotation_matrix(q: &nalgebra::Quaternion<f64>) -> nalgebra::Matrix3<f64> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let s = 2.0 / (w * w + x * x + y * y + z * z);
    let (xs, ys, zs) = (x * s, y * s, z * s);
    let (wx, wy, wz) = (w * xs, w * ys, w * zs);
    let (xx, xy, xz) = (x * xs, x * ys, x * zs);
    let (yy, yz, zz) = (y * ys, y * zs, z * zs);
    nalgebra::Matrix3::new(
        1.0 - (yy + zz),
        xy - wz,
        xz + wy,
        xy + wz,
        1.0 - (xx + zz),
        yz - wx,
        xz - wy,
        yz + wx,
        1.0 - (xx + yy),
    )
}

/// Lanes from a slice of 1 to 4 values, the lanes past its end set to `pad`.
#[inline(always)]
fn padded_lanes<S: Simd>(simd: S, x: &[f64], pad: f64) -> f64x4<S> {
    if let Ok(x) = <&[f64; 4]>::try_from(x) {
        return f64x4::from_slice(simd, x);
    }
    let mut v = [pad; 4];
    v[..x.len()].copy_from_slice(x);
    f64x4::from_slice(simd, &v)
}

/// `J_inv ξ` into `out` (length N) for the column-major N×6 `jac`: per column one multiply-add
/// over four cables at a time, the last N mod 4 cables scalar.
#[inline(always)]
fn jinv_times<S: Simd>(simd: S, jac: &[f64], xi: &Vector6<f64>, out: &mut [f64]) {
    let n = out.len();
    let full = n - n % 4;
    let cols: [&[f64]; 6] = std::array::from_fn(|c| &jac[c * n..(c + 1) * n]);
    for (g, o) in out[..full].chunks_exact_mut(4).enumerate() {
        let i = 4 * g;
        let mut acc = f64x4::splat(simd, 0.0);
        for (col, &x) in cols.iter().zip(xi.as_slice()) {
            acc += f64x4::from_slice(simd, &col[i..i + 4]) * x;
        }
        acc.store_slice(o);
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
#[inline(always)]
fn jinv_transpose_times<S: Simd>(simd: S, jac: &[f64], t: &[f64]) -> Vector6<f64> {
    let n = t.len();
    let mut w = [0.0; 6];
    for (c, wc) in w.iter_mut().enumerate() {
        let col = &jac[c * n..(c + 1) * n];
        let mut acc = f64x4::splat(simd, 0.0);
        let (cols, ts) = (col.chunks_exact(4), t.chunks_exact(4));
        let rest: f64 = cols
            .remainder()
            .iter()
            .zip(ts.remainder())
            .map(|(j, x)| j * x)
            .sum();
        for (cj, tj) in cols.zip(ts) {
            acc += f64x4::from_slice(simd, cj) * f64x4::from_slice(simd, tj);
        }
        *wc = lanes::sum_lanes(lanes::to_array(acc)) + rest;
    }
    Vector6::from(w)
}

impl SimData<'_> {
    /// [`Dynamics::rate`] at the SIMD level `simd`.
    #[inline(always)]
    fn rate_simd<S: Simd>(
        &mut self,
        simd: S,
        t: f64,
        x: &BodyState,
    ) -> Result<BodyRate, Divergence> {
        // The rotation from the four numbers as they are, `R(q) = R(q/|q|)` with one division
        // by `|q|²`: the stages do not wait for the square root that normalises the pose
        // (RK4's intermediate states are not unit quaternions).
        let rot = rotation_matrix(&x.orientation);
        self.pose = x.pose();
        let cable_wrench = match self.drive.mode {
            DriveMode::Winches => self.winch_stages(simd, t, x, &rot)?,
            DriveMode::Tensions => {
                self.position_stage(simd, &rot)?;
                self.velocity_stage(simd, x);
                self.tension_stage(t);
                jinv_transpose_times(simd, self.cables.jacobian.as_slice(), &self.tensions)
            }
        };
        Ok(self.acceleration_stage(x, &rot, &cable_wrench))
    }
}

impl Dynamics for SimData<'_> {
    fn rate(&mut self, t: f64, x: &BodyState) -> Result<BodyRate, Divergence> {
        let level = self.model.packed.level();
        dispatch!(level, simd => self.rate_simd(simd, t, x))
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

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use crate::cable::{Pulley, PulleySide};
    use crate::lanes::levels;
    use crate::model_file::builtin_robot;
    use crate::sim::{
        simulate, BodyState, Controller, Hold, Plan, RunOptions, SimModel, SimOptions,
    };
    use crate::tension::TensionMethod;
    use crate::{Pose, Wrench};

    /// A simulation runs to the same bits at every SIMD level: winch drive (the fused cable
    /// pass) and force control (the separate stages), with and without pulleys, on seed8 (two
    /// full groups) and seed6 (a short group).
    #[test]
    fn every_simd_level_simulates_the_same_bits() {
        assert!(levels().len() >= 2);
        for name in ["seed8", "seed6"] {
            for pulleys in [false, true] {
                let mut robot = builtin_robot(name).expect("built-in robot");
                // seed6's file gives the platform no inertia: one of a 10 kg, 0.5 m cube.
                if robot.platform.inertia == nalgebra::Matrix3::zeros() {
                    robot.platform.inertia = nalgebra::Matrix3::identity() * (10.0 * 0.25 / 6.0);
                }
                if pulleys {
                    for c in &mut robot.cables {
                        let pulley = Pulley::new(0.05, Vector3::z(), PulleySide::Over);
                        c.properties.pulley = Some(pulley.expect("pulley"));
                    }
                }
                let pose = Pose::from_rpy_deg([0.5, -0.3, 1.4], [5.0, -3.0, 10.0]).expect("pose");
                let start = BodyState::at_rest(
                    &pose.perturbed(&Vector3::new(0.002, 0.0, 0.0), &Vector3::zeros()),
                );
                for controller in [Controller::Lengths, Controller::Tensions] {
                    let runs: Vec<Vec<u64>> = levels()
                        .into_iter()
                        .map(|level| {
                            let mut model =
                                SimModel::new(&robot, SimOptions::default()).expect("model");
                            model.packed = model.packed.clone().at_level(level);
                            let hold = Hold {
                                pose,
                                duration: 0.2,
                            };
                            let mut plan =
                                Plan::new(&hold, &robot, Wrench::zero(), TensionMethod::ExactQp);
                            let options = RunOptions {
                                duration: 0.2,
                                sample_dt: 0.05,
                                control_dt: 0.001,
                                initial: Some(start),
                            };
                            let r = simulate(&model, &mut plan, &controller, &options)
                                .expect("simulate");
                            let x = r.final_state;
                            let tensions = r.samples.iter().flat_map(|s| s.tensions.clone());
                            x.position
                                .iter()
                                .chain(x.orientation.coords.iter())
                                .chain(x.velocity.iter())
                                .chain(x.angular_velocity.iter())
                                .copied()
                                .chain(tensions)
                                .map(f64::to_bits)
                                .collect()
                        })
                        .collect();
                    for other in &runs[1..] {
                        assert!(
                            other == &runs[0],
                            "{name}, pulleys {pulleys}, {controller:?}"
                        );
                    }
                }
            }
        }
    }
}
