//! The Motion section's task file: the path field (right-aligned, so a long path shows the
//! file's name), *Load task* and *Save task*, and the loading itself: a task's robot, waypoints,
//! settings and obstacles put into the viewer's state.

use std::path::{Path, PathBuf};

use egui::Ui;

use crate::ui::motion::load_task;
use crate::ui::state::ViewerState;

/// Why a task file could not be loaded into the viewer: which file, and the cause.
#[derive(Debug, thiserror::Error)]
pub enum TaskFileError {
    /// The file could not be read, or it is not a valid task (the message names the file).
    #[error(transparent)]
    Read(crate::core::Error),
    /// The robot the task names could not be opened.
    #[error("task {}: could not open robot '{robot}': {source}", .path.display())]
    Robot {
        /// The task file.
        path: PathBuf,
        /// The robot as the task names it (resolved beside the file).
        robot: String,
        /// Why.
        #[source]
        source: crate::core::Error,
    },
    /// The task's obstacles are not valid.
    #[error("task {}: {source}", .path.display())]
    Room {
        /// The task file.
        path: PathBuf,
        /// Why.
        #[source]
        source: crate::core::Error,
    },
}

pub(super) fn task_file_ui(ui: &mut Ui, s: &mut ViewerState) {
    ui.horizontal(|ui| {
        let label = ui.label("task file");
        // Right-aligned: a long path shows its end, the file's name (the whole path on hover).
        let full = s.motion.task_path.clone();
        ui.add(
            egui::TextEdit::singleline(&mut s.motion.task_path)
                .desired_width(ui.available_width())
                .align(egui::Align2::RIGHT_CENTER),
        )
        .labelled_by(label.id)
        .on_hover_text(full);
    });
    ui.horizontal(|ui| {
        if ui.button("Load task").clicked() {
            load_task_action(s);
        }
        if ui.button("Save task").clicked() {
            let path = PathBuf::from(s.motion.task_path.trim());
            match s.motion.save_task(&path, &s.robot_source) {
                Ok(()) => s.say(format!("saved task {}", path.display()), false),
                Err(e) => s.say(format!("cannot save task {}: {e}", path.display()), true),
            }
        }
    });
}

/// Loads the task named in the field and says how it went ([`load_task_into`]).
pub fn load_task_action(s: &mut ViewerState) {
    let path = PathBuf::from(s.motion.task_path.trim());
    match load_task_into(s, &path) {
        Ok(n) => s.say(
            format!("loaded task {} ({n} waypoints)", path.display()),
            false,
        ),
        Err(e) => s.say(e.to_string(), true),
    }
}

/// Loads the task at `path`: its robot (when it names another one than the viewer's), its
/// waypoints and settings; returns the number of waypoints. On failure nothing changes.
pub fn load_task_into(s: &mut ViewerState, path: &Path) -> Result<usize, TaskFileError> {
    let task = load_task(path).map_err(TaskFileError::Read)?;
    if task.robot.is_some() {
        let source = task.robot_source(path.parent());
        if source != s.robot_source {
            s.open_robot(&source).map_err(|e| TaskFileError::Robot {
                path: path.to_path_buf(),
                robot: source.clone(),
                source: e,
            })?;
        }
    }
    let n = task.vias.len();
    // The task's obstacles join the room (an obstacles file given with it stays).
    let room = task
        .room_in(path.parent())
        .map_err(|e| TaskFileError::Room {
            path: path.to_path_buf(),
            source: e,
        })?;
    if !room.is_empty() {
        s.inputs.room.merge(room);
        s.update();
    }
    s.motion.task = task;
    s.motion.selected = None;
    s.motion.task_path = path.display().to_string();
    Ok(n)
}
