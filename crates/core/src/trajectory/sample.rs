//! Sampling a trajectory every `dt`: the state, the cables, the dynamic wrench and the tensions.
//!
//! At `t = k dt` (and at the end) the trajectory gives the pose, twist and acceleration; inverse
//! kinematics the lengths `q` and `J_inv`; the cable speeds are `q̇ = J_inv ξ` and the cable
//! accelerations, in closed form from `L_i = R s_i + o − u_i`, `L̇_i = v + ω × r_i`,
//! `L̈_i = a + α × r_i + ω × (ω × r_i)` (`r_i = R s_i`): `q̈_i = L̂_i·L̈_i + (|L̇_i|² − q̇_i²)/q_i`.
//! The wrench is `w = w_gravity + w_applied − w_inertia` ([`crate::dynamics`]) and the
//! tensions solve `J_invᵀ τ = w` with the chosen method. A sample's status is the method's
//! (feasible, infeasible, singular, ...), `outside-frame` when a platform point leaves the frame,
//! or `cable-speed` / `cable-accel` when the tensions are fine but a winch limit is exceeded.
//! Samples are stored column by column (one flat array per quantity, `N` entries per sample for
//! the cable quantities), so sampling allocates nothing per sample.

use nalgebra::{Vector3, Vector6};

use super::{Trajectory, WinchLimits};
use crate::dynamics::{dynamic_wrench, MotionState, PlannedMotion, RigidBody};
use crate::error::{Error, Result};
use crate::kinematics::{CableState, PackedCables, FRAME_TOLERANCE};
use crate::robot::Robot;
use crate::tension::fast::{FastStatus, FastTensionSolver};
use crate::tension::{TensionMethod, TensionSolver};
use crate::wrench::Wrench;

/// The most samples one call produces (memory is bounded by this).
pub const MAX_SAMPLES: usize = 5_000_000;

/// How to sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleOptions {
    /// Time step, s (default 1 ms).
    pub dt: f64,
    /// The tension method.
    pub method: TensionMethod,
    /// Winch limits to check (a sample beyond them gets status `cable-speed` / `cable-accel`).
    pub winch: WinchLimits,
    /// External wrench besides gravity.
    pub applied: Wrench,
}

impl Default for SampleOptions {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            method: TensionMethod::DEFAULT,
            winch: WinchLimits::default(),
            applied: Wrench::zero(),
        }
    }
}

/// The verdict of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampleStatus {
    /// Tensions within the limits balance the wrench, and the winch limits hold.
    Feasible,
    /// The tension method's status word when it is not `feasible` (`infeasible`, `singular`,
    /// `outside-limits`, `method-failed`, `unbounded`, `solver-failed`).
    Tension(&'static str),
    /// A platform point is outside the frame (or a cable has zero length).
    OutsideFrame,
    /// Cable `cable` (0-based) runs faster than the winch limit: `value` m/s.
    CableSpeed {
        /// Cable, 0-based.
        cable: usize,
        /// Its speed, m/s.
        value: f64,
    },
    /// Cable `cable` (0-based) accelerates beyond the winch limit: `value` m/s².
    CableAccel {
        /// Cable, 0-based.
        cable: usize,
        /// Its acceleration, m/s².
        value: f64,
    },
    /// Elastic cables: the winch of cable `cable` (0-based), which drives the unstretched length
    /// `L0 = l / (1 + τ/EA)`, turns faster than its limit: `value` m/s ([`check_unstretched`]).
    WinchSpeed {
        /// Cable, 0-based.
        cable: usize,
        /// `L̇0`, m/s.
        value: f64,
    },
    /// Elastic cables: the winch of cable `cable` accelerates beyond its limit: `value` m/s².
    WinchAccel {
        /// Cable, 0-based.
        cable: usize,
        /// `L̈0`, m/s².
        value: f64,
    },
}

impl SampleStatus {
    /// True for [`SampleStatus::Feasible`].
    pub fn is_feasible(&self) -> bool {
        matches!(self, SampleStatus::Feasible)
    }

