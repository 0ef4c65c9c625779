//! `cdpr trajectory`: time a path of via poses (flags or a task file), sample it every `dt`,
//! and report the tensions, cable lengths, speeds and accelerations along the way.
//!
//! The flags (shared with `cdpr simulate`: `task_args.rs`) override the task file's settings.
//! [`compute`] plans and samples; [`trajectory_json`] is the `--json` document, also what the
//! Python package returns. A path the limits cannot serve is not an error:
//! the output says where it fails (`feasible: false`, the first infeasible time and why, or, for
//! `time-optimal`, the pose that cannot be held). Outputs are written atomically.
//!
//! `--cable-model elastic` adds each sample's unstretched lengths `L0 = l / (1 + τ/EA)`
//! ([`crate::core::cable::elastic`]) to the samples (JSON `unstretched_lengths`, CSV
//! `unstretched_length_i`); the tensions stay the ideal ones (straight elastic cables pull along
//! the same directions). `catenary` is refused: the sagging statics is the equilibrium of cables
//! hanging still under their own weight, and along a motion each cable's own mass accelerates
//! with it, so a catenary profile under the dynamic wrench is not a model of anything (a cable
//! whose inertia matters needs a dynamic cable model, not a static one).

use std::io::Write;
use std::path::{Path as FsPath, PathBuf};

use clap::Args;
use serde_json::{json, Value};

use crate::core::cable::elastic::unstretched_lengths;
use crate::core::cable::CableModel;
use crate::core::executable::{
    plan_verified, sim_winch_limits, task_verify_options, SimulationCheck, Verified, VerifyOptions,
};
use crate::core::sim::DEFAULT_DAMPING_RATIO;
use crate::core::trajectory::{
    check_unstretched, plan, sample, Path, Plan, ProfileKind, SampleOptions, Samples, Summary,
    Task, TimeOptimalReport, Trajectory,
};
use crate::core::{PlannedMotion, Robot};

use super::args::parse_in;
use super::output::{fixed, num, nums, object, print_json, print_table};
use super::task_args::{planned_path, planned_robot, settings, task_robot, Overrides, PlanArgs};
use super::{CliError, CliResult};
use crate::atomic_file::{check_output, AtomicFile};

/// Arguments of `cdpr trajectory`.
#[derive(Debug, Clone, Default, Args)]
pub struct TrajectoryArgs {
    /// A built-in robot (seed8, seed6, ipanema2) or a robot TOML file (default: the task's, else seed8).
    #[arg(long, value_name = "NAME|FILE")]
    pub robot: Option<String>,
    #[command(flatten)]
    pub plan: PlanArgs,
    /// Quintic: duration of every segment, s (default 2).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub duration: Option<String>,
    /// Payload mass, kg (overrides the robot's; its inertia scales with it).
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    pub payload: Option<String>,
    /// Tension method of the samples: exact-qp (default), exact-lp, barycentric, closed-form,
    /// improved-closed-form, pinv, qp, lp.
    #[arg(long, value_name = "METHOD")]
    pub method: Option<String>,
    /// Least tension for every cable, N (overrides the model and the task).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub tension_min: Option<String>,
    /// Greatest tension for every cable, N, or inf.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub tension_max: Option<String>,
    /// Sampling step, s (default 0.001).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub dt: Option<String>,
    /// Write the samples to FILE.csv (one row per sample) or FILE.json (the --json document).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print JSON (with every sample) on stdout.
    #[arg(long)]
    pub json: bool,
    /// Cable model: ideal (the default) or elastic (also each sample's unstretched lengths);
    /// catenary is refused (a static sag model does not hold along a motion: README).
    #[arg(long = "cable-model", value_name = "ideal|elastic|catenary")]
    pub cable_model: Option<String>,
    /// --verify-simulation: axial stiffness EA of every cable, N (default: the robot file's).
    #[arg(long, value_name = "EA_N", allow_hyphen_values = true)]
    pub stiffness: Option<String>,
    /// --verify-simulation: cable damping ratio ζ (default 0.1).
    #[arg(long, value_name = "Z", allow_hyphen_values = true)]
    pub damping_ratio: Option<String>,
}

