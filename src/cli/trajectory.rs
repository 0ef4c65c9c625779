//! `cdpr trajectory`: time a path of via poses (flags or a task file), sample it every `dt`,
//! and report the tensions, cable lengths, speeds and accelerations along the way.
//!
//! The flags override the task file's settings. A path the limits cannot serve is not an error:
//! the output says where it fails (`feasible: false`, the first infeasible time and why, or, for
//! `time-optimal`, the pose that cannot be held). Outputs are written atomically.

use std::io::Write;
use std::path::{Path as FsPath, PathBuf};

use clap::Args;
use serde_json::{json, Value};

use crate::core::model_file::{BUILTIN_ROBOTS, DEFAULT_ROBOT};
use crate::core::trajectory::{
    plan, sample, Path, Plan, ProfileKind, SampleOptions, Samples, Summary, Task,
    TimeOptimalReport, Trajectory, Via,
};
use crate::core::{kinematics::check_inside_frame, load_robot, PlannedMotion, Robot};

use super::args::{apply_limits, parse_list};
use super::output::{fixed, num, nums, print_json, print_table};
use super::{CliError, CliResult};
use crate::atomic_file::AtomicFile;

/// Arguments of `cdpr trajectory`.
#[derive(Debug, Args)]
pub struct TrajectoryArgs {
    /// A built-in robot (seed8, seed6, ipanema2) or a robot TOML file (default: the task's, else seed8).
    #[arg(long, value_name = "NAME|FILE")]
    robot: Option<String>,
    /// A pose X,Y,Z[,ROLL,PITCH,YAW] (m, degrees); repeat, in order (two or more).
    #[arg(
        long = "via",
        value_name = "X,Y,Z[,R,P,Y]",
        allow_hyphen_values = true,
        conflicts_with = "task"
    )]
    vias: Vec<String>,
    /// A task file (TOML: vias and settings; see README).
    #[arg(long, value_name = "FILE.toml")]
    task: Option<PathBuf>,
    /// quintic (default), trapezoid, s-curve or time-optimal.
    #[arg(long, value_name = "PROFILE")]
    profile: Option<String>,
    /// Quintic: duration of every segment, s (default 2).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    duration: Option<String>,
    /// Trapezoid, s-curve: platform speed limit, m/s (a bound for time-optimal).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    max_speed: Option<String>,
    /// Trapezoid, s-curve: acceleration limit, m/s² (a bound for time-optimal).
    #[arg(long, value_name = "M/S2", allow_hyphen_values = true)]
    max_accel: Option<String>,
    /// S-curve: jerk limit, m/s³.
    #[arg(long, value_name = "M/S3", allow_hyphen_values = true)]
    max_jerk: Option<String>,
    /// Angular speed limit, deg/s (as --max-speed).
    #[arg(long, value_name = "DEG/S", allow_hyphen_values = true)]
    max_angular_speed: Option<String>,
    /// Angular acceleration limit, deg/s² (as --max-accel).
    #[arg(long, value_name = "DEG/S2", allow_hyphen_values = true)]
    max_angular_accel: Option<String>,
    /// S-curve: angular jerk limit, deg/s³.
    #[arg(long, value_name = "DEG/S3", allow_hyphen_values = true)]
    max_angular_jerk: Option<String>,
    /// Winch speed limit |dl/dt| ≤ this, m/s (time-optimal keeps to it; the others are checked).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    cable_speed_max: Option<String>,
    /// Winch acceleration limit, m/s² (as --cable-speed-max).
    #[arg(long, value_name = "M/S2", allow_hyphen_values = true)]
    cable_accel_max: Option<String>,
    /// Time-optimal: grid intervals per segment (default 1000).
    #[arg(long, value_name = "N")]
    grid: Option<usize>,
    /// Payload mass, kg (overrides the robot's; its inertia scales with it).
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    payload: Option<String>,
    /// Tension method of the samples: exact-qp (default), exact-lp, barycentric, closed-form,
    /// improved-closed-form, pinv, qp, lp.
    #[arg(long, value_name = "METHOD")]
    method: Option<String>,
    /// Least tension for every cable, N (overrides the model and the task).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    tension_min: Option<String>,
    /// Greatest tension for every cable, N, or inf.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    tension_max: Option<String>,
    /// Sampling step, s (default 0.001).
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    dt: Option<String>,
    /// Write the samples to FILE.csv (one row per sample) or FILE.json (the --json document).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Print JSON (with every sample) on stdout.
    #[arg(long)]
    json: bool,
}