    /// The status word of the JSON and CSV output.
    pub fn kind(&self) -> &'static str {
        match self {
            SampleStatus::Feasible => "feasible",
            SampleStatus::Tension(k) => k,
            SampleStatus::OutsideFrame => "outside-frame",
            SampleStatus::CableSpeed { .. } => "cable-speed",
            SampleStatus::CableAccel { .. } => "cable-accel",
            SampleStatus::WinchSpeed { .. } => "winch-speed",
            SampleStatus::WinchAccel { .. } => "winch-accel",
        }
    }

    /// Why the sample is not feasible, in words.
    pub fn describe(&self, winch: &WinchLimits) -> String {
        match *self {
            SampleStatus::Feasible => "feasible".into(),
            SampleStatus::Tension("infeasible") => {
                "no tensions within the limits balance the dynamic wrench".into()
            }
            SampleStatus::Tension("singular") => "J_inv is singular".into(),
            SampleStatus::Tension("outside-limits") => {
                "the method's tensions are outside the limits".into()
            }
            SampleStatus::Tension("method-failed") => {
                "the method found no tensions within the limits (they exist; use exact-qp)".into()
            }
            SampleStatus::Tension(k) => format!("tension method status {k}"),
            SampleStatus::OutsideFrame => "the platform leaves the frame".into(),
            SampleStatus::CableSpeed { cable, value } => format!(
                "cable {} runs at {:.4} m/s, beyond the winch limit {} m/s",
                cable + 1,
                value.abs(),
                winch.cable_speed_max.unwrap_or(f64::INFINITY)
            ),
            SampleStatus::CableAccel { cable, value } => format!(
                "cable {} accelerates at {:.4} m/s², beyond the winch limit {} m/s²",
                cable + 1,
                value.abs(),
                winch.cable_accel_max.unwrap_or(f64::INFINITY)
            ),
            SampleStatus::WinchSpeed { cable, value } => format!(
                "the winch of cable {} (its unstretched length l / (1 + τ/EA)) runs at {:.4} m/s, beyond the winch limit {} m/s",
                cable + 1,
                value.abs(),
                winch.cable_speed_max.unwrap_or(f64::INFINITY)
            ),
            SampleStatus::WinchAccel { cable, value } => format!(
                "the winch of cable {} (its unstretched length l / (1 + τ/EA)) accelerates at {:.4} m/s², beyond the winch limit {} m/s² (the tensions jump: --verify-simulation plans what the winches can follow)",
                cable + 1,
                value.abs(),
                winch.cable_accel_max.unwrap_or(f64::INFINITY)
            ),
        }
    }
}

/// Samples of a trajectory, stored by quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// Number of cables N.
    pub n_cables: usize,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// The planned state at each time.
    pub states: Vec<MotionState>,
    /// Segment (0-based) at each time.
    pub segments: Vec<usize>,
    /// Cable lengths, m (N per sample).
    pub lengths: Vec<f64>,
    /// Cable speeds `q̇`, m/s (N per sample).
    pub cable_speeds: Vec<f64>,
    /// Cable accelerations `q̈`, m/s² (N per sample).
    pub cable_accels: Vec<f64>,
    /// The dynamic wrench the cables balance.
    pub wrenches: Vec<Wrench>,
    /// Tensions, N (N per sample).
    pub tensions: Vec<f64>,
    /// Status of each sample.
    pub status: Vec<SampleStatus>,
}

impl Samples {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    fn row<'a>(&self, v: &'a [f64], k: usize) -> &'a [f64] {
        &v[k * self.n_cables..(k + 1) * self.n_cables]
    }

    /// Lengths of sample `k`.
    pub fn lengths_at(&self, k: usize) -> &[f64] {
        self.row(&self.lengths, k)
    }

    /// Cable speeds of sample `k`.
    pub fn cable_speeds_at(&self, k: usize) -> &[f64] {
        self.row(&self.cable_speeds, k)
    }

    /// Cable accelerations of sample `k`.
    pub fn cable_accels_at(&self, k: usize) -> &[f64] {
        self.row(&self.cable_accels, k)
    }

    /// Tensions of sample `k`.
    pub fn tensions_at(&self, k: usize) -> &[f64] {
        self.row(&self.tensions, k)
    }

    /// The sample shown at time `t` ([`index_at`] on the sample times).
    pub fn index_at(&self, t: f64) -> usize {
        index_at(&self.times, t)
    }

    /// The static scenario of sample `k` for `robot` (the robot sampled, its payload and limits
    /// applied) and the tension `method`: its pose, the dynamic wrench it balances (gravity and
    /// inertia included, so `gravity` is off), its twist for the cable speeds. Assessing it gives
    /// the sample's tensions. `None` past the last sample.
    pub fn scenario_at(
        &self,
        k: usize,
        robot: &Robot,
        method: TensionMethod,
    ) -> Option<crate::Scenario> {
        let state = self.states.get(k)?;
        Some(crate::Scenario {
            wrench: *self.wrenches.get(k)?,
            gravity: false,
            method,
            twist: Some(state.twist()),
            ..crate::Scenario::new(robot.clone(), state.pose)
        })
    }

    /// Peaks, margins and the first infeasible sample.
    pub fn summary(&self, robot: &Robot, winch: &WinchLimits) -> Summary {
        let n = self.n_cables;
        let mut peak = vec![f64::NEG_INFINITY; n];
        let mut speed = vec![0.0f64; n];
        let mut min_margin = f64::INFINITY;
        for k in 0..self.len() {
            for (i, (t, c)) in self.tensions_at(k).iter().zip(&robot.cables).enumerate() {
                peak[i] = peak[i].max(*t);
                min_margin = min_margin.min(c.limits.margin(*t));
            }
            for (m, v) in speed.iter_mut().zip(self.cable_speeds_at(k)) {
                *m = m.max(v.abs());
            }
        }
        let first = self.status.iter().position(|s| !s.is_feasible()).map(|k| {
            let p = self.states[k].pose.position;
            (
                self.times[k],
                format!(
                    "at t = {:.4} s (segment {}, position ({:.3}, {:.3}, {:.3}) m): {}",
                    self.times[k],
                    self.segments[k] + 1,
                    p.x,
                    p.y,
                    p.z,
                    self.status[k].describe(winch)
                ),
            )
        });
        Summary {
            feasible: first.is_none(),
            first_infeasible: first,
            peak_tensions: peak,
            min_margin,
            max_cable_speeds: speed,
        }
    }
}