/// The cable model of `a` (default ideal); `catenary` is refused with the reason.
fn trajectory_cable_model(a: &TrajectoryArgs) -> Result<CableModel, CliError> {
    let model: CableModel = a.cable_model.as_deref().unwrap_or("ideal").parse()?;
    if model == CableModel::Catenary {
        return Err(CliError::input(
            "--cable-model catenary: the sagging statics holds for cables hanging still, not for \
             cables accelerating along a motion; use elastic (or picture one pose with \
             `cdpr solve`/`cdpr snapshot --cable-model catenary`)",
        ));
    }
    Ok(model)
}

/// The sampling options of a task: its step (default 1 ms), tension method and winch limits.
pub fn sample_options(task: &Task) -> Result<SampleOptions, CliError> {
    let method: crate::core::TensionMethod =
        task.method.as_deref().unwrap_or("exact-qp").parse()?;
    Ok(SampleOptions {
        dt: task.dt.unwrap_or(1e-3),
        method,
        winch: task.winch_limits(),
        ..SampleOptions::default()
    })
}

/// A planned and sampled trajectory: what `cdpr trajectory` prints and writes.
pub struct TrajectoryRun {
    /// The robot of the plan (its payload and limits).
    pub robot: Robot,
    /// The same robot with its own payload (the limits applied): what a different payload is made
    /// from, keeping the payload's shape.
    pub base: Robot,
    /// The path.
    pub path: Path,
    /// Its profile.
    pub kind: ProfileKind,
    /// How it was sampled.
    pub opts: SampleOptions,
    /// The cable model (ideal or elastic).
    pub cable_model: CableModel,
    /// What simulating the plan showed (`--verify-simulation`).
    pub check: Option<SimulationCheck>,
    outcome: Outcome,
}

impl TrajectoryRun {
    /// The timed trajectory, unless time-optimal found no timing.
    pub fn trajectory(&self) -> Option<&Trajectory> {
        match &self.outcome {
            Outcome::Timed { traj, .. } => Some(traj),
            Outcome::Untimed { .. } => None,
        }
    }

    /// Why the plan cannot be followed as it is, if it cannot: no timing exists, or a sample is not
    /// feasible (tensions outside the limits, a winch limit exceeded); in words.
    pub fn infeasible(&self) -> Option<String> {
        match &self.outcome {
            Outcome::Untimed { reason, .. } => Some(format!("no feasible timing: {reason}")),
            Outcome::Timed { summary, .. } => summary
                .first_infeasible
                .as_ref()
                .map(|(_, why)| format!("not feasible: first {why}")),
        }
    }
}

/// Plans and samples the trajectory of `a` (for `robot` when given, else the robot the flags or
/// the task name). Bad input is an error; a path the limits cannot serve is not (see
/// [`TrajectoryRun::infeasible`]).
pub fn compute(a: &TrajectoryArgs, robot: Option<Robot>) -> Result<TrajectoryRun, CliError> {
    compute_named(a, robot, "--duration")
}

