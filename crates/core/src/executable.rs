//! Motion the robot can execute: a timing that holds on its elastic cables and its winches,
//! checked by simulating it.
//!
//! The time-optimal timing (TOPP-RA, `trajectory::time_optimal`) is optimal for rigid cables: its
//! path acceleration `s̈` is piecewise constant, so the planned tensions jump at every switch, the
//! stretch `l τ / EA` jumps with them, and the winch, which drives the unstretched length
//! `L0 = l / (1 + τ/EA)`, would have to jump too. A user who sends that plan to a robot on
//! length-controlled winches loses the load (slack cables, tensions past the limits, tens of cm off
//! the path once the winches' own limits act).
//!
//! **Method: a smoothed optimum, re-verified** (the input-shaping family: a time-optimal profile
//! convolved with short moving averages, as in jerk-limited NC interpolation and Singer and
//! Seering's input shaping, ASME J. Dyn. Sys. 1990; TOPP-RA is Pham and Pham, IEEE T-RO 2018):
//!
//! 1. Plan the time-optimal timing on a tightened problem: tension limits narrowed by `δ` (the
//!    simulated tensions differ from the planned by the dynamic error times the cable stiffness),
//!    the winch limits of `l̇` and `l̈` scaled by `κ < 1` (what is left of `a_max` pays for the
//!    stretch changing, `L̈0 − l̈ ≈ −l τ̈ / EA`).
//! 2. Filter each segment's `s(t)` by two moving averages of width `w` ([`TimeScaling::smoothed`]):
//!    `s̈` becomes continuously differentiable, so the tensions are too and `L̈0` is bounded
//!    (about `l Δτ / (EA w²)` for a tension jump `Δτ`). The path is unchanged; each segment lasts
//!    `2w` longer.
//! 3. Simulate the plan with the robot's elastic cables (its `axial_stiffness`), the cable damping,
//!    the lengths controller (whose reference compensates that damping, `sim::control`) and the
//!    winch limits ([`crate::sim`]), on for [`SETTLE`] past the plan's end holding its last pose,
//!    and accept it only if no cable goes slack, every simulated tension stays within the true
//!    limits, the platform stays within the tracking tolerance of the plan, and the winch commands
//!    (the references the lengths controller sends, every step) stay within the winch limits (and
//!    the optional jerk and tension-rate limits). The references carry `smooth-qp` tensions within the robot's own
//!    limits (`crate::tension::fast` smooth.rs): the exact QP's active-set switches would turn a
//!    tension's rate in one step, and so the winch's speed.
//! 4. Otherwise tighten (wider `w`, larger `δ`, smaller `κ`) and re-plan, a bounded number of
//!    rounds; the [`SimulationCheck`] says how it went, and a plan that never passed says so.
//!
//! The first round's width comes from the rigid plan itself: the largest tension jump `Δτ` between
//! its grid intervals gives `w = √(l_max Δτ / (EA (1 − κ) a_max))`, the width at which the stretch's
//! acceleration fits in the share of `a_max` the tightened `l̈` leaves.
//!
//! Other profiles are checked the same way; trapezoid and s-curve re-plan with their limits scaled
//! down, the quintic with longer segments. The trapezoid's acceleration jumps as the optimum's
//! does, so it is smoothed the same way; the s-curve's and the quintic's are continuous and are
//! not.

// `!(x > 0.0)` on purpose: unlike `x <= 0.0` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::dynamics::PlannedMotion;
use crate::error::{Error, Result};
use crate::robot::Robot;
use crate::sim::{
    simulate, Controller, Damping, Plan as SimPlan, RunOptions, SimModel, SimOptions, SimStatus,
    WinchLimits as SimWinchLimits, DEFAULT_DAMPING_RATIO, DEFAULT_DT,
};
use crate::tension::TensionMethod;
use crate::trajectory::{
    plan, sample, Infeasibility, MotionLimits, Path, Plan, Profile, Task, TaskRun,
    TimeOptimalReport, TimeScaling, Trajectory, WinchLimits,
};
use crate::wrench::Wrench;