/// What a sampled trajectory amounts to.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Every sample is feasible.
    pub feasible: bool,
    /// The time of the first sample that is not, and why.
    pub first_infeasible: Option<(f64, String)>,
    /// Largest tension of each cable, N.
    pub peak_tensions: Vec<f64>,
    /// Least distance of any tension to its nearer limit, N (negative: outside).
    pub min_margin: f64,
    /// Largest |q̇| of each cable, m/s.
    pub max_cable_speeds: Vec<f64>,
}

/// The index of the sample shown at time `t` among increasing sample `times`: the last at or
/// before `t`, clamped to the first and the last (0 for none, or for a `t` that is not a number).
pub fn index_at(times: &[f64], t: f64) -> usize {
    if times.is_empty() || !t.is_finite() {
        return 0;
    }
    times.partition_point(|&x| x <= t).saturating_sub(1)
}

/// The winch limits on elastic cables: each winch drives the unstretched length
/// `L0 = l / (1 + τ/EA)`, so `winch`'s speed and acceleration limits bound `L̇0` and `L̈0`, taken
/// from the samples' own `L0` by three-point differences (one-sided at the ends), instead of the
/// cable's `l̇`, `l̈`. Every sample whose tensions are feasible is judged again on `L0` (its
/// `cable-speed` / `cable-accel` verdict on `l` replaced); the others keep their status.
pub fn check_unstretched(samples: &mut Samples, robot: &Robot, winch: &WinchLimits) {
    let n = samples.n_cables;
    let m = samples.len();
    if m < 3 || (winch.cable_speed_max.is_none() && winch.cable_accel_max.is_none()) {
        return;
    }
    let ea: Vec<f64> = robot
        .cables
        .iter()
        .map(|c| c.properties.axial_stiffness)
        .collect();
    let l0 = |k: usize, i: usize| {
        let (l, t) = (samples.lengths[k * n + i], samples.tensions[k * n + i]);
        l / (1.0 + t.max(0.0) / ea[i])
    };
    let mut status = samples.status.clone();
    for (k, st) in status.iter_mut().enumerate() {
        let judged = matches!(
            st,
            SampleStatus::Feasible
                | SampleStatus::CableSpeed { .. }
                | SampleStatus::CableAccel { .. }
        );
        if !judged {
            continue;
        }
        // Three points around k (the first and last use their neighbours), unevenly spaced.
        let c = k.clamp(1, m - 2);
        let (t0, t1, t2) = (samples.times[c - 1], samples.times[c], samples.times[c + 1]);
        let (h0, h1) = (t1 - t0, t2 - t1);
        let mut verdict = SampleStatus::Feasible;
        for i in 0..n {
            let (a, b, d) = (l0(c - 1, i), l0(c, i), l0(c + 1, i));
            let accel = 2.0 * (h0 * d - (h0 + h1) * b + h1 * a) / (h0 * h1 * (h0 + h1));
            let speed_mid = (d - a) / (h0 + h1);
            let speed = speed_mid + accel * (samples.times[k] - t1);
            if winch
                .cable_speed_max
                .is_some_and(|v| speed.abs() > v * (1.0 + 1e-9))
            {
                verdict = SampleStatus::WinchSpeed {
                    cable: i,
                    value: speed,
                };
                break;
            }
            if winch
                .cable_accel_max
                .is_some_and(|a| accel.abs() > a * (1.0 + 1e-9))
            {
                verdict = SampleStatus::WinchAccel {
                    cable: i,
                    value: accel,
                };
                break;
            }
        }
        *st = verdict;
    }
    samples.status = status;
}

