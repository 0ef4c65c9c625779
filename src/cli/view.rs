//! `cdpr view` (and `cdpr` with no subcommand): the interactive viewer window.
//!
//! Loads the robot (`--robot`, a built-in name or a TOML file) or a whole scene file (`--scene`),
//! and a task file (`--task`: its waypoints and settings in the Motion section, computed at
//! once), then hands the state to [`crate::app::run_viewer`] with the window size (`--size`) and
//! where to write the frame statistics on exit (`--frame-stats`). Without `--robot` and `--scene`
//! it restores the last session from the autosave in the configuration folder
//! ([`crate::ui::autosave`]; `$CDPR_CONFIG_DIR` overrides where that is). Without a display it
//! fails with one line that points to `cdpr snapshot`, exit status 2.

use std::path::PathBuf;

use clap::Args;

use crate::app::{run_viewer, ViewerError, ViewerOptions};
use crate::core::model_file::DEFAULT_ROBOT;
use crate::ui::autosave::Store;
use crate::ui::{load_scene, ViewerState};

use super::{CliError, CliResult};

/// Arguments of `cdpr view`.
#[derive(Debug, Clone, Default, Args)]
pub struct ViewArgs {
    /// A built-in robot (seed8, seed6, ipanema2) or a robot TOML file (default: the last session
    /// from the autosave, else seed8).
    #[arg(long, value_name = "NAME|FILE")]
    pub robot: Option<String>,
    /// A scene file saved by the viewer (robot, pose, load, method, limits, camera).
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// A task file (waypoints and timing, as for `cdpr trajectory --task`): opens the Motion
    /// section with it and computes its trajectory.
    #[arg(long, value_name = "FILE.toml")]
    pub task: Option<PathBuf>,
    #[command(flatten)]
    pub room: super::args::RoomArg,
    /// Inner size of the window WIDTHxHEIGHT, logical pixels (default 1280x800).
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// On exit (window closed, Ctrl+Q, SIGINT, SIGTERM) write frame statistics to this JSON file:
    /// frames, p50_ms, p95_ms, max_ms, render_ms, ui_ms, solve_ms, adapter, the pose and camera,
    /// the motion timeline's time and whether it plays.
    #[arg(long, value_name = "FILE.json")]
    pub frame_stats: Option<PathBuf>,
}

/// The smallest window side the viewer opens, logical pixels.
const MIN_SIDE: u32 = 320;
/// The largest window side, logical pixels.
const MAX_SIDE: u32 = 16_384;

/// Opens the viewer.
pub fn run(args: &ViewArgs) -> CliResult {
    let size = args
        .size
        .as_deref()
        .map(super::snapshot::parse_size)
        .transpose()?;
    if let Some([w, h]) = size {
        if w.min(h) < MIN_SIDE || w.max(h) > MAX_SIDE {
            return Err(CliError::input(format!(
                "--size: {w}x{h} is outside {MIN_SIDE}..{MAX_SIDE} pixels a side"
            )));
        }
    }
    if let Some(path) = &args.frame_stats {
        if path.as_os_str().is_empty() || path.is_dir() {
            return Err(CliError::input(format!(
                "--frame-stats: '{}' is not a file name",
                path.display()
            )));
        }
        // Written on exit: say now, not after the session, that it cannot be.
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => std::path::Path::new("."),
        };
        if !dir.is_dir() {
            return Err(CliError::input(format!(
                "--frame-stats: the directory '{}' does not exist",
                dir.display()
            )));
        }
    }
    // The files first: a bad scene or task is the error to report, display or not.
    let mut state = ViewerState::load(args.robot.as_deref().unwrap_or(DEFAULT_ROBOT))?;
    if let Some(path) = &args.scene {
        load_scene(&mut state, path).map_err(|e| CliError::input(e.to_string()))?;
        state.view.scene_path = path.display().to_string();
        state.session.document = Some(path.clone());
        state.history.reset(state.current_edit());
        state.mark_saved();
    }
    let room = args.room.room()?;
    if let Some(path) = &args.task {
        crate::core::trajectory::Task::read(path)?;
    }
    if !crate::app::display_available() {
        return Err(CliError::input(ViewerError::NoDisplay.to_string()));
    }
    if let Some(store) = Store::from_env() {
        let restore = args.robot.is_none() && args.scene.is_none();
        state.use_store(store, restore);
    }
    if !room.is_empty() {
        state.inputs.room = room;
        state.update();
    }
    if let Some(path) = &args.task {
        crate::ui::motion_panel::load_task_into(&mut state, path)
            .map_err(|e| CliError::input(e.to_string()))?;
        state.motion.open_section = true;
        crate::ui::motion_panel::compute_action(&mut state);
    }
    let options = ViewerOptions {
        size,
        frame_stats: args.frame_stats.clone(),
    };
    run_viewer(state, options).map_err(|e| match e {
        ViewerError::NoDisplay | ViewerError::Window(_) | ViewerError::Io(_) => {
            CliError::input(e.to_string())
        }
        other => CliError::internal(other.to_string()),
    })
}
