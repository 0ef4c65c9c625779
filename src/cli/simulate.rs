//! `cdpr simulate`: forward dynamics of the platform on elastic cables under a controller
//! (`core::sim`), following a held pose; a summary table or JSON, and the samples as CSV or JSON.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use nalgebra::Vector6;
use serde_json::{json, Value};

use crate::core::dynamics::PlannedMotion;
use crate::core::kinematics::check_inside_frame;
use crate::core::sim::{
    simulate, stable_step, Controller, Damping, Gains, Hold, IntegratorKind, Plan, RunOptions,
    SimModel, SimOptions, SimResult, SimStatus, WinchLimits, DEFAULT_DAMPING_RATIO, DEFAULT_DT,
};
use crate::core::{Robot, TensionMethod, Wrench};

use super::args::{apply_limits, parse_list, PoseArg, RobotArg};
use super::output::{fixed_list, num, nums, print_json, print_table};
use super::{CliError, CliResult};

/// Arguments of `cdpr simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    robot: RobotArg,
    /// Hold the platform at --position/--rpy (unstretched lengths from the statics).
    #[arg(long)]
    hold: bool,
    #[command(flatten)]
    pose: PoseArg,
    /// lengths (default: open-loop winch lengths), tensions (force control) or computed-torque.
    #[arg(long, default_value = "lengths", value_name = "CONTROLLER")]
    controller: String,
    /// Computed-torque proportional gain, 1/s²: one value or six (x, y, z, rx, ry, rz).
    #[arg(long, value_name = "KP", allow_hyphen_values = true)]
    kp: Option<String>,
    /// Computed-torque derivative gain, 1/s: one value or six.
    #[arg(long, value_name = "KD", allow_hyphen_values = true)]
    kd: Option<String>,
    /// Axial stiffness EA of every cable, N (default: the robot file's).
    #[arg(long, value_name = "EA_N", allow_hyphen_values = true)]
    stiffness: Option<String>,
    /// Cable damping ratio ζ (default 0.1): c = 2 ζ √(k m / N).
    #[arg(long, value_name = "Z", allow_hyphen_values = true)]
    damping_ratio: Option<String>,
    /// Integration step, s (default 0.0005).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    dt: Option<String>,
    /// rk4 (default) or semi-implicit.
    #[arg(long, default_value = "rk4", value_name = "INTEGRATOR")]
    integrator: String,
    /// Control period, s (default: the integration step; 0.001 for computed-torque).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    control_dt: Option<String>,
    /// Simulated time, s (default 2 for --hold).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    duration: Option<String>,
    /// The payload the plan and the length commands assume, kg (default: the robot file's).
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    payload: Option<String>,
    /// The payload the simulated body really carries, kg (default: --payload).
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    actual_payload: Option<String>,
    /// Winch speed limit, m/s of unstretched length (default: none).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    winch_speed_max: Option<String>,
    /// Winch acceleration limit, m/s² (default: none).
    #[arg(long, value_name = "M/S2", allow_hyphen_values = true)]
    winch_accel_max: Option<String>,
    /// Tension method of the inverse dynamics (default exact-qp).
    #[arg(long, default_value = "exact-qp", value_name = "METHOD")]
    method: String,
    /// Least tension for every cable, N (overrides the model).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    tension_min: Option<String>,
    /// Greatest tension for every cable, N, or inf (overrides the model).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    tension_max: Option<String>,
    /// Time between samples, s (default 0.01).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    sample_dt: Option<String>,
    /// Write the samples to FILE.csv or FILE.json (written atomically).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Print JSON instead of a summary.
    #[arg(long)]
    json: bool,
}

