//! `cdpr trajectory`: time a path of via poses (flags or a task file), sample it every `dt`,
//! and report the tensions, cable lengths, speeds and accelerations along the way.
//!
//! The flags (shared with `cdpr simulate`: `task_args.rs`) override the task file's settings.
//! [`TrajectoryArgs::request`] reads them into the core's request; planning and sampling are the
//! core's ([`crate::core::request::trajectory::compute`]) and the `--json` document is its
//! [`TrajectoryReport`], what the Python package returns too. A path the limits cannot serve is not an error:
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

use crate::core::cable::CableModel;
use crate::core::report::TrajectoryReport;
use crate::core::request::trajectory::{compute, Outcome, TrajectoryRequest, TrajectoryRun};
use crate::core::PlannedMotion;

use super::output::{fixed, print_streamed, print_table, to_json, write_streamed};
use super::task_args::{limit, one, PlanArgs};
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
    /// catenary is refused (a static sag model does not hold along a motion: docs/computation.md).
    #[arg(long = "cable-model", value_name = "ideal|elastic|catenary")]
    pub cable_model: Option<String>,
    /// --verify-simulation: axial stiffness EA of every cable, N (default: the robot file's).
    #[arg(long, value_name = "EA_N", allow_hyphen_values = true)]
    pub stiffness: Option<String>,
    /// --verify-simulation: cable damping ratio ζ (default 0.1).
    #[arg(long, value_name = "Z", allow_hyphen_values = true)]
    pub damping_ratio: Option<String>,
    /// An obstacles file the motion must clear (with the task's); repeat to add more.
    #[arg(long = "obstacles", value_name = "FILE.toml")]
    pub obstacles: Vec<PathBuf>,
    /// Least distance kept from every obstacle, m.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub clearance: Option<String>,
}

impl TrajectoryArgs {
    /// The flags as the core's request (numbers parsed; ranges checked by the core).
    pub fn request(&self) -> Result<TrajectoryRequest, CliError> {
        Ok(TrajectoryRequest {
            robot: self.robot.clone(),
            plan: self.plan.settings()?,
            duration: one("--duration", &self.duration)?,
            payload: one("--payload", &self.payload)?,
            method: self.method.clone(),
            tension_min: limit("--tension-min", &self.tension_min, false)?,
            tension_max: limit("--tension-max", &self.tension_max, true)?,
            dt: one("--dt", &self.dt)?,
            cable_model: self.cable_model.clone(),
            stiffness: one("--stiffness", &self.stiffness)?,
            damping_ratio: one("--damping-ratio", &self.damping_ratio)?,
            obstacles: self.obstacles.clone(),
            clearance: one("--clearance", &self.clearance)?,
        })
    }
}

/// Runs `cdpr trajectory`.
pub fn run(a: &TrajectoryArgs) -> CliResult {
    let out = a
        .out
        .as_deref()
        .map(|p| check_output("--out", p, &["csv", "json"]).map_err(CliError::input))
        .transpose()?;
    let r = compute(&a.request()?, None)?;
    if let Some(file) = &out {
        let (atomic, mut w) = AtomicFile::create(file).map_err(CliError::input)?;
        let io = |e: std::io::Error| {
            CliError::internal(format!("cannot write '{}': {e}", file.display()))
        };
        if file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            write_streamed(
                &mut w,
                &to_json(&TrajectoryReport::head(&r)),
                TrajectoryReport::sample_count(&r),
                |k| TrajectoryReport::sample(&r, k).map(|s| to_json(&s)),
            )
            .map_err(io)?;
        } else {
            write_csv(&mut w, &r, &r.outcome).map_err(io)?;
        }
        atomic.commit(w).map_err(CliError::internal)?;
    }
    if a.json {
        print_streamed(
            &to_json(&TrajectoryReport::head(&r)),
            TrajectoryReport::sample_count(&r),
            |k| TrajectoryReport::sample(&r, k).map(|s| to_json(&s)),
        );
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
        let l0 = r.unstretched_at(s, k).unwrap_or_default();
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
    // A segment through pass-through vias names them (blended corners, `stop = false`).
    let curved = path.segments().iter().any(|s| !s.is_straight());
    let stops = path.stop_indices();
    let rows: Vec<Vec<String>> = path
        .segments()
        .iter()
        .zip(&durations)
        .enumerate()
        .map(|(k, (s, d))| {
            let mut row = vec![
                (k + 1).to_string(),
                p3(&s.from.position),
                p3(&s.to.position),
                d.map_or("-".into(), |d| fixed(d, 4)),
            ];
            if curved {
                let inner: Vec<String> = (stops[k] + 2..stops[k + 1] + 1)
                    .map(|v| v.to_string())
                    .collect();
                row.push(if inner.is_empty() {
                    "-".into()
                } else {
                    format!("vias {}", inner.join(", "))
                });
            }
            row
        })
        .collect();
    if curved {
        print_table(
            &["segment", "from m", "to m", "duration s", "passes through"],
            &rows,
        );
    } else {
        print_table(&["segment", "from m", "to m", "duration s"], &rows);
    }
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
            match (&summary.first_infeasible, r.checked_every) {
                (None, None) => crate::outln!("feasible at every sample"),
                (None, Some(step)) => crate::outln!(
                    "feasible at every sample and between them (checked every {step:.3e} s; the samples are {} s apart)",
                    r.opts.dt
                ),
                (Some((_, why)), checked) => {
                    crate::outln!("NOT feasible: first {why}");
                    if let Some(step) = checked {
                        crate::outln!(
                            "the samples are {} s apart: the motion was also checked every {step:.3e} s between them",
                            r.opts.dt
                        );
                    }
                }
            }
            if let Some(least) = r.min_clearance {
                crate::outln!(
                    "{} obstacles: least clearance over the samples {} m{}",
                    r.room.obstacles.len(),
                    fixed(least, 3),
                    if r.first_collision.is_none() {
                        ", no collision (every path segment swept)"
                    } else {
                        ""
                    }
                );
            }
            if let Some(c) = &r.check {
                crate::outln!("{}", c.line());
            }
        }
    }
    if let Some(p) = out {
        crate::outln!("samples written to {}", p.display());
    }
}
