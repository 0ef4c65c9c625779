//! `cdpr snapshot`: solve at a pose and write the 3D picture of the robot to a PNG, without a window.
//!
//! The same flags and the same core step as `cdpr solve` ([`super::args::StateArg::assess`]: robot,
//! limit overrides, pose inside the frame, load and method into a [`crate::core::Scenario`], then
//! [`crate::core::assess`]); [`crate::render::Offscreen`] builds the scene from the assessment and
//! renders it on whatever adapter wgpu finds (a software one such as lavapipe or llvmpipe is fine)
//! and the PNG is written atomically. An infeasible distribution is still pictured (that is the
//! point) and exits 0.
//!
//! With `--task FILE` the picture is of a planned motion instead: the task is planned and sampled
//! as `cdpr trajectory --task` does ([`crate::core::trajectory::Task::run`]), the path is drawn as
//! the viewer draws it (a scene layer coloured by margin, infeasible stretches red), and the pose
//! is the sample at `--at T` (default 0: the start) with its dynamic wrench and tensions, assessed
//! like any other state. The task sets the robot, limits, load and method, so the flags that would
//! set them are refused with `--task`.
//!
//! The load is drawn as the viewer draws it ([`crate::render::load`]): the applied force and
//! moment of `--wrench` and, when the load includes it, the weight at the centre of mass of
//! platform and payload (for `--task`, the weight of the task's payload); `--no-load-arrows`
//! leaves them out.
//!
//! `--cable-model` goes into the scenario ([`crate::core::Scenario::cable_model`]), so the
//! assessment holds what the model adds and its one verdict: with `catenary` the cables are drawn as their
//! catenaries ([`crate::core::cable::cable_curves`]), the status line names the model and its
//! outcome, and the printed status is the sagging statics' verdict. Pulleys, when the robot has
//! them, are drawn as wheels with every model.

use std::path::PathBuf;

use clap::Args;

use crate::core::cable::{cable_curves, CableModel};
use crate::core::trajectory::{Task, TaskRun};
use crate::core::{Assessment, PlannedMotion, Wrench};
use crate::render::cables::{model_words, CURVE_POINTS};
use crate::render::load::LoadLayer;
use crate::render::offscreen::SnapshotView;
use crate::render::path::{path_margin_scale, path_points, via_points, PathLayer, PathPoint};
use crate::render::scene::{CableLayer, Layers};
use crate::render::{
    write_png_atomic, ColorMap, Offscreen, RenderError, SceneStyle, SnapshotRequest, ViewPreset,
};

use super::args::{parse_array, CableModelArg, StateArg};
use super::{CliError, CliResult};

/// Arguments of `cdpr snapshot`.
#[derive(Debug, Args)]
pub struct SnapshotArgs {
    #[command(flatten)]
    state: StateArg,
    #[command(flatten)]
    cable_model: CableModelArg,
    /// Picture a planned motion: the task file's path and the pose at --at (see docs/computation.md, Motion).
    #[arg(
        long,
        value_name = "FILE.toml",
        conflicts_with_all = ["robot", "position", "rpy", "quat", "wrench", "gravity", "no_gravity", "method", "tension_min", "tension_max"]
    )]
    task: Option<PathBuf>,
    /// With --task: the time of the pose drawn, s (default 0, the start).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    at: Option<String>,
    /// Tension range of the colour map LO,HI in N (default: the limits, or the tensions where unbounded).
    #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
    color_range: Option<String>,
    /// Picture size WIDTHxHEIGHT in pixels.
    #[arg(long, default_value = "1280x720", value_name = "WxH")]
    size: String,
    /// Camera azimuth, elevation (degrees) and distance (m) around the robot's centre.
    #[arg(
        long,
        value_name = "AZ,EL,DIST",
        allow_hyphen_values = true,
        conflicts_with = "view"
    )]
    camera: Option<String>,
    /// Preset view, fitted to the frame: iso (perspective), or the orthographic front, top, side
    /// (= right), back, left, bottom.
    #[arg(long, default_value = "iso", value_name = "VIEW")]
    view: String,
    /// With --cable-model catenary: draw the sag below each cable's chord F times larger (default 1:
    /// true to scale; the numbers are not changed).
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    sag_exaggeration: Option<String>,
    /// Leave out the legend (colour bar, cable numbers, status line).
    #[arg(long)]
    no_ui: bool,
    /// Leave out the load arrows (applied force and moment, the weight at the centre of mass).
    #[arg(long)]
    no_load_arrows: bool,
    /// The PNG file to write.
    #[arg(long, value_name = "FILE.png")]
    out: PathBuf,
}