/// [`compute`], with `duration_flag` the name of the flag that `a.duration` came from.
pub(super) fn compute_named(
    a: &TrajectoryArgs,
    robot: Option<Robot>,
    duration_flag: &'static str,
) -> Result<TrajectoryRun, CliError> {
    let cable_model = trajectory_cable_model(a)?;
    let (task, dir) = settings(
        &a.plan,
        &Overrides {
            robot: a.robot.as_deref(),
            segment_duration: a.duration.as_deref().map(|t| (duration_flag, t)),
            payload: a.payload.as_deref(),
            method: a.method.as_deref(),
            dt: a.dt.as_deref(),
        },
    )?;
    let base = task_robot(
        &task,
        dir.as_deref(),
        robot,
        a.tension_min.as_deref(),
        a.tension_max.as_deref(),
    )?;
    let mut base = base;
    let stiffness = a
        .stiffness
        .as_deref()
        .map(|t| parse_in("--stiffness", t, 1.0, 1e12))
        .transpose()?;
    if let Some(ea) = stiffness {
        for c in &mut base.cables {
            c.properties.axial_stiffness = ea;
        }
    }
    let verify = task.verify_simulation == Some(true);
    if !verify {
        for (flag, given) in [
            ("--stiffness", a.stiffness.is_some()),
            ("--damping-ratio", a.damping_ratio.is_some()),
        ] {
            if given {
                return Err(CliError::input(format!(
                    "{flag} sets the cables of --verify-simulation; add --verify-simulation"
                )));
            }
        }
    }
    let robot = planned_robot(&base, &task)?;
    let (path, profile) = planned_path(&task, &robot)?;
    let opts = sample_options(&task)?;
    let mut check = None;
    let planned = if verify {
        let vopts = VerifyOptions {
            damping_ratio: a
                .damping_ratio
                .as_deref()
                .map(|t| parse_in("--damping-ratio", t, 0.0, 10.0))
                .transpose()?
                .unwrap_or(DEFAULT_DAMPING_RATIO),
            ..task_verify_options(&task)?
        };
        let winch = sim_winch_limits(&task.winch_limits());
        match plan_verified(&robot, &path, &profile, winch, &vopts)? {
            Verified::Timed {
                trajectory,
                report,
                check: c,
                ..
            } => {
                check = Some(c);
                Plan::Timed(trajectory, report)
            }
            Verified::Infeasible(i) => Plan::Infeasible(i),
        }
    } else {
        plan(&robot, &path, &profile)?
    };
    let outcome = match planned {
        Plan::Timed(traj, report) => {
            let mut samples = sample(&robot, &traj, &opts)?;
            if cable_model == CableModel::Elastic {
                // Elastic cables: the winch limits bound what the winch drives, L0.
                check_unstretched(&mut samples, &robot, &opts.winch);
            }
            let summary = samples.summary(&robot, &opts.winch);
            Outcome::Timed {
                traj,
                report,
                samples,
                summary,
            }
        }
        Plan::Infeasible(inf) => Outcome::Untimed {
            reason: inf.reason,
            position: inf.pose.position.into(),
        },
    };
    Ok(TrajectoryRun {
        robot,
        base,
        path,
        kind: profile.kind(),
        opts,
        cable_model,
        check,
        outcome,
    })
}

/// The `simulation_check` object of the JSON documents (`--verify-simulation`).
pub fn check_json(c: &SimulationCheck) -> Value {
    json!({
        "passed": c.passed,
        "rounds": c.rounds,
        "slack_events": c.slack_events,
        "min_tension": num(c.min_tension),
        "max_tension": num(c.max_tension),
        "max_position_error": num(c.max_position_error),
        "max_winch_speed": num(c.max_winch_speed),
        "max_winch_accel": num(c.max_winch_accel),
        "max_winch_jerk": num(c.max_winch_jerk),
        "max_tension_rate": num(c.max_tension_rate),
        "stiffness": num(c.stiffness),
        "damping_ratio": num(c.damping_ratio),
        "smoothing": num(c.smoothing),
        "rigid_duration": num(c.rigid_duration),
        "duration": num(c.duration),
        "failure": c.failure.as_deref().map_or(Value::Null, Value::from),
    })
}

/// The simulation check in words (one line).
pub fn check_line(c: &SimulationCheck) -> String {
    let verdict = if c.passed {
        format!(
            "passed in {} round{}",
            c.rounds,
            if c.rounds == 1 { "" } else { "s" }
        )
    } else {
        format!(
            "NOT passed after {} rounds: {}",
            c.rounds,
            c.failure.as_deref().unwrap_or("")
        )
    };
    format!(
        "simulation check (EA {:.3e} N, damping ratio {}, lengths control): {verdict}; {:.4} s ({:.3}x the rigid {:.4} s, smoothing {:.1} ms); tracking {:.3} mm, tensions {:.1} … {:.1} N, {} slack events; winch commands {:.3} m/s, {:.3} m/s², {:.0} m/s³; tension rate {:.0} N/s",
        c.stiffness,
        c.damping_ratio,
        c.duration,
        c.duration / c.rigid_duration,
        c.rigid_duration,
        c.smoothing * 1e3,
        c.max_position_error * 1e3,
        c.min_tension,
        c.max_tension,
        c.slack_events,
        c.max_winch_speed,
        c.max_winch_accel,
        c.max_winch_jerk,
        c.max_tension_rate
    )
}

