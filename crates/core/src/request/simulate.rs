//! Simulate a plan or a held pose from user settings: what `cdpr simulate` and Python's
//! `Robot.simulate` compute, in one place.
//!
//! [`compute`] sets up what the simulation follows (a trajectory planned exactly as
//! [`super::trajectory::compute`] plans it, or a held pose), the controller, the integrator and
//! the winch limits (the task's unless given), checks the step against the stiffest cable and
//! runs [`crate::sim::simulate`]. Bad input, and a plan that cannot be followed, are errors; a run
//! that diverges is not (its [`SimResult::status`] says so). [`crate::report::SimulateReport`] is
//! its document.

use nalgebra::Vector6;

use crate::dynamics::PlannedMotion;
use crate::error::Short;
use crate::executable::{sim_winch_limits, SimulationCheck};
use crate::kinematics::check_inside_frame;
use crate::sim::{
    simulate, stable_step, Controller, Damping, Gains, Hold, IntegratorKind, Plan, RunOptions,
    SimModel, SimOptions, SimResult, WinchLimits, DEFAULT_DAMPING_RATIO, DEFAULT_DT,
};
use crate::{Error, Pose, Result, Robot, TensionMethod, Wrench};

use super::plan::{
    in_range, number_or, planned_robot, settings, task_robot, Overrides, PlanSettings,
};
use super::trajectory::{compute_named, TrajectoryRequest};

/// What to simulate and how.
#[derive(Debug, Clone, Default)]
pub struct SimulateRequest {
    /// A built-in robot or a robot file (default: the task's, else seed8).
    pub robot: Option<String>,
    /// Hold one pose (`position`, `rpy_deg` or `quaternion`) instead of following a path.
    pub hold: bool,
    /// The held position, m (default: the robot's home position).
    pub position: Option<[f64; 3]>,
    /// The held orientation: roll, pitch, yaw, degrees.
    pub rpy_deg: Option<[f64; 3]>,
    /// The held orientation as a quaternion w, x, y, z.
    pub quaternion: Option<[f64; 4]>,
    /// The path and its timing.
    pub plan: PlanSettings,
    /// Quintic: duration of every segment of the plan, s.
    pub segment_duration: Option<f64>,
    /// lengths (default), tensions or computed-torque.
    pub controller: Option<String>,
    /// Computed-torque proportional gains, 1/s² (one for every axis, or six).
    pub kp: Option<Vec<f64>>,
    /// Computed-torque derivative gains, 1/s (one or six).
    pub kd: Option<Vec<f64>>,
    /// Axial stiffness EA of every cable, N.
    pub stiffness: Option<f64>,
    /// Cable damping ratio ζ (default 0.1).
    pub damping_ratio: Option<f64>,
    /// Integration step, s (default 0.0005).
    pub dt: Option<f64>,
    /// rk4 (default) or semi-implicit.
    pub integrator: Option<String>,
    /// Control period, s.
    pub control_dt: Option<f64>,
    /// Simulated time, s (default: the plan's duration; 2 for a hold).
    pub duration: Option<f64>,
    /// The payload the plan and the length commands assume, kg.
    pub payload: Option<f64>,
    /// The payload the simulated body really carries, kg.
    pub actual_payload: Option<f64>,
    /// Winch speed limit, m/s of unstretched length.
    pub winch_speed_max: Option<f64>,
    /// Winch acceleration limit, m/s².
    pub winch_accel_max: Option<f64>,
    /// Tension method of the inverse dynamics.
    pub method: Option<String>,
    /// Least tension for every cable, N.
    pub tension_min: Option<f64>,
    /// Greatest tension for every cable, N (may be infinite).
    pub tension_max: Option<f64>,
    /// Time between samples, s (default 0.01).
    pub sample_dt: Option<f64>,
    /// Obstacles files the plan must clear (with the task's).
    pub obstacles: Vec<std::path::PathBuf>,
    /// Least distance kept from the obstacles, m.
    pub clearance: Option<f64>,
}

