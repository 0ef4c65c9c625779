//! `cdpr simulate`: forward dynamics of the platform on elastic cables under a controller
//! (`core::sim`), following a planned trajectory (`--task`, `--via`: planned by the same code as
//! `cdpr trajectory`, `trajectory::compute`) or a held pose (`--hold`); a summary table or JSON,
//! and the samples as CSV or JSON.
//!
//! A plan that cannot be followed (no timing, or a sample outside the tension or winch limits) is
//! reported and not simulated. [`SimulateArgs::request`] reads the flags into the core's request;
//! the run is the core's ([`crate::core::request::simulate::compute`]) and the `--json` document
//! its [`SimulateReport`], what the Python package's `Robot.simulate` returns too.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;

use crate::atomic_file::{check_output, AtomicFile};
use crate::core::report::SimulateReport;
use crate::core::request::simulate::{compute, SimRun, SimulateRequest};
use crate::core::sim::{SimResult, SimStatus};

use super::args::{parse_array, parse_list, PoseArg};
use super::output::{print_streamed, print_table, to_json, write_streamed};
use super::task_args::{limit, one, PlanArgs};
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
    /// An obstacles file the plan must clear (with the task's); repeat to add more.
    #[arg(long = "obstacles", value_name = "FILE.toml")]
    pub obstacles: Vec<PathBuf>,
    /// Least distance kept from every obstacle, m.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub clearance: Option<String>,
    /// Write the samples to FILE.csv or FILE.json (written atomically).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print JSON instead of a summary.
    #[arg(long)]
    pub json: bool,
}

impl SimulateArgs {
    /// The flags as the core's request (numbers parsed; ranges checked by the core).
    pub fn request(&self) -> Result<SimulateRequest, CliError> {
        let gains = |what: &str, t: &Option<String>| {
            t.as_deref().map(|t| parse_list(what, t, None)).transpose()
        };
        Ok(SimulateRequest {
            robot: self.robot.clone(),
            hold: self.hold,
            position: self
                .pose
                .position
                .as_deref()
                .map(|t| parse_array::<3>("--position", t))
                .transpose()?,
            rpy_deg: self
                .pose
                .rpy
                .as_deref()
                .map(|t| parse_array::<3>("--rpy", t))
                .transpose()?,
            quaternion: self
                .pose
                .quat
                .as_deref()
                .map(|t| parse_array::<4>("--quat", t))
                .transpose()?,
            plan: self.plan.settings()?,
            segment_duration: one("--segment-duration", &self.segment_duration)?,
            controller: self.controller.clone(),
            kp: gains("--kp", &self.kp)?,
            kd: gains("--kd", &self.kd)?,
            stiffness: one("--stiffness", &self.stiffness)?,
            damping_ratio: one("--damping-ratio", &self.damping_ratio)?,
            dt: one("--dt", &self.dt)?,
            integrator: self.integrator.clone(),
            control_dt: one("--control-dt", &self.control_dt)?,
            duration: one("--duration", &self.duration)?,
            payload: one("--payload", &self.payload)?,
            actual_payload: one("--actual-payload", &self.actual_payload)?,
            winch_speed_max: one("--winch-speed-max", &self.winch_speed_max)?,
            winch_accel_max: one("--winch-accel-max", &self.winch_accel_max)?,
            method: self.method.clone(),
            tension_min: limit("--tension-min", &self.tension_min, false)?,
            tension_max: limit("--tension-max", &self.tension_max, true)?,
            sample_dt: one("--sample-dt", &self.sample_dt)?,
            obstacles: self.obstacles.clone(),
            clearance: one("--clearance", &self.clearance)?,
        })
    }
}

/// Runs `cdpr simulate`.
pub fn run(a: &SimulateArgs) -> CliResult {
    let out = a
        .out
        .as_deref()
        .map(|p| check_output("--out", p, &["csv", "json"]).map_err(CliError::input))
        .transpose()?;
    let run = compute(&a.request()?, None)?;
    if let Some(path) = &out {
        write_out(path, &run)?;
    }
    if a.json {
        print_streamed(
            &to_json(&SimulateReport::head(&run)),
            SimulateReport::sample_count(&run),
            |k| SimulateReport::sample(&run, k).map(|s| to_json(&s)),
        );
    } else {
        print_text(&run, a.out.as_deref());
    }
    match &run.result.status {
        SimStatus::Completed => Ok(()),
        SimStatus::Diverged { t, reason } => Err(CliError::input(format!(
            "the simulation diverged at t = {t:.4} s: {reason} (the output keeps what was computed up to there)"
        ))),
    }
}

/// The summary of a run, in words and a table.
fn print_text(run: &SimRun, out: Option<&Path>) {
    {
        let (d, r) = (&run.settings, &run.result);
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
            crate::outln!("{}", c.line());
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
        write_streamed(
            &mut w,
            &to_json(&SimulateReport::head(run)),
            SimulateReport::sample_count(run),
            |k| SimulateReport::sample(run, k).map(|s| to_json(&s)),
        )
        .map_err(io)?;
    } else {
        w.write_all(csv(&run.result).as_bytes()).map_err(io)?;
    }
    atomic.commit(w).map_err(CliError::internal)
}