/// Runs `cdpr trajectory`.
pub fn run(a: &TrajectoryArgs) -> CliResult {
    let out = a
        .out
        .as_deref()
        .map(|p| check_output("--out", p, &["csv", "json"]).map_err(CliError::input))
        .transpose()?;
    let r = compute(a, None)?;
    if let Some(file) = &out {
        let (atomic, mut w) = AtomicFile::create(file).map_err(CliError::input)?;
        let io = |e: std::io::Error| {
            CliError::internal(format!("cannot write '{}': {e}", file.display()))
        };
        if file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            serde_json::to_writer_pretty(&mut w, &trajectory_json(&r)).map_err(|e| io(e.into()))?;
            writeln!(w).map_err(io)?;
        } else {
            write_csv(&mut w, &r, &r.outcome).map_err(io)?;
        }
        atomic.commit(w).map_err(CliError::internal)?;
    }
    if a.json {
        print_json(&trajectory_json(&r));
    } else {
        print_text(&r, a.out.as_deref());
    }
    match &r.check {
        Some(c) if !c.passed => Err(CliError::input(format!(
            "the plan did not pass its simulation check after {} rounds: {} (the output shows the last round's plan)",
            c.rounds,
            c.failure.as_deref().unwrap_or("")
        ))),
        _ => Ok(()),
    }
}

// One value per run: the size of the timed variant does not matter.
#[allow(clippy::large_enum_variant)]
enum Outcome {
    Timed {
        traj: Trajectory,
        report: Option<TimeOptimalReport>,
        samples: Samples,
        summary: Summary,
    },
    Untimed {
        reason: String,
        position: [f64; 3],
    },
}

/// The `trajectory --json` document (keys in README); the Python package's `Robot.trajectory`
/// returns it with the samples as arrays.
pub fn trajectory_json(r: &TrajectoryRun) -> Value {
    let TrajectoryRun {
        robot,
        path,
        kind,
        opts,
        cable_model,
        outcome,
        ..
    } = r;
    let segment = |k: usize, start: Option<f64>, dur: Option<f64>| {
        let s = &path.segments()[k];
        json!({
            "from": nums(s.from.position.as_slice()),
            "to": nums(s.to.position.as_slice()),
            "from_rpy_deg": nums(&s.from.rpy_deg()),
            "to_rpy_deg": nums(&s.to.rpy_deg()),
            "start": start.map_or(Value::Null, num),
            "duration": dur.map_or(Value::Null, num),
        })
    };
    let mut doc = json!({
        "robot": robot.name,
        "profile": kind.name(),
        "method": opts.method.name(),
        "payload_mass": num(robot.payload_mass),
        "dt": num(opts.dt),
        "cable_model": cable_model.name(),
    });
    let fields = match outcome {
        Outcome::Timed {
            traj,
            report,
            samples,
            summary,
        } => {
            let starts = traj.segment_starts();
            let durs = traj.segment_durations();
            let mut timed = json!({
                "duration": num(traj.duration()),
                "segments": (0..durs.len()).map(|k| segment(k, Some(starts[k]), Some(durs[k]))).collect::<Vec<_>>(),
                "feasible": summary.feasible,
                "first_infeasible_time": summary.first_infeasible.as_ref().map_or(Value::Null, |(t, _)| num(*t)),
                "infeasible_reason": summary.first_infeasible.as_ref().map_or(Value::Null, |(_, r)| Value::from(r.as_str())),
                "peak_tensions": nums(&summary.peak_tensions),
                "min_margin": num(summary.min_margin),
                "max_cable_speeds": nums(&summary.max_cable_speeds),
                "simulation_check": r.check.as_ref().map_or(Value::Null, check_json),
                "time_optimal": report.map_or(Value::Null, |r| json!({
                    "grid": r.grid, "margin": num(r.margin), "rounds": r.rounds,
                    "verified": r.verified, "capped": r.capped,
                })),
                "samples": [],
            });
            // The samples moved in (`json!` would copy them all).
            if let Value::Object(o) = &mut timed {
                o.insert("samples".into(), samples_json(r, samples));
            }
            timed
        }
        Outcome::Untimed { reason, position } => json!({
            "duration": Value::Null,
            "segments": (0..path.segments().len()).map(|k| segment(k, None, None)).collect::<Vec<_>>(),
            "feasible": false,
            "first_infeasible_time": Value::Null,
            "infeasible_reason": reason,
            "infeasible_position": nums(position),
            "peak_tensions": [],
            "min_margin": Value::Null,
            "max_cable_speeds": [],
            "time_optimal": Value::Null,
            "simulation_check": Value::Null,
            "samples": [],
        }),
    };
    if let (Value::Object(d), Value::Object(f)) = (&mut doc, fields) {
        d.extend(f);
    }
    doc
}