fn positive(what: &str, text: &str) -> Result<f64, CliError> {
    let v = parse_list(what, text, Some(1))?[0];
    if v > 0.0 {
        Ok(v)
    } else {
        Err(CliError::input(format!(
            "{what} must be positive, got {text}"
        )))
    }
}

fn opt_positive(what: &str, text: &Option<String>) -> Result<Option<f64>, CliError> {
    text.as_deref().map(|t| positive(what, t)).transpose()
}

enum OutFormat {
    Csv,
    Json,
}

/// The task with the flags laid over it, and where relative robot paths are resolved from.
fn settings(a: &TrajectoryArgs) -> Result<(Task, Option<PathBuf>), CliError> {
    let (mut task, dir) = match &a.task {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                CliError::input(format!("cannot read task file '{}': {e}", path.display()))
            })?;
            let task = Task::from_toml(&text, &path.display().to_string())?;
            (task, path.parent().map(FsPath::to_path_buf))
        }
        None => (Task::default(), None),
    };
    if !a.vias.is_empty() {
        task.vias = a
            .vias
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let what = format!("--via {}", k + 1);
                let v = parse_list(&what, t, None)?;
                match v.len() {
                    3 | 6 => Ok(Via {
                        name: None,
                        position: [v[0], v[1], v[2]],
                        rpy: if v.len() == 6 { [v[3], v[4], v[5]] } else { [0.0; 3] },
                        duration: None,
                    }),
                    n => Err(CliError::input(format!(
                        "{what} needs X,Y,Z or X,Y,Z,ROLL,PITCH,YAW (3 or 6 numbers), got {n} ('{t}')"
                    ))),
                }
            })
            .collect::<Result<_, _>>()?;
    }
    if let Some(p) = &a.profile {
        task.profile = Some(p.clone());
    }
    let kind = task.profile_kind()?;
    // A flag that does nothing for the chosen profile is a mistake worth saying.
    let only = |flag: &str, given: bool, ok: &[ProfileKind]| -> Result<(), CliError> {
        if given && !ok.contains(&kind) {
            let names: Vec<&str> = ok.iter().map(|k| k.name()).collect();
            return Err(CliError::input(format!(
                "{flag} applies to the {} profile{}, not to {kind}",
                names.join(", "),
                if ok.len() > 1 { "s" } else { "" }
            )));
        }
        Ok(())
    };
    use ProfileKind::{Quintic, SCurve, TimeOptimal, Trapezoid};
    only("--duration", a.duration.is_some(), &[Quintic])?;
    only("--max-jerk", a.max_jerk.is_some(), &[SCurve])?;
    only(
        "--max-angular-jerk",
        a.max_angular_jerk.is_some(),
        &[SCurve],
    )?;
    only("--grid", a.grid.is_some(), &[TimeOptimal])?;
    for (flag, given) in [
        ("--max-speed", a.max_speed.is_some()),
        ("--max-accel", a.max_accel.is_some()),
        ("--max-angular-speed", a.max_angular_speed.is_some()),
        ("--max-angular-accel", a.max_angular_accel.is_some()),
    ] {
        only(flag, given, &[Trapezoid, SCurve, TimeOptimal])?;
    }
    let set = |field: &mut Option<f64>, v: Option<f64>| {
        if v.is_some() {
            *field = v;
        }
    };
    set(&mut task.duration, opt_positive("--duration", &a.duration)?);
    if a.duration.is_some() {
        for v in &mut task.vias {
            v.duration = None;
        }
    }
    set(
        &mut task.max_speed,
        opt_positive("--max-speed", &a.max_speed)?,
    );
    set(
        &mut task.max_accel,
        opt_positive("--max-accel", &a.max_accel)?,
    );
    set(&mut task.max_jerk, opt_positive("--max-jerk", &a.max_jerk)?);
    set(
        &mut task.max_angular_speed,
        opt_positive("--max-angular-speed", &a.max_angular_speed)?,
    );
    set(
        &mut task.max_angular_accel,
        opt_positive("--max-angular-accel", &a.max_angular_accel)?,
    );
    set(
        &mut task.max_angular_jerk,
        opt_positive("--max-angular-jerk", &a.max_angular_jerk)?,
    );
    set(
        &mut task.cable_speed_max,
        opt_positive("--cable-speed-max", &a.cable_speed_max)?,
    );
    set(
        &mut task.cable_accel_max,
        opt_positive("--cable-accel-max", &a.cable_accel_max)?,
    );
    set(&mut task.dt, opt_positive("--dt", &a.dt)?);
    if let Some(p) = &a.payload {
        task.payload = Some(parse_list("--payload", p, Some(1))?[0]);
    }
    if let Some(g) = a.grid {
        task.grid = Some(g);
    }
    if let Some(m) = &a.method {
        task.method = Some(m.clone());
    }
    if let Some(r) = &a.robot {
        task.robot = Some(r.clone());
        return Ok((task, None));
    }
    Ok((task, dir))
}