/// Samples `trajectory` every `opts.dt` (and at its end) for `robot`.
pub fn sample(robot: &Robot, trajectory: &Trajectory, opts: &SampleOptions) -> Result<Samples> {
    let dt = opts.dt;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::Invalid(format!(
            "the time step must be a positive number of seconds, got {dt}"
        )));
    }
    let duration = trajectory.duration();
    let steps = (duration / dt * (1.0 + 1e-12)).floor();
    if !(steps < MAX_SAMPLES as f64) {
        return Err(Error::Invalid(format!(
            "{} s at a step of {} s would be more than {MAX_SAMPLES} samples; use a larger time step",
            crate::error::Short(duration),
            crate::error::Short(dt)
        )));
    }
    let steps = steps as usize;
    // About 300 bytes of pose, twist, wrench and status and 32 a cable per sample.
    crate::limits::fits_in_memory(
        "samples",
        steps + 2,
        300 + 32 * robot.n_cables() as u64,
        "use a larger time step or a shorter motion",
    )?;
    let mut times: Vec<f64> = (0..=steps).map(|k| k as f64 * dt).collect();
    if duration - times[steps] > 1e-9 * duration.max(1.0) {
        times.push(duration);
    } else {
        times[steps] = duration;
    }
    let mut sampler = Sampler::new(robot, opts);
    let n = robot.n_cables();
    let count = times.len();
    let mut out = Samples {
        n_cables: n,
        states: Vec::with_capacity(count),
        segments: Vec::with_capacity(count),
        lengths: vec![0.0; n * count],
        cable_speeds: vec![0.0; n * count],
        cable_accels: vec![0.0; n * count],
        wrenches: Vec::with_capacity(count),
        tensions: vec![0.0; n * count],
        status: Vec::with_capacity(count),
        times,
    };
    for k in 0..count {
        let (state, seg) = trajectory.state_and_segment(out.times[k]);
        let r = k * n..(k + 1) * n;
        let (w, st) = sampler.evaluate(
            &state,
            &mut out.lengths[r.clone()],
            &mut out.cable_speeds[r.clone()],
            &mut out.cable_accels[r.clone()],
            &mut out.tensions[r],
        );
        out.states.push(state);
        out.segments.push(seg);
        out.wrenches.push(w);
        out.status.push(st);
    }
    Ok(out)
}

/// Per-sample evaluation with reused buffers: inverse kinematics, cable rates, inverse dynamics
/// and the tension distribution (also what the benchmark times per sample).
pub struct Sampler<'a> {
    robot: &'a Robot,
    opts: SampleOptions,
    body: RigidBody,
    packed: PackedCables,
    cables: CableState,
    fast: FastTensionSolver,
    general: TensionSolver,
    t_min: Vec<f64>,
    t_max: Vec<f64>,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
}

impl<'a> Sampler<'a> {
    /// A sampler for `robot` with `opts`.
    pub fn new(robot: &'a Robot, opts: &SampleOptions) -> Self {
        let (lo, hi) = robot.frame_bounds();
        Self {
            robot,
            opts: *opts,
            body: RigidBody::of_robot(robot),
            packed: PackedCables::new(robot),
            cables: CableState::with_capacity(robot.n_cables()),
            fast: FastTensionSolver::new(robot.n_cables()),
            general: TensionSolver::new(),
            t_min: robot.tension_min(),
            t_max: robot.tension_max(),
            lo,
            hi,
        }
    }