/// The unstretched lengths of sample `k` under `r`'s cable model (`None` for ideal).
fn unstretched_at(r: &TrajectoryRun, s: &Samples, k: usize) -> Option<Vec<f64>> {
    (r.cable_model == CableModel::Elastic)
        .then(|| unstretched_lengths(&r.robot, s.lengths_at(k), s.tensions_at(k)))
}

fn samples_json(r: &TrajectoryRun, s: &Samples) -> Value {
    Value::Array(
        (0..s.len())
            .map(|k| {
                let st = &s.states[k];
                let mut v = object([
                    ("t", num(s.times[k])),
                    ("position", nums(st.pose.position.as_slice())),
                    ("quaternion", nums(&st.pose.quaternion_wxyz())),
                    ("velocity", nums(st.velocity.as_slice())),
                    ("angular_velocity", nums(st.angular_velocity.as_slice())),
                    ("acceleration", nums(st.acceleration.as_slice())),
                    (
                        "angular_acceleration",
                        nums(st.angular_acceleration.as_slice()),
                    ),
                    ("lengths", nums(s.lengths_at(k))),
                    ("cable_speeds", nums(s.cable_speeds_at(k))),
                    ("cable_accelerations", nums(s.cable_accels_at(k))),
                    ("wrench", nums(&s.wrenches[k].to_array())),
                    ("tensions", nums(s.tensions_at(k))),
                    ("status", json!(s.status[k].kind())),
                ]);
                if let (Some(l0), Value::Object(o)) = (unstretched_at(r, s, k), &mut v) {
                    o.insert("unstretched_lengths".into(), nums(&l0));
                }
                v
            })
            .collect(),
    )
}