/// Parses `WIDTHxHEIGHT`.
pub fn parse_size(text: &str) -> Result<[u32; 2], CliError> {
    let bad = || {
        CliError::input(format!(
            "--size: '{text}' is not WIDTHxHEIGHT in pixels, e.g. 1280x720"
        ))
    };
    let (w, h) = text.trim().split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 {
        return Err(CliError::input(format!("--size: {w}x{h} has a zero side")));
    }
    Ok([w, h])
}

pub(super) fn render_error(e: RenderError) -> CliError {
    match e {
        // The output path was checked before the work: a failed write now (a full disk) is an
        // internal failure, like a device error.
        RenderError::NoAdapter(_)
        | RenderError::Device(_)
        | RenderError::Readback(_)
        | RenderError::Encode(_)
        | RenderError::Io(_) => CliError::internal(e.to_string()),
        _ => CliError::input(e.to_string()),
    }
}

/// Runs `cdpr snapshot`.
pub fn run(a: &SnapshotArgs) -> CliResult {
    let size = parse_size(&a.size)?;
    let color_range = a
        .color_range
        .as_deref()
        .map(|t| {
            let [lo, hi] = parse_array::<2>("--color-range", t)?;
            ColorMap::new(lo as f32, hi as f32)
                .ok_or_else(|| CliError::input(format!("--color-range: {lo},{hi} needs LO < HI")))
        })
        .transpose()?;
    let view = match a.camera.as_deref() {
        Some(t) => {
            let [az, el, d] = parse_array::<3>("--camera", t)?;
            if d <= 0.0 {
                return Err(CliError::input(format!(
                    "--camera: the distance must be positive, got {d}"
                )));
            }
            SnapshotView::Orbit {
                azimuth_deg: az as f32,
                elevation_deg: el as f32,
                distance: d as f32,
            }
        }
        None => SnapshotView::Preset(
            a.view
                .parse::<ViewPreset>()
                .map_err(|e| CliError::input(format!("--view: {e}")))?,
        ),
    };
    let out =
        crate::atomic_file::check_output("--out", &a.out, &["png"]).map_err(CliError::input)?;
    let model = a.cable_model.model()?;
    let exaggeration = a
        .sag_exaggeration
        .as_deref()
        .map(|t| super::args::parse_list("--sag-exaggeration", t, Some(1)).map(|v| v[0]))
        .transpose()?
        .unwrap_or(1.0);
    if !(exaggeration > 0.0 && exaggeration <= MAX_SAG_EXAGGERATION) {
        return Err(CliError::input(format!(
            "--sag-exaggeration: {exaggeration} is outside 0 < F <= {MAX_SAG_EXAGGERATION}; 1 draws the sag to scale"
        )));
    }
    if a.sag_exaggeration.is_some() && model != CableModel::Catenary {
        return Err(CliError::input(
            "--sag-exaggeration scales the catenary's sag: give it with --cable-model catenary",
        ));
    }
    // The load as the viewer draws it: the applied wrench besides gravity, and the weight. A task
    // carries its payload's weight (its dynamic wrench is the cables', not an applied load).
    let load = if a.task.is_some() {
        LoadLayer {
            applied: Wrench::zero(),
            gravity: true,
        }
    } else {
        LoadLayer {
            applied: a.state.wrench.external()?,
            gravity: a.state.wrench.with_weight(),
        }
    };
    let (assessment, path, at) = match &a.task {
        Some(file) => {
            let (assessment, path, at) = task_state(file, a.at.as_deref(), model)?;
            (assessment, Some(path), Some(at))
        }
        None if a.at.is_some() => {
            return Err(CliError::input(
                "--at T is the time along a task's trajectory: give it with --task FILE.toml",
            ))
        }
        None => (a.state.assess_model(None, model)?, None, None),
    };
    // What the model adds is in the assessment (`Scenario::cable_model`), verdict included.
    let curves = match (&assessment.cables, &assessment.cable_statics) {
        (Some(c), Some(m)) => cable_curves(&assessment.robot, c, Some(m), CURVE_POINTS),
        _ => Vec::new(),
    };
    let model_status = assessment
        .cable_statics
        .as_ref()
        .map(|m| model_words(m, exaggeration as f32));
    let mut offscreen = Offscreen::new().map_err(render_error)?;
    offscreen.check_size(size).map_err(render_error)?;
    let image = offscreen
        .snapshot(&SnapshotRequest {
            assessment: &assessment,
            layers: Layers {
                path: path.as_ref().map(|(p, vias)| PathLayer {
                    points: p,
                    vias,
                    margin_scale: path_margin_scale(p),
                }),
                // The ideal model draws as it always did: straight cables, no model line.
                cables: model_status.as_deref().map(|status| CableLayer {
                    curves: &curves,
                    sag_exaggeration: exaggeration as f32,
                    status,
                }),
                load: (!a.no_load_arrows).then_some(load),
                ..Layers::default()
            },
            style: SceneStyle {
                color_range,
                ..SceneStyle::default()
            },
            view,
            size,
            overlay: !a.no_ui,
        })
        .map_err(render_error)?;
    write_png_atomic(&out, &image).map_err(render_error)?;
    let status = match &assessment.verdict {
        v @ (crate::core::Verdict::SaggingInfeasible { .. }
        | crate::core::Verdict::Collision { .. }) => v.text(),
        v => assessment
            .solution
            .as_ref()
            .map_or_else(|| v.text(), |s| s.status.to_string()),
    };
    let time = at.map_or(String::new(), |(t, d, sample)| {
        format!(", t = {t:.3} s of {d:.3} s, sample {sample}")
    });
    crate::outln!(
        "wrote {} ({}x{}{time}, cable model {model}, status {}) on {}",
        a.out.display(),
        size[0],
        size[1],
        status,
        offscreen.gpu().adapter_name()
    );
    Ok(())
}