/// The robot of the task: a built-in name, or a file relative to the task file's folder.
fn robot_of(task: &Task, dir: Option<&FsPath>, a: &TrajectoryArgs) -> Result<Robot, CliError> {
    let name = task.robot.as_deref().unwrap_or(DEFAULT_ROBOT);
    let builtin = BUILTIN_ROBOTS.iter().any(|(n, _)| *n == name);
    let mut robot = match dir {
        Some(d) if !builtin && FsPath::new(name).is_relative() => {
            load_robot(&d.join(name).display().to_string())?
        }
        _ => load_robot(name)?,
    };
    if let Some(m) = task.payload {
        robot = robot.with_payload_mass(m)?;
    }
    let num_text = |v: Option<f64>| v.map(|x| x.to_string());
    let min = a.tension_min.clone().or(num_text(task.tension_min));
    let max = a.tension_max.clone().or(num_text(task.tension_max));
    apply_limits(&mut robot, min.as_deref(), max.as_deref())?;
    Ok(robot)
}

/// Runs `cdpr trajectory`.
pub fn run(a: &TrajectoryArgs) -> CliResult {
    let out_format = match &a.out {
        None => None,
        Some(p) => match p.extension().and_then(|e| e.to_str()) {
            Some("csv") => Some(OutFormat::Csv),
            Some("json") => Some(OutFormat::Json),
            _ => {
                return Err(CliError::input(format!(
                    "--out '{}': the file name must end in .csv or .json",
                    p.display()
                )))
            }
        },
    };
    let (task, dir) = settings(a)?;
    if task.vias.len() < 2 {
        return Err(CliError::input(format!(
            "a trajectory needs two or more poses (--via X,Y,Z[,R,P,Y] repeated, or --task FILE), got {}",
            task.vias.len()
        )));
    }
    let robot = robot_of(&task, dir.as_deref(), a)?;
    let poses = task.poses()?;
    for (k, p) in poses.iter().enumerate() {
        check_inside_frame(&robot, p)
            .map_err(|e| CliError::input(format!("via {}: {e}", k + 1)))?;
    }
    let path = Path::new(poses)?;
    let profile = task.to_profile()?;
    let method: crate::core::TensionMethod =
        task.method.as_deref().unwrap_or("exact-qp").parse()?;
    let opts = SampleOptions {
        dt: task.dt.unwrap_or(1e-3),
        method,
        winch: task.winch_limits(),
        ..SampleOptions::default()
    };
    let outcome = match plan(&robot, &path, &profile)? {
        Plan::Timed(traj, report) => {
            let samples = sample(&robot, &traj, &opts)?;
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
    let doc = || document(&robot, &path, profile.kind(), &opts, &outcome);
    if let (Some(fmt), Some(file)) = (&out_format, &a.out) {
        let (atomic, mut w) = AtomicFile::create(file).map_err(CliError::input)?;
        let io =
            |e: std::io::Error| CliError::input(format!("cannot write '{}': {e}", file.display()));
        match fmt {
            OutFormat::Json => {
                serde_json::to_writer_pretty(&mut w, &doc()).map_err(|e| io(e.into()))?;
                writeln!(w).map_err(io)?;
            }
            OutFormat::Csv => write_csv(&mut w, robot.n_cables(), &outcome).map_err(io)?,
        }
        atomic.commit(w).map_err(CliError::internal)?;
    }
    if a.json {
        print_json(&doc());
    } else {
        print_text(
            &robot,
            &path,
            profile.kind(),
            &opts,
            &outcome,
            a.out.as_deref(),
        );
    }
    Ok(())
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

fn document(
    robot: &Robot,
    path: &Path,
    kind: ProfileKind,
    opts: &SampleOptions,
    outcome: &Outcome,
) -> Value {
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
            json!({
                "duration": num(traj.duration()),
                "segments": (0..durs.len()).map(|k| segment(k, Some(starts[k]), Some(durs[k]))).collect::<Vec<_>>(),
                "feasible": summary.feasible,
                "first_infeasible_time": summary.first_infeasible.as_ref().map_or(Value::Null, |(t, _)| num(*t)),
                "infeasible_reason": summary.first_infeasible.as_ref().map_or(Value::Null, |(_, r)| Value::from(r.as_str())),
                "peak_tensions": nums(&summary.peak_tensions),
                "min_margin": num(summary.min_margin),
                "max_cable_speeds": nums(&summary.max_cable_speeds),
                "time_optimal": report.map_or(Value::Null, |r| json!({
                    "grid": r.grid, "margin": num(r.margin), "rounds": r.rounds,
                    "verified": r.verified, "capped": r.capped,
                })),
                "samples": samples_json(samples),
            })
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
            "samples": [],
        }),
    };
    if let (Value::Object(d), Value::Object(f)) = (&mut doc, fields) {
        d.extend(f);
    }
    doc
}