fn write_csv(w: &mut impl Write, r: &TrajectoryRun, outcome: &Outcome) -> std::io::Result<()> {
    let n = r.robot.n_cables();
    let elastic = r.cable_model == CableModel::Elastic;
    let mut header: Vec<String> = [
        "t", "x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz", "ax", "ay",
        "az", "alpha_x", "alpha_y", "alpha_z",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for name in ["length", "cable_speed", "cable_accel"] {
        header.extend((1..=n).map(|i| format!("{name}_{i}")));
    }
    header.extend(["fx", "fy", "fz", "mx", "my", "mz"].map(String::from));
    header.extend((1..=n).map(|i| format!("tension_{i}")));
    if elastic {
        header.extend((1..=n).map(|i| format!("unstretched_length_{i}")));
    }
    header.push("status".into());
    writeln!(w, "{}", header.join(","))?;
    let Outcome::Timed { samples: s, .. } = outcome else {
        return Ok(());
    };
    for k in 0..s.len() {
        let st = &s.states[k];
        write!(w, "{:.6}", s.times[k])?;
        let vecs = [
            st.pose.position.as_slice(),
            &st.pose.quaternion_wxyz(),
            st.velocity.as_slice(),
            st.angular_velocity.as_slice(),
            st.acceleration.as_slice(),
            st.angular_acceleration.as_slice(),
            s.lengths_at(k),
            s.cable_speeds_at(k),
            s.cable_accels_at(k),
            &s.wrenches[k].to_array(),
            s.tensions_at(k),
        ];
        let l0 = unstretched_at(r, s, k).unwrap_or_default();
        for v in vecs.into_iter().chain([l0.as_slice()]) {
            for x in v {
                write!(w, ",{x:.9}")?;
            }
        }
        writeln!(w, ",{}", s.status[k].kind())?;
    }
    Ok(())
}

fn print_text(r: &TrajectoryRun, out: Option<&FsPath>) {
    let TrajectoryRun {
        robot,
        path,
        kind,
        opts,
        outcome,
        ..
    } = r;
    crate::outln!(
        "robot {}  profile {kind}  method {}  payload {:.1} kg{}",
        robot.name,
        opts.method.name(),
        robot.payload_mass,
        match r.cable_model {
            CableModel::Ideal => String::new(),
            m => format!("  cable model {m} (unstretched lengths in --json and --out)"),
        }
    );
    let p3 = |v: &nalgebra::Vector3<f64>| {
        format!("({}, {}, {})", fixed(v.x, 3), fixed(v.y, 3), fixed(v.z, 3))
    };
    let durations = match outcome {
        Outcome::Timed { traj, .. } => traj.segment_durations().into_iter().map(Some).collect(),
        Outcome::Untimed { .. } => vec![None; path.segments().len()],
    };
    let rows: Vec<Vec<String>> = path
        .segments()
        .iter()
        .zip(&durations)
        .enumerate()
        .map(|(k, (s, d))| {
            vec![
                (k + 1).to_string(),
                p3(&s.from.position),
                p3(&s.to.position),
                d.map_or("-".into(), |d| fixed(d, 4)),
            ]
        })
        .collect();
    print_table(&["segment", "from m", "to m", "duration s"], &rows);
    match outcome {
        Outcome::Untimed { reason, .. } => {
            crate::outln!("no feasible timing: {reason}");
        }
        Outcome::Timed {
            traj,
            report,
            samples,
            summary,
        } => {
            crate::outln!(
                "duration {} s, {} samples every {} s",
                fixed(traj.duration(), 4),
                samples.len(),
                opts.dt
            );
            if let Some(r) = report {
                crate::outln!(
                    "time-optimal: {} grid intervals per segment, tension margin {} N, {}{}",
                    r.grid,
                    fixed(r.margin, 3),
                    if r.verified {
                        "checked between grid points"
                    } else {
                        "NOT verified between grid points"
                    },
                    if r.capped {
                        "; a numerical cap bounded the motion (set --tension-max or winch limits)"
                    } else {
                        ""
                    }
                );
            }
            let rows: Vec<Vec<String>> = (0..robot.n_cables())
                .map(|i| {
                    vec![
                        (i + 1).to_string(),
                        fixed(summary.peak_tensions[i], 1),
                        fixed(summary.max_cable_speeds[i], 4),
                    ]
                })
                .collect();
            print_table(&["cable", "peak tension N", "max speed m/s"], &rows);
            crate::outln!(
                "least margin to a tension limit {} N",
                fixed(summary.min_margin, 3)
            );
            match &summary.first_infeasible {
                None => crate::outln!("feasible at every sample"),
                Some((_, why)) => crate::outln!("NOT feasible: first {why}"),
            }
            if let Some(c) = &r.check {
                crate::outln!("{}", check_line(c));
            }
        }
    }
    if let Some(p) = out {
        crate::outln!("samples written to {}", p.display());
    }
}