    /// Evaluates one state into the given rows; returns the wrench and the status.
    pub fn evaluate(
        &mut self,
        state: &MotionState,
        lengths: &mut [f64],
        speeds: &mut [f64],
        accels: &mut [f64],
        tensions: &mut [f64],
    ) -> (Wrench, SampleStatus) {
        let wrench = dynamic_wrench(&self.body, &self.robot.gravity, &self.opts.applied, state);
        if self.packed.ik_into(&state.pose, &mut self.cables).is_err() {
            return (wrench, SampleStatus::OutsideFrame);
        }
        let n = lengths.len();
        let tol = FRAME_TOLERANCE;
        let outside = self
            .cables
            .platform_points_world
            .iter()
            .any(|p| (0..3).any(|k| p[k] < self.lo[k] - tol || p[k] > self.hi[k] + tol));
        lengths.copy_from_slice(&self.cables.lengths);
        let jac = self.cables.jacobian.as_slice();
        let (v, w) = (state.velocity, state.angular_velocity);
        let (a, al) = (state.acceleration, state.angular_acceleration);
        for i in 0..n {
            let u = Vector3::new(jac[i], jac[n + i], jac[2 * n + i]);
            let ri = self.cables.platform_points_world[i] - state.pose.position;
            let ld = v + w.cross(&ri);
            let ldd = a + al.cross(&ri) + w.cross(&w.cross(&ri));
            let qd = u.dot(&ld);
            speeds[i] = qd;
            accels[i] = u.dot(&ldd) + (ld.norm_squared() - qd * qd) / self.cables.lengths[i];
        }
        let wv = wrench.to_vector();
        let status = self.tensions(&wv, &wrench, tensions);
        let status = if outside {
            SampleStatus::OutsideFrame
        } else if !status.is_feasible() {
            status
        } else if let Some(c) = self
            .opts
            .winch
            .cable_speed_max
            .and_then(|vmax| speeds.iter().position(|s| s.abs() > vmax * (1.0 + 1e-9)))
        {
            SampleStatus::CableSpeed {
                cable: c,
                value: speeds[c],
            }
        } else if let Some(c) = self
            .opts
            .winch
            .cable_accel_max
            .and_then(|amax| accels.iter().position(|s| s.abs() > amax * (1.0 + 1e-9)))
        {
            SampleStatus::CableAccel {
                cable: c,
                value: accels[c],
            }
        } else {
            SampleStatus::Feasible
        };
        (wrench, status)
    }

    fn tensions(&mut self, wv: &Vector6<f64>, wrench: &Wrench, out: &mut [f64]) -> SampleStatus {
        let fast = crate::tension::fast_method(self.opts.method);
        if let Some(m) = fast {
            let (st, _) =
                self.fast
                    .solve_into(&self.cables.jacobian, wv, &self.t_min, &self.t_max, m, out);
            return match st {
                FastStatus::Feasible => SampleStatus::Feasible,
                FastStatus::Infeasible => SampleStatus::Tension("infeasible"),
                FastStatus::MethodFailed => SampleStatus::Tension("method-failed"),
                FastStatus::Singular => SampleStatus::Tension("singular"),
                FastStatus::Unbounded => SampleStatus::Tension("unbounded"),
            };
        }
        match self
            .general
            .solve(self.robot, &self.cables, wrench, self.opts.method)
        {
            Ok(sol) => {
                out.copy_from_slice(&sol.tensions);
                if sol.status.is_feasible() {
                    SampleStatus::Feasible
                } else {
                    SampleStatus::Tension(sol.status.kind())
                }
            }
            Err(_) => SampleStatus::Tension("solver-failed"),
        }
    }
}

/// The step of the check between samples: 1 ms, or a hundredth of the shortest segment when that
/// is shorter, at most 200,000 checks over the motion.
pub fn check_step(traj: &super::Trajectory) -> f64 {
    use crate::dynamics::PlannedMotion;
    let shortest = traj
        .segment_durations()
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    (1e-3f64)
        .min(shortest / 100.0)
        .max(traj.duration() / 200_000.0)
}

/// The verdict of a timed motion must not depend on its sampling: when the samples are farther
/// apart than [`check_step`], the motion is sampled again on that step (the same tension, winch,
/// frame and, for `elastic` cables, unstretched-length tests) and a first infeasibility found
/// between the samples becomes the summary's, said so. Returns the check's step when it ran.
pub fn check_between(
    robot: &Robot,
    traj: &super::Trajectory,
    opts: &SampleOptions,
    elastic: bool,
    summary: &mut Summary,
) -> crate::error::Result<Option<f64>> {
    let step = check_step(traj);
    if opts.dt <= step * (1.0 + 1e-9) {
        return Ok(None);
    }
    let mut fine = sample(robot, traj, &SampleOptions { dt: step, ..*opts })?;
    if elastic {
        check_unstretched(&mut fine, robot, &opts.winch);
    }
    let check = fine.summary(robot, &opts.winch);
    if let Some((t, why)) = check.first_infeasible {
        let earlier = summary
            .first_infeasible
            .as_ref()
            .is_none_or(|(t0, _)| t < *t0);
        if earlier {
            summary.first_infeasible = Some((
                t,
                format!("{why} (between the samples: the check every {step:.3e} s found it)"),
            ));
        }
        summary.feasible = false;
    }
    Ok(Some(step))
}