/// One gain for every axis or six, each in `0..=1e6`.
fn gains(what: &str, given: Option<&[f64]>, default: Vector6<f64>) -> Result<Vector6<f64>> {
    let Some(v) = given else {
        return Ok(default);
    };
    let g = match v.len() {
        1 => Vector6::repeat(v[0]),
        6 => Vector6::from_column_slice(v),
        n => {
            return Err(Error::Invalid(format!(
                "{what} needs 1 or 6 comma-separated gains, got {n}"
            )))
        }
    };
    if g.iter().any(|&x| !(0.0..=1e6).contains(&x)) {
        let text: Vec<String> = v.iter().map(f64::to_string).collect();
        return Err(Error::Invalid(format!(
            "{what}: gains must lie in 0..1e6, got {}",
            text.join(",")
        )));
    }
    Ok(g)
}

fn controller(a: &SimulateRequest) -> Result<Controller> {
    let ct = a.kp.is_some() || a.kd.is_some();
    let c = match a.controller.as_deref().unwrap_or("lengths") {
        "lengths" => Controller::Lengths,
        "tensions" => Controller::Tensions,
        "computed-torque" => {
            let d = Gains::default();
            Controller::ComputedTorque(Gains {
                kp: gains("--kp", a.kp.as_deref(), d.kp)?,
                kd: gains("--kd", a.kd.as_deref(), d.kd)?,
            })
        }
        other => {
            return Err(Error::Invalid(format!(
            "--controller: unknown controller '{other}'; use lengths, tensions or computed-torque"
        )))
        }
    };
    if ct && !matches!(c, Controller::ComputedTorque(_)) {
        return Err(Error::Invalid(
            "--kp and --kd are gains of --controller computed-torque".into(),
        ));
    }
    Ok(c)
}

/// What the simulation follows: the motion, the robots of the plan and of the body, the tension
/// method, and how long the plan lasts.
struct Setup {
    motion: Box<dyn PlannedMotion>,
    planned: Robot,
    actual: Robot,
    method: TensionMethod,
    profile: &'static str,
    plan_duration: f64,
    /// The task's winch limits (of the unstretched lengths): the default of the simulation's.
    winch: WinchLimits,
    /// What simulating the plan showed while planning it (verification).
    check: Option<SimulationCheck>,
}

/// Every cable's axial stiffness set to `ea` (when given).
fn set_stiffness(robot: &mut Robot, ea: Option<f64>) {
    if let Some(ea) = ea {
        for c in &mut robot.cables {
            c.properties.axial_stiffness = ea;
        }
    }
}

/// The held pose of `a`, with the robot's home position when none is given.
fn held_pose(a: &SimulateRequest, robot: &Robot) -> Result<Pose> {
    let position = a.position.unwrap_or_else(|| robot.home_position.into());
    match (a.rpy_deg, a.quaternion) {
        (_, Some(q)) => Pose::from_quaternion(position, q),
        (Some(r), None) => Pose::from_rpy_deg(position, r),
        (None, None) => Pose::from_rpy_deg(position, [0.0; 3]),
    }
}