/// The default tracking tolerance, m.
pub const DEFAULT_MAX_TRACKING_ERROR: f64 = 1e-3;
/// How long the simulation of a plan goes on holding its last pose, s: the winch references
/// settle (the damper-compensating lag of the lengths controller, a few ms) and the platform must
/// stay within the tolerance until they have.
pub const SETTLE: f64 = 0.1;
/// The default number of planning rounds.
pub const DEFAULT_ROUNDS: usize = 10;

/// How a plan is verified by simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerifyOptions {
    /// Cable damping ratio ζ of the simulation.
    pub damping_ratio: f64,
    /// Greatest distance of the platform from its plan, m.
    pub max_tracking_error: f64,
    /// Greatest winch jerk `|L⃛0|`, m/s³ (none: not checked).
    pub cable_jerk_max: Option<f64>,
    /// Greatest rate of change of a planned tension, N/s (none: not checked).
    pub tension_rate_max: Option<f64>,
    /// Planning rounds at most (≥ 1).
    pub rounds: usize,
    /// Integration step of the simulation, s.
    pub dt: f64,
    /// The tension method of the winch references (the tensions whose stretch the lengths
    /// controller adds to the planned lengths): smooth-qp by default, whose tensions have no
    /// active-set kinks (a kink in `τ(t)` is a step in the winch speed).
    pub method: TensionMethod,
    /// An external wrench besides gravity (world frame, about the platform origin).
    pub applied: Wrench,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        Self {
            damping_ratio: DEFAULT_DAMPING_RATIO,
            max_tracking_error: DEFAULT_MAX_TRACKING_ERROR,
            cable_jerk_max: None,
            tension_rate_max: None,
            rounds: DEFAULT_ROUNDS,
            dt: DEFAULT_DT,
            method: TensionMethod::SmoothQp,
            applied: Wrench::zero(),
        }
    }
}

impl VerifyOptions {
    /// Errors unless every limit is positive and finite, the damping ratio in 0..10 and the
    /// rounds 1..=20.
    pub fn validate(&self) -> Result<()> {
        for (what, v) in [
            ("tracking tolerance", Some(self.max_tracking_error)),
            ("winch jerk limit", self.cable_jerk_max),
            ("tension rate limit", self.tension_rate_max),
            ("simulation step", Some(self.dt)),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(Error::Invalid(format!(
                        "the {what} must be a positive finite number, got {v}"
                    )));
                }
            }
        }
        if !(self.damping_ratio.is_finite() && (0.0..=10.0).contains(&self.damping_ratio)) {
            return Err(Error::Invalid(format!(
                "the damping ratio must lie in 0..10, got {}",
                self.damping_ratio
            )));
        }
        if !(1..=20).contains(&self.rounds) {
            return Err(Error::Invalid(format!(
                "the planning rounds must be 1 to 20, got {}",
                self.rounds
            )));
        }
        Ok(())
    }
}

/// What the simulation of a plan showed (the last round's); serialised as the reports'
/// `simulation_check` object (`crate::report::CheckReport`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SimulationCheck {
    /// Every criterion held.
    pub passed: bool,
    /// Planning rounds taken.
    pub rounds: usize,
    /// Cables that went slack (count of events).
    pub slack_events: usize,
    /// Least simulated tension, N.
    pub min_tension: f64,
    /// Greatest simulated tension, N.
    pub max_tension: f64,
    /// Greatest distance of the platform from its plan, m.
    pub max_position_error: f64,
    /// The winch commands' greatest speed, m/s.
    pub max_winch_speed: f64,
    /// Their greatest acceleration, m/s².
    pub max_winch_accel: f64,
    /// Their greatest jerk, m/s³.
    pub max_winch_jerk: f64,
    /// The planned tensions' greatest rate of change, N/s.
    pub max_tension_rate: f64,
    /// The least axial stiffness EA of the cables simulated, N.
    pub stiffness: f64,
    /// The cable damping ratio simulated.
    pub damping_ratio: f64,
    /// The width of each moving average of the accepted timing, s (0: not smoothed).
    pub smoothing: f64,
    /// The duration of the plan for rigid cables (the first round's plan before smoothing), s.
    pub rigid_duration: f64,
    /// The duration of the plan, s.
    pub duration: f64,
    /// Why the last round failed, in words (none when it passed).
    pub failure: Option<String>,
    /// Which kinds of criteria failed (what re-planning tightens; not in the reports).
    #[serde(skip)]
    pub violated: Violations,
}

