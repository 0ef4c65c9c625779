//! `cdpr view` (and `cdpr` with no subcommand): the interactive viewer window.
//!
//! Loads the robot (`--robot`, a built-in name or a TOML file) or a whole scene file (`--scene`),
//! then hands the state to [`crate::app::run_viewer`]. Without a display it fails with one line
//! that points to `cdpr snapshot`, exit status 2.

use std::path::PathBuf;

use clap::Args;

use crate::app::{run_viewer, ViewerError};
use crate::core::model_file::DEFAULT_ROBOT;
use crate::ui::{load_scene, ViewerState};

use super::{CliError, CliResult};

/// Arguments of `cdpr view`.
#[derive(Debug, Clone, Args)]
pub struct ViewArgs {
    /// A built-in robot (seed8, seed6, ipanema2) or a robot TOML file.
    #[arg(long, default_value = DEFAULT_ROBOT, value_name = "NAME|FILE")]
    pub robot: String,
    /// A scene file saved by the viewer (robot, pose, load, method, limits, camera).
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
}

impl Default for ViewArgs {
    fn default() -> Self {
        Self {
            robot: DEFAULT_ROBOT.to_owned(),
            scene: None,
        }
    }
}

/// Opens the viewer.
pub fn run(args: &ViewArgs) -> CliResult {
    if !crate::app::display_available() {
        return Err(CliError::input(ViewerError::NoDisplay.to_string()));
    }
    let mut state = ViewerState::load(&args.robot)?;
    if let Some(path) = &args.scene {
        load_scene(&mut state, path).map_err(CliError::input)?;
        state.view.scene_path = path.display().to_string();
    }
    run_viewer(state).map_err(|e| match e {
        ViewerError::NoDisplay | ViewerError::Window(_) => CliError::input(e.to_string()),
        other => CliError::internal(other.to_string()),
    })
}