/// A number within `[lo, hi]` from a flag, or `default` when the flag is absent.
fn number(what: &str, text: Option<&str>, default: f64, lo: f64, hi: f64) -> Result<f64, CliError> {
    let Some(text) = text else {
        return Ok(default);
    };
    let v = parse_list(what, text, Some(1))?[0];
    if !(lo..=hi).contains(&v) {
        return Err(CliError::input(format!(
            "{what}: {v} is outside {lo:e}..{hi:e}"
        )));
    }
    Ok(v)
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
    let c = match a.controller.as_str() {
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

/// The robots of the plan and of the simulated body (payloads, EA, limits).
fn robots(a: &SimulateArgs) -> Result<(Robot, Robot), CliError> {
    let mut robot = a.robot.load()?;
    apply_limits(
        &mut robot,
        a.tension_min.as_deref(),
        a.tension_max.as_deref(),
    )?;
    if let Some(text) = a.stiffness.as_deref() {
        let ea = number("--stiffness", Some(text), 0.0, 1.0, 1e12)?;
        for c in &mut robot.cables {
            c.properties.axial_stiffness = ea;
        }
    }
    let payload = number(
        "--payload",
        a.payload.as_deref(),
        robot.payload_mass,
        0.0,
        1e6,
    )?;
    let actual = number(
        "--actual-payload",
        a.actual_payload.as_deref(),
        payload,
        0.0,
        1e6,
    )?;
    Ok((
        robot.with_payload_mass(payload)?,
        robot.with_payload_mass(actual)?,
    ))
}

/// Runs `cdpr simulate`.
pub fn run(a: &SimulateArgs) -> CliResult {
    if !a.hold {
        return Err(CliError::input(
            "say what to follow: --hold (hold --position/--rpy)",
        ));
    }
    let controller = controller(a)?;
    let (planned, actual) = robots(a)?;
    let method: TensionMethod = a.method.parse()?;
    let integrator: IntegratorKind = a.integrator.parse()?;
    let dt = number("--dt", a.dt.as_deref(), DEFAULT_DT, 1e-6, 0.01)?;
    let zeta = number(
        "--damping-ratio",
        a.damping_ratio.as_deref(),
        DEFAULT_DAMPING_RATIO,
        0.0,
        10.0,
    )?;
    let limit = |what, text: Option<&str>| number(what, text, f64::INFINITY, 1e-9, 1e9);
    let winch = WinchLimits {
        max_speed: limit("--winch-speed-max", a.winch_speed_max.as_deref())?,
        max_accel: limit("--winch-accel-max", a.winch_accel_max.as_deref())?,
    };
    let pose = a.pose.pose(&planned)?;
    check_inside_frame(&planned, &pose)?;
    let duration = number("--duration", a.duration.as_deref(), 2.0, 1e-6, 3600.0)?;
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
    let hold = Hold { pose, duration };
    let model = SimModel::new(
        &actual,
        SimOptions {
            dt,
            integrator,
            damping: Damping::Ratio(zeta),
            winch,
            applied: Wrench::zero(),
        },
    )?;
    let mut plan = Plan::new(&hold, &planned, Wrench::zero(), method);
    if !plan.at(0.0)?.feasible {
        return Err(CliError::input(format!(
            "the pose cannot be held: no tensions within the limits balance the planned {} kg at ({}) m",
            planned.payload_mass,
            fixed_list(pose.position.as_slice(), 3)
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
    let report = Report {
        robot: &actual.name,
        controller: &controller,
        integrator,
        dt,
        duration: hold.duration(),
        stable_dt: stable.dt_max,
        omega_max: stable.omega_max,
        planned_payload: planned.payload_mass,
        actual_payload: actual.payload_mass,
        result: &result,
    };
    let doc = report.json();
    if let Some(path) = &a.out {
        write_out(path, &doc, &result)?;
    }
    if a.json {
        print_json(&doc);
    } else {
        report.print(a.out.as_deref());
    }
    match &result.status {
        SimStatus::Completed => Ok(()),
        SimStatus::Diverged { t, reason } => Err(CliError::input(format!(
            "the simulation diverged at t = {t:.4} s: {reason} (the output keeps what was computed up to there)"
        ))),
    }
}

struct Report<'a> {
    robot: &'a str,
    controller: &'a Controller,
    integrator: IntegratorKind,
    dt: f64,
    duration: f64,
    stable_dt: f64,
    omega_max: f64,
    planned_payload: f64,
    actual_payload: f64,
    result: &'a SimResult,
}

impl Report<'_> {
    fn json(&self) -> Value {
        let r = self.result;
        let (status_detail, diverged_at) = match &r.status {
            SimStatus::Completed => (Value::Null, Value::Null),
            SimStatus::Diverged { t, reason } => (json!(reason), num(*t)),
        };
        let samples: Vec<Value> = r
            .samples
            .iter()
            .map(|s| {
                let pose = s.state.pose();
                json!({
                    "t": num(s.t),
                    "position": nums(pose.position.as_slice()),
                    "quaternion": nums(&pose.quaternion_wxyz()),
                    "velocity": nums(s.state.velocity.as_slice()),
                    "angular_velocity": nums(s.state.angular_velocity.as_slice()),
                    "planned_position": nums(s.planned_position.as_slice()),
                    "planned_quaternion": nums(&s.planned_quaternion),
                    "lengths": nums(&s.lengths),
                    "unstretched_lengths": nums(&s.unstretched_lengths),
                    "tensions": nums(&s.tensions),
                    "planned_tensions": nums(&s.planned_tensions),
                })
            })
            .collect();
        json!({
            "robot": self.robot,
            "controller": self.controller.name(),
            "integrator": self.integrator.name(),
            "dt": num(self.dt),
            "stable_dt": num(self.stable_dt),
            "omega_max": num(self.omega_max),
            "duration": num(self.duration),
            "payload": num(self.planned_payload),
            "actual_payload": num(self.actual_payload),
            "status": r.status.kind(),
            "status_detail": status_detail,
            "diverged_at": diverged_at,
            "end_time": num(r.end_time),
            "steps": r.steps,
            "max_position_error": num(r.max_position_error),
            "max_orientation_error": num(r.max_orientation_error.to_degrees()),
            "final_position_error": num(r.final_position_error),
            "final_orientation_error": num(r.final_orientation_error.to_degrees()),
            "plan_infeasible_at": r.plan_infeasible_at.map_or(Value::Null, num),
            "slack_events": r.slack_events.iter().map(|e| json!({"t": num(e.t), "cable": e.cable})).collect::<Vec<_>>(),
            "peak_tensions": nums(&r.peak_tensions),
            "samples": samples,
        })
    }

    fn print(&self, out: Option<&Path>) {
        let r = self.result;
        let stable = if self.stable_dt.is_finite() {
            format!("stable up to {:.3} ms", self.stable_dt * 1e3)
        } else {
            "no stability limit".into()
        };
        crate::outln!(
            "robot {}  controller {}  integrator {}  dt {:.3} ms ({stable}; highest frequency {:.1} rad/s)",
            self.robot,
            self.controller.name(),
            self.integrator.name(),
            self.dt * 1e3,
            self.omega_max
        );
        crate::outln!(
            "payload {} kg planned, {} kg carried; {} steps, {:.3} of {:.3} s simulated",
            self.planned_payload,
            self.actual_payload,
            r.steps,
            r.end_time,
            self.duration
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

/// Writes the samples (CSV) or the whole document (JSON) to `path`: a temporary file beside it,
/// renamed over it when complete.
fn write_out(path: &Path, doc: &Value, result: &SimResult) -> CliResult {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let text = match ext.as_deref() {
        Some("csv") => csv(result),
        Some("json") => serde_json::to_string_pretty(doc)
            .map_err(|e| CliError::internal(format!("JSON: {e}")))?,
        _ => {
            return Err(CliError::input(format!(
                "--out {}: the file name must end in .csv or .json",
                path.display()
            )))
        }
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let fail = |e: std::io::Error| CliError::input(format!("--out {}: {e}", path.display()));
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(fail)?;
    tmp.write_all(text.as_bytes()).map_err(fail)?;
    tmp.persist(path).map_err(|e| fail(e.error))?;
    Ok(())
}