/// The kinds of criteria a simulated plan failed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Violations {
    /// Divergence, slack, tracking error or tension rate.
    pub motion: bool,
    /// A simulated tension outside its limits.
    pub tensions: bool,
    /// A winch command beyond the speed limit.
    pub winch_speed: bool,
    /// A winch command beyond the acceleration or jerk limit.
    pub winch_accel: bool,
}

impl Violations {
    /// Whether any failed.
    pub fn any(&self) -> bool {
        self.motion || self.tensions || self.winch_speed || self.winch_accel
    }
}

/// A plan verified by simulation.
// One value per plan: the size of the timed variant does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Verified {
    /// The last round's plan (passed or not: see the check).
    Timed {
        /// The timed path.
        trajectory: Trajectory,
        /// The time-optimal planner's report of the last round.
        report: Option<TimeOptimalReport>,
        /// The rigid optimum (the first round before tightening and smoothing).
        rigid: Trajectory,
        /// What the simulation showed.
        check: SimulationCheck,
    },
    /// No timing exists even for rigid cables.
    Infeasible(Infeasibility),
}

/// The winch limits a time-optimal profile plans with (speed, acceleration of every winch), as the
/// simulation's limits of the unstretched lengths; none for the other profiles.
pub fn winch_limits_of(profile: &Profile) -> SimWinchLimits {
    match profile {
        Profile::TimeOptimal(o) => sim_winch_limits(&o.winch),
        _ => SimWinchLimits::default(),
    }
}

/// A task's winch limits as the simulation's limits of the unstretched lengths (none: infinite).
pub fn sim_winch_limits(w: &WinchLimits) -> SimWinchLimits {
    SimWinchLimits {
        max_speed: w.cable_speed_max.unwrap_or(f64::INFINITY),
        max_accel: w.cable_accel_max.unwrap_or(f64::INFINITY),
    }
}

/// Plans `path` for `robot` with `profile` and verifies it by simulation on `robot`'s elastic
/// cables with `winch` limits (of the unstretched lengths), re-planning tighter while it fails
/// (see the module docs).
pub fn plan_verified(
    robot: &Robot,
    path: &Path,
    profile: &Profile,
    winch: SimWinchLimits,
    opts: &VerifyOptions,
) -> Result<Verified> {
    opts.validate()?;
    winch.validate()?;
    let stiffness = robot
        .cables
        .iter()
        .map(|c| c.properties.axial_stiffness)
        .fold(f64::INFINITY, f64::min);
    if !(stiffness.is_finite() && stiffness > 0.0) {
        return Err(Error::Invalid(format!(
            "robot {}: verifying by simulation needs elastic cables (a finite axial stiffness EA); give the cables an axial_stiffness or pass --stiffness",
            robot.name
        )));
    }
    let (rigid, _) = match plan(robot, path, profile)? {
        Plan::Timed(t, r) => (t, r),
        Plan::Infeasible(i) => return Ok(Verified::Infeasible(i)),
    };
    let rigid_duration = rigid.duration();
    let mut tight = Tightening {
        width: initial_width(robot, &rigid, winch, opts)?,
        kappa: 0.95,
        speed: 0.975,
        margin: 0.003 * range_of(robot),
        round: 0,
    };
    let mut last = None;
    for round in 0..opts.rounds {
        tight.round = round;
        let Some((traj, report, mut check)) = plan_round(robot, path, profile, winch, opts, tight)?
        else {
            // Too tight: the last plan that could be made stands.
            break;
        };
        check.rounds = round + 1;
        check.rigid_duration = rigid_duration;
        let v = check.violated;
        last = Some((traj, report, check));
        if !v.any() {
            break;
        }
        // Tighten what failed: a wider smoothing for the motion (slack, tensions, tracking,
        // tension rate), less of the acceleration limit for the winch acceleration and jerk, less
        // of the speed limit for the winch speed, a wider tension margin for the tensions.
        if v.motion || v.winch_accel {
            tight.width *= 1.4;
        }
        if v.winch_accel {
            tight.kappa *= 0.9;
        }
        if v.winch_speed {
            tight.speed *= 0.97;
        }
        if v.tensions {
            tight.margin = (2.0 * tight.margin).max(0.003 * range_of(robot));
        }
    }
    let Some((trajectory, report, check)) = last else {
        return Err(Error::Invalid(
            "no round could be planned: the tightened limits admit no motion".into(),
        ));
    };
    Ok(Verified::Timed {
        trajectory,
        report,
        rigid,
        check,
    })
}