/// The plan (a trajectory planned as `trajectory` plans it, or a held pose) and the robots.
fn setup(a: &SimulateRequest, given: Option<Robot>) -> Result<Setup> {
    let pose_flag = [
        ("--position", a.position.is_some()),
        ("--rpy", a.rpy_deg.is_some()),
        ("--quat", a.quaternion.is_some()),
    ]
    .into_iter()
    .find_map(|(f, given)| given.then_some(f));
    match (a.hold, a.plan.has_path()) {
        (false, false) => {
            return Err(Error::Invalid(
                "say what to follow: --task FILE.toml, --via X,Y,Z[,R,P,Y] (two or more), or --hold (hold --position/--rpy)".into(),
            ))
        }
        (true, _) => {
            if let Some(flag) = a
                .plan
                .first_path_flag()
                .or(a.segment_duration.map(|_| "--segment-duration"))
            {
                return Err(Error::Invalid(format!(
                    "--hold holds one pose: {flag} is for a trajectory (--task or --via)"
                )));
            }
        }
        (false, true) => {
            if let Some(flag) = pose_flag {
                return Err(Error::Invalid(format!(
                    "{flag} is the pose of --hold; a trajectory starts at its first via"
                )));
            }
        }
    }
    let ea = a
        .stiffness
        .map(|t| in_range("--stiffness", t, 1.0, 1e12))
        .transpose()?;
    let payload = a
        .payload
        .map(|t| in_range("--payload", t, 0.0, 1e6))
        .transpose()?;
    let winch;
    let mut check = None;
    let (mut base, mut planned, method, motion, profile): (_, _, _, Box<dyn PlannedMotion>, _) =
        if a.hold {
            let (mut task, _) = settings(
                &PlanSettings::default(),
                &Overrides {
                    robot: a.robot.as_deref(),
                    method: a.method.as_deref(),
                    ..Overrides::default()
                },
            )?;
            task.payload = payload;
            let base = task_robot(&task, None, given, a.tension_min, a.tension_max)?;
            let planned = planned_robot(&base, &task)?;
            winch = sim_winch_limits(&task.winch_limits());
            let method: TensionMethod = task.method.as_deref().unwrap_or("exact-qp").parse()?;
            let pose = held_pose(a, &planned)?;
            check_inside_frame(&planned, &pose)?;
            let hold = Hold {
                pose,
                duration: number_or("--duration", a.duration, 2.0, 1e-6, 3600.0)?,
            };
            (base, planned, method, Box::new(hold), "hold")
        } else {
            let verify = a.plan.verify_simulation;
            let plan_request = TrajectoryRequest {
                robot: a.robot.clone(),
                plan: a.plan.clone(),
                duration: a.segment_duration,
                payload,
                method: a.method.clone(),
                tension_min: a.tension_min,
                tension_max: a.tension_max,
                stiffness: a.stiffness.filter(|_| verify),
                damping_ratio: a.damping_ratio.filter(|_| verify),
                obstacles: a.obstacles.clone(),
                clearance: a.clearance,
                ..TrajectoryRequest::default()
            };
            let run = compute_named(&plan_request, given, "--segment-duration")?;
            winch = sim_winch_limits(&run.opts.winch);
            check = run.check.clone();
            if let Some(c) = check.as_ref().filter(|c| !c.passed) {
                return Err(Error::Invalid(format!(
                    "the plan did not pass its simulation check after {} rounds, so it was not simulated: {} (`cdpr trajectory` with the same flags shows it)",
                    c.rounds,
                    c.failure.as_deref().unwrap_or("")
                )));
            }
            if let Some(why) = run.infeasible() {
                return Err(Error::Invalid(format!(
                    "the plan cannot be followed, so it was not simulated: {why} (`cdpr trajectory` with the same flags shows the plan)"
                )));
            }
            let Some(traj) = run.trajectory() else {
                return Err(Error::Invalid(
                    "a feasible plan without a trajectory".into(),
                ));
            };
            (
                run.base.clone(),
                run.robot.clone(),
                run.opts.method,
                Box::new(traj.clone()),
                run.kind.name(),
            )
        };
    set_stiffness(&mut base, ea);
    set_stiffness(&mut planned, ea);
    let actual = number_or(
        "--actual-payload",
        a.actual_payload,
        planned.payload_mass,
        0.0,
        1e6,
    )?;
    let plan_duration = motion.duration();
    Ok(Setup {
        actual: base.with_payload_mass(actual)?,
        planned,
        method,
        motion,
        profile,
        plan_duration,
        winch,
        check,
    })
}

/// The settings a run reports besides its result.
#[derive(Debug, Clone)]
pub struct RunSettings {
    /// The simulated robot's name.
    pub robot: String,
    /// The controller's name.
    pub controller: &'static str,
    /// The integrator.
    pub integrator: IntegratorKind,
    /// The plan's profile (`hold` for a held pose).
    pub profile: &'static str,
    /// The plan's duration, s.
    pub plan_duration: f64,
    /// The integration step, s.
    pub dt: f64,
    /// The simulated time asked for, s.
    pub duration: f64,
    /// The largest stable step at the stiffest moment, s.
    pub stable_dt: f64,
    /// The highest natural frequency of the cables, rad/s.
    pub omega_max: f64,
    /// The payload the plan assumes, kg.
    pub planned_payload: f64,
    /// The payload the body carries, kg.
    pub actual_payload: f64,
    /// The winch limits the simulation applied.
    pub winch: WinchLimits,
    /// What simulating the plan showed while planning it (verification).
    pub check: Option<SimulationCheck>,
}

