//! `cdpr simulate`: forward dynamics of the platform on elastic cables under a controller
//! (`core::sim`), following a planned trajectory (`--task`, `--via`: planned by the same code as
//! `cdpr trajectory`, `trajectory::compute`) or a held pose (`--hold`); a summary table or JSON,
//! and the samples as CSV or JSON.
//!
//! A plan that cannot be followed (no timing, or a sample outside the tension or winch limits) is
//! reported and not simulated. [`compute`] runs everything from the flags; [`simulate_json`] is
//! the `--json` document, also what the Python package's `Robot.simulate` returns.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use nalgebra::Vector6;
use serde_json::{json, Value};

use crate::atomic_file::{check_output, AtomicFile};
use crate::core::dynamics::PlannedMotion;
use crate::core::executable::sim_winch_limits;
use crate::core::kinematics::check_inside_frame;
use crate::core::sim::{
    simulate, stable_step, Controller, Damping, Gains, Hold, IntegratorKind, Plan, RunOptions,
    SimModel, SimOptions, SimResult, SimStatus, WinchLimits, DEFAULT_DAMPING_RATIO, DEFAULT_DT,
};
use crate::core::{Robot, TensionMethod, Wrench};

use super::args::{parse_in, parse_list, PoseArg};
use super::output::{fixed_list, num, nums, object, print_json, print_table};
use super::task_args::{planned_robot, settings, task_robot, Overrides, PlanArgs};
use super::trajectory::{compute_named, TrajectoryArgs};
use super::{CliError, CliResult};