/// How one round tightens the problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tightening {
    /// Width of each of the two moving averages, s (time-optimal only).
    pub width: f64,
    /// The share of the winch acceleration limit the rigid plan may use (time-optimal).
    pub kappa: f64,
    /// The share of the winch speed limit it may use (time-optimal).
    pub speed: f64,
    /// Tension margin at both ends of every cable's limits, N.
    pub margin: f64,
    /// The round, from 0 (the other profiles' limits shrink with it).
    pub round: usize,
}

/// One round: plans `path` on the tightened problem, smooths a time-optimal timing and simulates
/// it (see [`plan_verified`]); `None` when the tightened problem has no timing.
pub fn plan_round(
    robot: &Robot,
    path: &Path,
    profile: &Profile,
    winch: SimWinchLimits,
    opts: &VerifyOptions,
    tight: Tightening,
) -> Result<Option<(Trajectory, Option<TimeOptimalReport>, SimulationCheck)>> {
    let planned = narrowed(robot, tight.margin)?;
    let (traj, report) = match plan(&planned, path, &tightened(profile, &tight))? {
        Plan::Timed(t, r) => (t, r),
        Plan::Infeasible(_) => return Ok(None),
    };
    // The profiles whose acceleration jumps are smoothed (the s-curve's and the quintic's is
    // continuous already).
    let jumps = matches!(profile, Profile::TimeOptimal(_) | Profile::Trapezoid(_));
    let traj = match traj.smoothed([tight.width, tight.width]) {
        Some(t) if jumps => t?,
        _ => traj,
    };
    let mut check = simulate_check(robot, &traj, winch, opts)?;
    check.smoothing = match traj.scalings().first() {
        Some(TimeScaling::Smoothed(s)) => s.widths()[0],
        _ => 0.0,
    };
    Ok(Some((traj, report, check)))
}

/// The narrowest tension range of `robot`'s cables, N (0 when unbounded).
fn range_of(robot: &Robot) -> f64 {
    let r = robot
        .cables
        .iter()
        .map(|c| c.limits.max - c.limits.min)
        .fold(f64::INFINITY, f64::min);
    if r.is_finite() {
        r
    } else {
        0.0
    }
}

/// `robot` with every cable's tension limits narrowed by `margin` (N) at both ends (at most a
/// quarter of the range each).
fn narrowed(robot: &Robot, margin: f64) -> Result<Robot> {
    let mut r = robot.clone();
    for c in &mut r.cables {
        let m = margin.min(0.25 * (c.limits.max - c.limits.min));
        c.limits.min += m;
        if c.limits.max.is_finite() {
            c.limits.max -= m;
        }
    }
    Ok(r)
}

/// `profile` tightened: winch accelerations scaled by `κ`, speeds by the speed share
/// (time-optimal), platform limits by `0.85^round` (trapezoid, s-curve), segment durations by
/// `1.15^round` (quintic).
fn tightened(profile: &Profile, tight: &Tightening) -> Profile {
    let f = 0.85f64.powi(tight.round as i32);
    let scale = |l: &MotionLimits, f: f64| MotionLimits {
        speed: l.speed.map(|v| v * f),
        accel: l.accel.map(|v| v * f),
        jerk: l.jerk.map(|v| v * f),
        angular_speed: l.angular_speed.map(|v| v * f),
        angular_accel: l.angular_accel.map(|v| v * f),
        angular_jerk: l.angular_jerk.map(|v| v * f),
    };
    match profile {
        Profile::TimeOptimal(o) => {
            let mut o = *o;
            o.winch.cable_speed_max = o.winch.cable_speed_max.map(|v| v * tight.speed);
            o.winch.cable_accel_max = o.winch.cable_accel_max.map(|v| v * tight.kappa);
            Profile::TimeOptimal(o)
        }
        Profile::Trapezoid(l) => Profile::Trapezoid(scale(l, f)),
        Profile::SCurve(l) => Profile::SCurve(scale(l, f)),
        Profile::Quintic { durations } => Profile::Quintic {
            durations: durations.iter().map(|d| d / f).collect(),
        },
    }
}