fn samples_json(s: &Samples) -> Value {
    Value::Array(
        (0..s.len())
            .map(|k| {
                let st = &s.states[k];
                json!({
                    "t": num(s.times[k]),
                    "position": nums(st.pose.position.as_slice()),
                    "quaternion": nums(&st.pose.quaternion_wxyz()),
                    "velocity": nums(st.velocity.as_slice()),
                    "angular_velocity": nums(st.angular_velocity.as_slice()),
                    "acceleration": nums(st.acceleration.as_slice()),
                    "angular_acceleration": nums(st.angular_acceleration.as_slice()),
                    "lengths": nums(s.lengths_at(k)),
                    "cable_speeds": nums(s.cable_speeds_at(k)),
                    "cable_accelerations": nums(s.cable_accels_at(k)),
                    "wrench": nums(&s.wrenches[k].to_array()),
                    "tensions": nums(s.tensions_at(k)),
                    "status": s.status[k].kind(),
                })
            })
            .collect(),
    )
}

fn write_csv(w: &mut impl Write, n: usize, outcome: &Outcome) -> std::io::Result<()> {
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
        for v in vecs {
            for x in v {
                write!(w, ",{x:.9}")?;
            }
        }
        writeln!(w, ",{}", s.status[k].kind())?;
    }
    Ok(())
}

fn print_text(
    robot: &Robot,
    path: &Path,
    kind: ProfileKind,
    opts: &SampleOptions,
    outcome: &Outcome,
    out: Option<&FsPath>,
) {
    crate::outln!(
        "robot {}  profile {kind}  method {}  payload {:.1} kg",
        robot.name,
        opts.method.name(),
        robot.payload_mass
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
        }
    }
    if let Some(p) = out {
        crate::outln!("samples written to {}", p.display());
    }
}