/// A finished simulation: its settings and result.
pub struct SimRun {
    /// The settings the run used.
    pub settings: RunSettings,
    /// The result (status, samples, errors).
    pub result: SimResult,
}

/// Runs the simulation `a` describes (for `robot` when given, else the robot the settings or the
/// task name).
pub fn compute(a: &SimulateRequest, robot: Option<Robot>) -> Result<SimRun> {
    let controller = controller(a)?;
    let integrator: IntegratorKind = a.integrator.as_deref().unwrap_or("rk4").parse()?;
    let dt = number_or("--dt", a.dt, DEFAULT_DT, 1e-6, 0.01)?;
    let zeta = number_or(
        "--damping-ratio",
        a.damping_ratio,
        DEFAULT_DAMPING_RATIO,
        0.0,
        10.0,
    )?;
    if a.plan.verify_simulation && controller == Controller::Tensions {
        return Err(Error::Invalid(
            "--verify-simulation checks a plan on length-controlled winches; with --controller tensions it would verify nothing (use lengths or computed-torque)".into(),
        ));
    }
    let setup = setup(a, robot)?;
    // The task's winch limits unless a setting says otherwise.
    let limit = |what, value, default| number_or(what, value, default, 1e-9, 1e9);
    let winch = WinchLimits {
        max_speed: limit(
            "--winch-speed-max",
            a.winch_speed_max,
            setup.winch.max_speed,
        )?,
        max_accel: limit(
            "--winch-accel-max",
            a.winch_accel_max,
            setup.winch.max_accel,
        )?,
    };
    let duration = number_or("--duration", a.duration, setup.plan_duration, 1e-6, 3600.0)?;
    let sample_dt = number_or("--sample-dt", a.sample_dt, 0.01, dt, 3600.0)?;
    let default_control = match controller {
        Controller::ComputedTorque(_) => 1e-3_f64.max(dt),
        _ => dt,
    };
    let control_dt = number_or("--control-dt", a.control_dt, default_control, dt, 1.0)?;
    if duration < dt {
        return Err(Error::Invalid(format!(
            "--duration {} s is shorter than one integration step (--dt {} s): the simulation would run a whole step past it; give a longer --duration or a smaller --dt",
            Short(duration),
            Short(dt)
        )));
    }
    if duration / dt > 1e8 {
        return Err(Error::Invalid(format!(
            "--duration {} s at --dt {} s is more than 1e8 steps",
            Short(duration),
            Short(dt)
        )));
    }
    let model = SimModel::new(
        &setup.actual,
        SimOptions {
            dt,
            integrator,
            damping: Damping::Ratio(zeta),
            winch,
            applied: Wrench::zero(),
        },
    )?;
    let mut plan = Plan::new(
        setup.motion.as_ref(),
        &setup.planned,
        Wrench::zero(),
        setup.method,
    );
    if !plan.at(0.0)?.feasible {
        let p = plan.at(0.0)?.state.pose.position;
        return Err(Error::Invalid(format!(
            "the pose cannot be held: no tensions within the limits balance the planned {} kg at ({:.3}, {:.3}, {:.3}) m",
            setup.planned.payload_mass, p.x, p.y, p.z
        )));
    }
    let stable = stable_step(&model, &mut plan, 50)?;
    if dt > stable.dt_max {
        return Err(Error::Invalid(format!(
            "--dt {} s is too large for the stiffest cable (highest natural frequency {:.1} rad/s at t = {:.3} s): rk4 is stable up to dt = {:.3e} s; use a smaller --dt or --integrator semi-implicit",
            Short(dt), stable.omega_max, stable.at, stable.dt_max
        )));
    }
    let result = simulate(
        &model,
        &mut plan,
        &controller,
        &RunOptions {
            duration,
            sample_dt,
            control_dt,
            initial: None,
        },
    )?;
    Ok(SimRun {
        settings: RunSettings {
            robot: setup.actual.name.clone(),
            controller: controller.name(),
            integrator,
            profile: setup.profile,
            plan_duration: setup.plan_duration,
            dt,
            duration,
            stable_dt: stable.dt_max,
            omega_max: stable.omega_max,
            planned_payload: setup.planned.payload_mass,
            actual_payload: setup.actual.payload_mass,
            winch,
            check: setup.check.clone(),
        },
        result,
    })
}