/// The first round's moving-average width, s: from the rigid plan's largest tension jump between
/// neighbouring instants (`Δτ`, checked every 1 ms), `w = √(l_max Δτ / (EA a_max))` (the width at
/// which the stretch `l Δτ / EA` changes at about `a_max`), at least 20 ms; 50 ms without an
/// acceleration limit.
fn initial_width(
    robot: &Robot,
    rigid: &Trajectory,
    winch: SimWinchLimits,
    opts: &VerifyOptions,
) -> Result<f64> {
    if !winch.max_accel.is_finite() {
        return Ok(0.05);
    }
    let mut plan = SimPlan::new(rigid, robot, opts.applied, opts.method);
    let n = ((rigid.duration() / 1e-3).ceil() as usize).clamp(2, 100_000);
    let (mut jump, mut l_max): (f64, f64) = (0.0, 0.0);
    let mut previous: Option<Vec<f64>> = None;
    for k in 0..=n {
        let p = plan.at(rigid.duration() * k as f64 / n as f64)?;
        l_max = p.lengths.iter().fold(l_max, |a, b| a.max(*b));
        if let Some(prev) = &previous {
            for (a, b) in prev.iter().zip(&p.tensions) {
                jump = jump.max((a - b).abs());
            }
        }
        previous = Some(p.tensions.clone());
    }
    let ea = robot
        .cables
        .iter()
        .map(|c| c.properties.axial_stiffness)
        .fold(f64::INFINITY, f64::min);
    Ok((l_max * jump / (ea * winch.max_accel)).sqrt().max(0.02))
}