/// Arguments of `cdpr simulate`.
#[derive(Debug, Clone, Default, Args)]
pub struct SimulateArgs {
    /// A built-in robot (seed8, seed6, ipanema2, cogiro) or a robot file (default: the task's,
    /// else seed8).
    #[arg(long, value_name = "NAME|FILE")]
    pub robot: Option<String>,
    /// Hold the platform at --position/--rpy (unstretched lengths from the statics).
    #[arg(long)]
    pub hold: bool,
    #[command(flatten)]
    pub pose: PoseArg,
    #[command(flatten)]
    pub plan: PlanArgs,
    /// Quintic: duration of every segment of the plan, s (`cdpr trajectory --duration`; default 2).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub segment_duration: Option<String>,
    /// lengths (default: open-loop winch lengths), tensions (force control) or computed-torque.
    #[arg(long, value_name = "CONTROLLER")]
    pub controller: Option<String>,
    /// Computed-torque proportional gain, 1/s²: one value or six (x, y, z, rx, ry, rz).
    #[arg(long, value_name = "KP", allow_hyphen_values = true)]
    pub kp: Option<String>,
    /// Computed-torque derivative gain, 1/s: one value or six.
    #[arg(long, value_name = "KD", allow_hyphen_values = true)]
    pub kd: Option<String>,
    /// Axial stiffness EA of every cable, N (default: the robot file's).
    #[arg(long, value_name = "EA_N", allow_hyphen_values = true)]
    pub stiffness: Option<String>,
    /// Cable damping ratio ζ (default 0.1): c = 2 ζ √(k m / N).
    #[arg(long, value_name = "Z", allow_hyphen_values = true)]
    pub damping_ratio: Option<String>,
    /// Integration step, s (default 0.0005).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub dt: Option<String>,
    /// rk4 (default) or semi-implicit.
    #[arg(long, value_name = "INTEGRATOR")]
    pub integrator: Option<String>,
    /// Control period, s (default: the integration step; 0.001 for computed-torque).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub control_dt: Option<String>,
    /// Simulated time, s (default: the plan's duration; 2 for --hold).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub duration: Option<String>,
    /// The payload the plan and the length commands assume, kg (default: the task's, else the
    /// robot file's).
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    pub payload: Option<String>,
    /// The payload the simulated body really carries, kg (default: --payload).
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    pub actual_payload: Option<String>,
    /// Winch speed limit, m/s of unstretched length (default: none).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub winch_speed_max: Option<String>,
    /// Winch acceleration limit, m/s² (default: none).
    #[arg(long, value_name = "M/S2", allow_hyphen_values = true)]
    pub winch_accel_max: Option<String>,
    /// Tension method of the inverse dynamics (default: the task's, else exact-qp).
    #[arg(long, value_name = "METHOD")]
    pub method: Option<String>,
    /// Least tension for every cable, N (overrides the model and the task).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub tension_min: Option<String>,
    /// Greatest tension for every cable, N, or inf (overrides the model and the task).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub tension_max: Option<String>,
    /// Time between samples, s (default 0.01).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub sample_dt: Option<String>,
    /// Write the samples to FILE.csv or FILE.json (written atomically).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print JSON instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// A number within `[lo, hi]` from a flag, or `default` when the flag is absent.
fn number(what: &str, text: Option<&str>, default: f64, lo: f64, hi: f64) -> Result<f64, CliError> {
    text.map_or(Ok(default), |t| parse_in(what, t, lo, hi))
}

/// One gain for every axis or six.
fn gains(what: &str, text: Option<&str>, default: Vector6<f64>) -> Result<Vector6<f64>, CliError> {
    let Some(text) = text else {
        return Ok(default);
    };
    let v = parse_list(what, text, None)?;
    let g = match v.len() {
        1 => Vector6::repeat(v[0]),
        6 => Vector6::from_column_slice(&v),
        n => {
            return Err(CliError::input(format!(
                "{what} needs 1 or 6 comma-separated gains, got {n}"
            )))
        }
    };
    if g.iter().any(|&x| !(0.0..=1e6).contains(&x)) {
        return Err(CliError::input(format!(
            "{what}: gains must lie in 0..1e6, got {text}"
        )));
    }
    Ok(g)
}

fn controller(a: &SimulateArgs) -> Result<Controller, CliError> {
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
            return Err(CliError::input(format!(
            "--controller: unknown controller '{other}'; use lengths, tensions or computed-torque"
        )))
        }
    };
    if ct && !matches!(c, Controller::ComputedTorque(_)) {
        return Err(CliError::input(
            "--kp and --kd are gains of --controller computed-torque",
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
    /// What simulating the plan showed while planning it (`--verify-simulation`).
    check: Option<crate::core::executable::SimulationCheck>,
}

/// Every cable's axial stiffness set to `--stiffness` (when given).
fn set_stiffness(robot: &mut Robot, ea: Option<f64>) {
    if let Some(ea) = ea {
        for c in &mut robot.cables {
            c.properties.axial_stiffness = ea;
        }
    }
}

/// The plan (a trajectory planned as `cdpr trajectory` plans it, or a held pose) and the robots.
fn setup(a: &SimulateArgs, given: Option<Robot>) -> Result<Setup, CliError> {
    let pose_flag = [
        ("--position", a.pose.position.is_some()),
        ("--rpy", a.pose.rpy.is_some()),
        ("--quat", a.pose.quat.is_some()),
    ]
    .into_iter()
    .find_map(|(f, given)| given.then_some(f));
    match (a.hold, a.plan.has_path()) {
        (false, false) => {
            return Err(CliError::input(
                "say what to follow: --task FILE.toml, --via X,Y,Z[,R,P,Y] (two or more), or --hold (hold --position/--rpy)",
            ))
        }
        (true, _) => {
            if let Some(flag) = a
                .plan
                .first_path_flag()
                .or(a.segment_duration.as_ref().map(|_| "--segment-duration"))
            {
                return Err(CliError::input(format!(
                    "--hold holds one pose: {flag} is for a trajectory (--task or --via)"
                )));
            }
        }
        (false, true) => {
            if let Some(flag) = pose_flag {
                return Err(CliError::input(format!(
                    "{flag} is the pose of --hold; a trajectory starts at its first via"
                )));
            }
        }
    }
    let ea = a
        .stiffness
        .as_deref()
        .map(|t| number("--stiffness", Some(t), 0.0, 1.0, 1e12))
        .transpose()?;
    let payload = a
        .payload
        .as_deref()
        .map(|t| number("--payload", Some(t), 0.0, 0.0, 1e6))
        .transpose()?;
    let winch;
    let mut check = None;
    let (mut base, mut planned, method, motion, profile): (_, _, _, Box<dyn PlannedMotion>, _) =
        if a.hold {
            let (mut task, _) = settings(
                &PlanArgs::default(),
                &Overrides {
                    robot: a.robot.as_deref(),
                    method: a.method.as_deref(),
                    ..Overrides::default()
                },
            )?;
            task.payload = payload;
            let base = task_robot(
                &task,
                None,
                given,
                a.tension_min.as_deref(),
                a.tension_max.as_deref(),
            )?;
            let planned = planned_robot(&base, &task)?;
            winch = sim_winch_limits(&task.winch_limits());
            let method: TensionMethod = task.method.as_deref().unwrap_or("exact-qp").parse()?;
            let pose = a.pose.pose(&planned)?;
            check_inside_frame(&planned, &pose)?;
            let hold = Hold {
                pose,
                duration: number("--duration", a.duration.as_deref(), 2.0, 1e-6, 3600.0)?,
            };
            (base, planned, method, Box::new(hold), "hold")
        } else {
            let plan_args = TrajectoryArgs {
                robot: a.robot.clone(),
                plan: a.plan.clone(),
                duration: a.segment_duration.clone(),
                payload: payload.map(|p| p.to_string()),
                method: a.method.clone(),
                tension_min: a.tension_min.clone(),
                tension_max: a.tension_max.clone(),
                stiffness: a
                    .plan
                    .verify_simulation
                    .then(|| a.stiffness.clone())
                    .flatten(),
                damping_ratio: a
                    .plan
                    .verify_simulation
                    .then(|| a.damping_ratio.clone())
                    .flatten(),
                ..TrajectoryArgs::default()
            };
            let run = compute_named(&plan_args, given, "--segment-duration")?;
            winch = sim_winch_limits(&run.opts.winch);
            check = run.check.clone();
            if let Some(c) = check.as_ref().filter(|c| !c.passed) {
                return Err(CliError::input(format!(
                    "the plan did not pass its simulation check after {} rounds, so it was not simulated: {} (`cdpr trajectory` with the same flags shows it)",
                    c.rounds,
                    c.failure.as_deref().unwrap_or("")
                )));
            }
            if let Some(why) = run.infeasible() {
                return Err(CliError::input(format!(
                    "the plan cannot be followed, so it was not simulated: {why} (`cdpr trajectory` with the same flags shows the plan)"
                )));
            }
            let Some(traj) = run.trajectory() else {
                return Err(CliError::internal("a feasible plan without a trajectory"));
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
    let actual = number(
        "--actual-payload",
        a.actual_payload.as_deref(),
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

/// A finished simulation: what `cdpr simulate` prints and writes.
pub struct SimRun {
    report: ReportData,
    result: SimResult,
}

impl SimRun {
    /// The run's result (status, samples, errors).
    pub fn result(&self) -> &SimResult {
        &self.result
    }
}

/// Runs the simulation the flags describe (for `robot` when given, else the robot the flags or
/// the task name). Bad input, and a plan that cannot be followed, are errors; a run that diverges
/// is not (see [`SimRun::result`]).
pub fn compute(a: &SimulateArgs, robot: Option<Robot>) -> Result<SimRun, CliError> {
    let controller = controller(a)?;
    let integrator: IntegratorKind = a.integrator.as_deref().unwrap_or("rk4").parse()?;
    let dt = number("--dt", a.dt.as_deref(), DEFAULT_DT, 1e-6, 0.01)?;
    let zeta = number(
        "--damping-ratio",
        a.damping_ratio.as_deref(),
        DEFAULT_DAMPING_RATIO,
        0.0,
        10.0,
    )?;
    if a.plan.verify_simulation && controller == Controller::Tensions {
        return Err(CliError::input(
            "--verify-simulation checks a plan on length-controlled winches; with --controller tensions it would verify nothing (use lengths or computed-torque)",
        ));
    }
    let setup = setup(a, robot)?;
    // The task's winch limits unless a flag says otherwise.
    let limit = |what, text: Option<&str>, default| number(what, text, default, 1e-9, 1e9);
    let winch = WinchLimits {
        max_speed: limit(
            "--winch-speed-max",
            a.winch_speed_max.as_deref(),
            setup.winch.max_speed,
        )?,
        max_accel: limit(
            "--winch-accel-max",
            a.winch_accel_max.as_deref(),
            setup.winch.max_accel,
        )?,
    };
    let duration = number(
        "--duration",
        a.duration.as_deref(),
        setup.plan_duration,
        1e-6,
        3600.0,
    )?;
    let sample_dt = number("--sample-dt", a.sample_dt.as_deref(), 0.01, dt, 3600.0)?;
    let default_control = match controller {
        Controller::ComputedTorque(_) => 1e-3_f64.max(dt),
        _ => dt,
    };
    let control_dt = number(
        "--control-dt",
        a.control_dt.as_deref(),
        default_control,
        dt,
        1.0,
    )?;
    if duration / dt > 1e8 {
        return Err(CliError::input(format!(
            "--duration {duration} s at --dt {dt} s is more than 1e8 steps"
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
        return Err(CliError::input(format!(
            "the pose cannot be held: no tensions within the limits balance the planned {} kg at ({}) m",
            setup.planned.payload_mass,
            fixed_list(p.as_slice(), 3)
        )));
    }
    let stable = stable_step(&model, &mut plan, 50)?;
    if dt > stable.dt_max {
        return Err(CliError::input(format!(
            "--dt {dt} s is too large for the stiffest cable (highest natural frequency {:.1} rad/s at t = {:.3} s): rk4 is stable up to dt = {:.3e} s; use a smaller --dt or --integrator semi-implicit",
            stable.omega_max, stable.at, stable.dt_max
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
        report: ReportData {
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

/// Runs `cdpr simulate`.
pub fn run(a: &SimulateArgs) -> CliResult {
    let out = a
        .out
        .as_deref()
        .map(|p| check_output("--out", p, &["csv", "json"]).map_err(CliError::input))
        .transpose()?;
    let run = compute(a, None)?;
    if let Some(path) = &out {
        write_out(path, &run)?;
    }
    if a.json {
        print_json(&simulate_json(&run));
    } else {
        run.print(a.out.as_deref());
    }
    match &run.result.status {
        SimStatus::Completed => Ok(()),
        SimStatus::Diverged { t, reason } => Err(CliError::input(format!(
            "the simulation diverged at t = {t:.4} s: {reason} (the output keeps what was computed up to there)"
        ))),
    }
}

/// The settings a run reports besides its result.
struct ReportData {
    robot: String,
    controller: &'static str,
    integrator: IntegratorKind,
    profile: &'static str,
    plan_duration: f64,
    dt: f64,
    duration: f64,
    stable_dt: f64,
    omega_max: f64,
    planned_payload: f64,
    actual_payload: f64,
    winch: WinchLimits,
    check: Option<crate::core::executable::SimulationCheck>,
}

/// The `simulate --json` document (keys in README); the Python package's `Robot.simulate` returns
/// it with the samples as arrays.
pub fn simulate_json(run: &SimRun) -> Value {
    let (d, r) = (&run.report, &run.result);
    let (status_detail, diverged_at) = match &r.status {
        SimStatus::Completed => (Value::Null, Value::Null),
        SimStatus::Diverged { t, reason } => (json!(reason), num(*t)),
    };
    let samples: Vec<Value> = r
        .samples
        .iter()
        .map(|s| {
            let pose = s.state.pose();
            object([
                ("t", num(s.t)),
                ("position", nums(pose.position.as_slice())),
                ("quaternion", nums(&pose.quaternion_wxyz())),
                ("velocity", nums(s.state.velocity.as_slice())),
                (
                    "angular_velocity",
                    nums(s.state.angular_velocity.as_slice()),
                ),
                ("planned_position", nums(s.planned_position.as_slice())),
                ("planned_quaternion", nums(&s.planned_quaternion)),
                ("lengths", nums(&s.lengths)),
                ("unstretched_lengths", nums(&s.unstretched_lengths)),
                ("tensions", nums(&s.tensions)),
                ("planned_tensions", nums(&s.planned_tensions)),
            ])
        })
        .collect();
    // `object` moves the samples in (`json!` would copy every one of them).
    object([
        ("robot", json!(d.robot)),
        ("controller", json!(d.controller)),
        ("integrator", json!(d.integrator.name())),
        ("profile", json!(d.profile)),
        ("plan_duration", num(d.plan_duration)),
        ("dt", num(d.dt)),
        ("stable_dt", num(d.stable_dt)),
        ("omega_max", num(d.omega_max)),
        ("duration", num(d.duration)),
        ("payload", num(d.planned_payload)),
        ("actual_payload", num(d.actual_payload)),
        ("status", json!(r.status.kind())),
        ("status_detail", status_detail),
        ("diverged_at", diverged_at),
        ("end_time", num(r.end_time)),
        ("steps", json!(r.steps)),
        ("max_position_error", num(r.max_position_error)),
        (
            "max_orientation_error",
            num(r.max_orientation_error.to_degrees()),
        ),
        ("final_position_error", num(r.final_position_error)),
        (
            "final_orientation_error",
            num(r.final_orientation_error.to_degrees()),
        ),
        (
            "plan_infeasible_at",
            r.plan_infeasible_at.map_or(Value::Null, num),
        ),
        (
            "slack_events",
            Value::Array(
                r.slack_events
                    .iter()
                    .map(|e| object([("t", num(e.t)), ("cable", json!(e.cable))]))
                    .collect(),
            ),
        ),
        ("peak_tensions", nums(&r.peak_tensions)),
        ("least_tensions", nums(&r.least_tensions)),
        (
            "winch_limits",
            object([
                ("max_speed", num(d.winch.max_speed)),
                ("max_accel", num(d.winch.max_accel)),
            ]),
        ),
        (
            "winch_commands",
            object([
                ("max_speed", num(r.commands.max_speed)),
                ("max_accel", num(r.commands.max_accel)),
                ("max_jerk", num(r.commands.max_jerk)),
            ]),
        ),
        (
            "simulation_check",
            d.check
                .as_ref()
                .map_or(Value::Null, super::trajectory::check_json),
        ),
        ("samples", Value::Array(samples)),
    ])
}

impl SimRun {
    fn print(&self, out: Option<&Path>) {
        let (d, r) = (&self.report, &self.result);
        let stable = if d.stable_dt.is_finite() {
            format!("stable up to {:.3} ms", d.stable_dt * 1e3)
        } else {
            "no stability limit".into()
        };
        crate::outln!(
            "robot {}  controller {}  integrator {}  dt {:.3} ms ({stable}; highest frequency {:.1} rad/s)",
            d.robot,
            d.controller,
            d.integrator.name(),
            d.dt * 1e3,
            d.omega_max
        );
        if d.profile == "hold" {
            crate::outln!("plan: hold one pose");
        } else {
            crate::outln!(
                "plan: {} trajectory of {:.4} s, planned as `cdpr trajectory` plans it",
                d.profile,
                d.plan_duration
            );
        }
        if let Some(c) = &d.check {
            crate::outln!("{}", super::trajectory::check_line(c));
        }
        let limit = |v: f64, unit: &str| {
            if v.is_finite() {
                format!("{v} {unit}")
            } else {
                "none".into()
            }
        };
        crate::outln!(
            "winches: limits {} and {}; commands up to {:.3} m/s, {:.3} m/s²",
            limit(d.winch.max_speed, "m/s"),
            limit(d.winch.max_accel, "m/s²"),
            r.commands.max_speed,
            r.commands.max_accel
        );
        crate::outln!(
            "payload {} kg planned, {} kg carried; {} steps, {:.4} of {:.4} s simulated",
            d.planned_payload,
            d.actual_payload,
            r.steps,
            r.end_time,
            d.duration
        );
        match &r.status {
            SimStatus::Completed => crate::outln!("status completed"),
            SimStatus::Diverged { t, reason } => {
                crate::outln!("status diverged at t = {t:.4} s: {reason}");
            }
        }
        crate::outln!(
            "position error max {:.3e} m, final {:.3e} m; orientation error max {:.3e} deg, final {:.3e} deg",
            r.max_position_error,
            r.final_position_error,
            r.max_orientation_error.to_degrees(),
            r.final_orientation_error.to_degrees()
        );
        if let Some(t) = r.plan_infeasible_at {
            crate::outln!("the plan's tensions are infeasible from t = {t:.3} s");
        }
        if r.slack_events.is_empty() {
            crate::outln!("slack events: none");
        } else {
            let list: Vec<String> = r
                .slack_events
                .iter()
                .take(10)
                .map(|e| format!("cable {} at {:.4} s", e.cable, e.t))
                .collect();
            let more = if r.slack_events.len() > 10 {
                ", ..."
            } else {
                ""
            };
            crate::outln!(
                "slack events: {} ({}{more})",
                r.slack_events.len(),
                list.join(", ")
            );
        }
        if let Some(last) = r.samples.last() {
            crate::outln!("at t = {:.3} s:", last.t);
            let rows: Vec<Vec<String>> = (0..last.tensions.len())
                .map(|i| {
                    vec![
                        (i + 1).to_string(),
                        format!("{:.6}", last.lengths[i]),
                        format!("{:.6}", last.unstretched_lengths[i]),
                        format!("{:.3}", last.tensions[i]),
                        format!("{:.3}", last.planned_tensions[i]),
                        format!("{:.3}", r.peak_tensions[i]),
                    ]
                })
                .collect();
            print_table(
                &[
                    "cable",
                    "length m",
                    "unstretched m",
                    "tension N",
                    "planned N",
                    "peak N",
                ],
                &rows,
            );
        }
        if let Some(path) = out {
            crate::outln!("wrote {} samples to {}", r.samples.len(), path.display());
        }
    }
}

/// The samples as CSV: one row per sample, a header.
fn csv(result: &SimResult) -> String {
    let n = result.peak_tensions.len();
    let mut head: Vec<String> = [
        "t",
        "x",
        "y",
        "z",
        "qw",
        "qx",
        "qy",
        "qz",
        "vx",
        "vy",
        "vz",
        "wx",
        "wy",
        "wz",
        "planned_x",
        "planned_y",
        "planned_z",
        "planned_qw",
        "planned_qx",
        "planned_qy",
        "planned_qz",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for prefix in ["length", "unstretched_length", "tension", "planned_tension"] {
        head.extend((1..=n).map(|i| format!("{prefix}_{i}")));
    }
    let mut text = head.join(",") + "\n";
    for s in &result.samples {
        let pose = s.state.pose();
        let mut row = vec![s.t];
        row.extend(pose.position.iter());
        row.extend(pose.quaternion_wxyz());
        row.extend(s.state.velocity.iter());
        row.extend(s.state.angular_velocity.iter());
        row.extend(s.planned_position.iter());
        row.extend(s.planned_quaternion);
        for v in [
            &s.lengths,
            &s.unstretched_lengths,
            &s.tensions,
            &s.planned_tensions,
        ] {
            row.extend(v.iter());
        }
        text += &row
            .iter()
            .map(|v| format!("{v}"))
            .collect::<Vec<_>>()
            .join(",");
        text.push('\n');
    }
    text
}

/// Writes the samples (CSV) or the whole document (JSON) to `path` (checked up front), atomically.
fn write_out(path: &Path, run: &SimRun) -> CliResult {
    let (atomic, mut w) = AtomicFile::create(path).map_err(CliError::input)?;
    let io =
        |e: std::io::Error| CliError::internal(format!("cannot write '{}': {e}", path.display()));
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        serde_json::to_writer_pretty(&mut w, &simulate_json(run)).map_err(|e| io(e.into()))?;
        writeln!(w).map_err(io)?;
    } else {
        w.write_all(csv(&run.result).as_bytes()).map_err(io)?;
    }
    atomic.commit(w).map_err(CliError::internal)
}