/// The largest `--sag-exaggeration` (a 10 m CoGiRo cable sags 17 mm: ×100 is 1.7 m).
pub const MAX_SAG_EXAGGERATION: f64 = 1000.0;

/// A task's path: its points and its vias.
type TaskPath = (Vec<PathPoint>, Vec<[f64; 3]>);

/// The time pictured (s), the trajectory's duration (s) and the sample's status in words.
type TaskTime = (f64, f64, String);

/// The state of a task at `at` (s; default 0): its sample's assessment, the path, and the time
/// with the trajectory's duration and the sample's status (feasible, or why not: a winch limit,
/// the tensions).
fn task_state(
    file: &std::path::Path,
    at: Option<&str>,
    cable_model: CableModel,
) -> Result<(Assessment, TaskPath, TaskTime), CliError> {
    let at = at
        .map(|t| super::args::parse_list("--at", t, Some(1)).map(|v| v[0]))
        .transpose()?
        .unwrap_or(0.0)
        // -0 is the start.
        + 0.0;
    let task = Task::read(file)?;
    let robot = task.load_robot(file.parent())?;
    let method = task.sample_options()?.method;
    let (trajectory, samples) = match task.run(&robot)? {
        TaskRun::Timed {
            trajectory,
            samples,
            ..
        } => (trajectory, samples),
        TaskRun::Untimed(inf) => {
            return Err(CliError::input(format!(
                "--task {}: no feasible timing: {}",
                file.display(),
                inf.reason
            )))
        }
    };
    let d = trajectory.duration();
    if !(0.0..=d).contains(&at) {
        return Err(CliError::input(format!(
            "--at {}: the trajectory runs from 0 to {d:.3} s; give a time in that range",
            crate::core::error::Short(at)
        )));
    }
    let k = samples.index_at(at);
    let scenario = samples
        .scenario_at(k, &robot, method)
        .ok_or_else(|| CliError::internal("the trajectory has no samples"))?;
    let assessment = crate::core::assess(&crate::core::Scenario {
        cable_model,
        ..scenario
    });
    let path = (path_points(&samples, &robot), via_points(&trajectory));
    let status = samples.status[k];
    let sample = if status.is_feasible() {
        "feasible".to_owned()
    } else {
        format!(
            "{}: {}",
            status.kind(),
            status.describe(&task.winch_limits())
        )
    };
    Ok((assessment, path, (at, d, sample)))
}

#[cfg(test)]
mod tests {
    use super::parse_size;

    #[test]
    fn sizes_parse_or_fail_cleanly() {
        assert_eq!(parse_size("1280x720").ok(), Some([1280, 720]));
        assert_eq!(parse_size(" 64X48 ").ok(), Some([64, 48]));
        for bad in ["0x720", "1280", "axb", "1280x-1", "", "1280x720x3"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }
}