/// Simulates `traj` (planned for `robot` with its limits narrowed) on `robot` with
/// the lengths controller and `winch` limits, and judges it.
fn simulate_check(
    robot: &Robot,
    traj: &Trajectory,
    winch: SimWinchLimits,
    opts: &VerifyOptions,
) -> Result<SimulationCheck> {
    let model = SimModel::new(
        robot,
        SimOptions {
            dt: opts.dt,
            damping: Damping::Ratio(opts.damping_ratio),
            winch,
            applied: opts.applied,
            ..SimOptions::default()
        },
    )?;
    // The references within the robot's own limits: the plan kept the narrowed ones, so the
    // smooth tensions have the margin as room to bend in.
    let mut plan = SimPlan::new(traj, robot, opts.applied, opts.method);
    let duration = traj.duration();
    let r = simulate(
        &model,
        &mut plan,
        &Controller::Lengths,
        &RunOptions {
            duration: duration + SETTLE,
            sample_dt: duration,
            control_dt: opts.dt,
            initial: None,
        },
    )?;
    let min_tension = r
        .least_tensions
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let max_tension = r.peak_tensions.iter().copied().fold(0.0, f64::max);
    let c = r.commands;
    let mut failures = Vec::new();
    let mut v = Violations::default();
    if let SimStatus::Diverged { t, reason } = &r.status {
        v.motion = true;
        failures.push(format!("the simulation diverged at t = {t:.4} s: {reason}"));
    }
    if let Some(e) = r.slack_events.first() {
        v.motion = true;
        failures.push(format!(
            "{} slack events (first cable {} at t = {:.4} s)",
            r.slack_events.len(),
            e.cable,
            e.t
        ));
    }
    for (i, cable) in robot.cables.iter().enumerate() {
        let (lo, hi) = (r.least_tensions[i], r.peak_tensions[i]);
        if lo < cable.limits.min || hi > cable.limits.max {
            v.tensions = true;
            failures.push(format!(
                "cable {} reaches {lo:.1} … {hi:.1} N outside its limits {} … {} N",
                i + 1,
                cable.limits.min,
                cable.limits.max
            ));
            break;
        }
    }
    if r.max_position_error > opts.max_tracking_error {
        v.motion = true;
        failures.push(format!(
            "the platform leaves the plan by {} (tolerance {})",
            crate::report::small_distance(r.max_position_error),
            crate::report::small_distance(opts.max_tracking_error)
        ));
    }
    // Rounding of a reference exactly at a limit is not a violation.
    let over = |v: f64, limit: f64| v > limit * (1.0 + 1e-9);
    if over(c.max_speed, winch.max_speed) {
        v.winch_speed = true;
        failures.push(format!(
            "the winch commands reach {:.3} m/s (limit {} m/s)",
            c.max_speed, winch.max_speed
        ));
    }
    if over(c.max_accel, winch.max_accel) {
        v.winch_accel = true;
        failures.push(format!(
            "the winch commands reach {:.3} m/s² (limit {} m/s²)",
            c.max_accel, winch.max_accel
        ));
    }
    if let Some(j) = opts.cable_jerk_max {
        if over(c.max_jerk, j) {
            v.winch_accel = true;
            failures.push(format!(
                "the winch commands reach {:.1} m/s³ (limit {j} m/s³)",
                c.max_jerk
            ));
        }
    }
    if let Some(rate) = opts.tension_rate_max {
        if over(c.max_tension_rate, rate) {
            v.motion = true;
            failures.push(format!(
                "the planned tensions change at {:.0} N/s (limit {rate} N/s)",
                c.max_tension_rate
            ));
        }
    }
    Ok(SimulationCheck {
        passed: failures.is_empty(),
        rounds: 1,
        slack_events: r.slack_events.len(),
        min_tension,
        max_tension,
        max_position_error: r.max_position_error,
        max_winch_speed: c.max_speed,
        max_winch_accel: c.max_accel,
        max_winch_jerk: c.max_jerk,
        max_tension_rate: c.max_tension_rate,
        stiffness: model
            .axial_stiffness()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min),
        damping_ratio: opts.damping_ratio,
        smoothing: 0.0,
        rigid_duration: duration,
        duration,
        failure: (!failures.is_empty()).then(|| failures.join("; ")),
        violated: v,
    })
}

/// The verification options a task asks for (`max_tracking_error`, `cable_jerk_max`,
/// `tension_rate_max`, its tension method), the rest the defaults.
pub fn task_verify_options(task: &Task) -> Result<VerifyOptions> {
    Ok(VerifyOptions {
        max_tracking_error: task
            .max_tracking_error
            .unwrap_or(DEFAULT_MAX_TRACKING_ERROR),
        cable_jerk_max: task.cable_jerk_max,
        tension_rate_max: task.tension_rate_max,
        ..VerifyOptions::default()
    })
}

/// [`Task::run`], verified by simulation when the task says `verify_simulation = true` (the
/// task's winch limits bound the unstretched lengths; `opts` as [`plan_verified`] takes them):
/// the samples are the accepted plan's, with its check.
pub fn run_task(
    task: &Task,
    robot: &Robot,
    opts: &VerifyOptions,
) -> Result<(TaskRun, Option<SimulationCheck>)> {
    if task.verify_simulation != Some(true) {
        return Ok((task.run(robot)?, None));
    }
    let path = task.path_for(robot)?;
    let profile = task.to_profile()?;
    let sample_opts = task.sample_options()?;
    let winch = sim_winch_limits(&task.winch_limits());
    Ok(match plan_verified(robot, &path, &profile, winch, opts)? {
        Verified::Timed {
            trajectory,
            report,
            check,
            ..
        } => {
            let samples = sample(robot, &trajectory, &sample_opts)?;
            let summary = samples.summary(robot, &sample_opts.winch);
            (
                TaskRun::Timed {
                    trajectory,
                    report,
                    samples,
                    summary,
                },
                Some(check),
            )
        }
        Verified::Infeasible(i) => (TaskRun::Untimed(i), None),
    })
}
