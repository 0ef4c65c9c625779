//! What the viewer does with files and the session, as functions and methods of [`ViewerState`]:
//! saving and loading scene files (atomically), the unsaved-changes prompt and the requests it
//! guards, the file dialogs (native or egui) and what a chosen path does, and the autosave and
//! recent files. The data these act on (`Session`, `Store`, `DialogState`, `SceneFile`) lives in
//! its own modules, which import no state: the model does not depend on the actions.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::{Key, RichText};

use super::autosave::{AutosaveFile, Store, AUTOSAVE_INTERVAL};
use super::file_dialog::{
    egui_dialog_body, native_available, start_of, EguiDialog, Purpose, NATIVE_FAILED_WITHIN,
};
use super::inputs::Inputs;
use super::job::Job;
use super::scene_file::{SceneFile, SceneFileError};
use super::session::{Action, Answer, Edit, RECENT_MAX};
use super::state::ViewerState;
use super::style::BAD;
use crate::core::model_file::load_robot;

/// Why a scene file could not be loaded or saved: the file, and its cause.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read (missing, not a regular file, too large, not UTF-8).
    #[error(transparent)]
    Read(#[from] crate::core::Error),
    /// What the file holds (or would hold) is wrong.
    #[error("scene {}: {source}", .path.display())]
    Content {
        /// The scene file.
        path: PathBuf,
        /// What is wrong.
        #[source]
        source: SceneFileError,
    },
    /// Writing the file failed (the old file is kept).
    #[error(transparent)]
    Write(#[from] crate::atomic_file::FileError),
}

/// Saves the scene to the path in the field and says how it went.
pub fn save_action(s: &mut ViewerState) {
    let path = std::path::PathBuf::from(s.view.scene_path.trim());
    save_to(s, &path);
}

/// Saves the scene to `path`; on success the path becomes the scene file's, the state counts as
/// saved and the path goes to the recent files.
pub fn save_to(s: &mut ViewerState, path: &std::path::Path) {
    if path.as_os_str().is_empty() {
        s.say("type a scene file name (or use Save as…) to save", true);
        return;
    }
    match save_scene(s, path) {
        Ok(()) => {
            s.view.scene_path = path.display().to_string();
            s.session.document = Some(path.to_path_buf());
            s.mark_saved();
            s.remember_recent(path);
            s.say(format!("saved {}", path.display()), false);
        }
        Err(e) => s.say(e.to_string(), true),
    }
}

/// Loads the scene from the path in the field (after the unsaved-changes prompt when there are
/// unsaved changes); on failure the scene stays and the error shows.
pub fn load_action(s: &mut ViewerState) {
    let path = std::path::PathBuf::from(s.view.scene_path.trim());
    s.request(Action::LoadScene(path));
}

/// Saves the scene of `state` to `path` (atomically: [`crate::atomic_file::write_atomic`]).
pub fn save_scene(state: &ViewerState, path: &Path) -> Result<(), SceneError> {
    let text = SceneFile::from_state(state)
        .to_toml()
        .map_err(|source| SceneError::Content {
            path: path.to_path_buf(),
            source,
        })?;
    Ok(crate::atomic_file::write_atomic(path, text.as_bytes())?)
}

/// Loads the scene at `path` into `state`. On any error `state` is unchanged and the error says
/// which file and what is wrong. Returns what was computed for another robot and dropped (see
/// [`apply_scene`]).
pub fn load_scene(state: &mut ViewerState, path: &Path) -> Result<Vec<&'static str>, SceneError> {
    let text = crate::core::input_file::read_text(path, "scene file")?;
    let in_file = |source| SceneError::Content {
        path: path.to_path_buf(),
        source,
    };
    let file = SceneFile::from_toml(&text).map_err(in_file)?;
    apply_scene(state, &file, path.parent()).map_err(in_file)
}

/// Puts `file` (checked) into `state`: loads its robot (a built-in name, or a path tried as
/// written and then relative to `dir`) first, so that on an error `state` is unchanged. One undo
/// step; the camera is the file's. The computed results (the trajectory, its simulation, the
/// workspace study) stay when the scene's robot is the one loaded now (they say themselves when
/// the new inputs make them stale); for another robot they are dropped, and the names of those
/// that were there are returned for the message.
pub fn apply_scene(
    state: &mut ViewerState,
    file: &SceneFile,
    dir: Option<&Path>,
) -> Result<Vec<&'static str>, SceneFileError> {
    let robot = match load_robot(&file.robot) {
        Ok(r) => r,
        Err(first) => {
            let beside = dir.map(|d| d.join(&file.robot));
            match beside.as_deref().map(|p| load_robot(&p.to_string_lossy())) {
                Some(Ok(r)) => r,
                _ => {
                    return Err(SceneFileError::Robot {
                        robot: file.robot.clone(),
                        source: first,
                    })
                }
            }
        }
    };
    if let Some(c) = file
        .cable_limits
        .iter()
        .find(|c| c.cable > robot.n_cables())
    {
        return Err(SceneFileError::Value(format!(
            "cable_limits: cable {} does not exist (robot '{}' has {} cables)",
            c.cable,
            file.robot,
            robot.n_cables()
        )));
    }
    let mut dropped = Vec::new();
    if *state.robot_file == robot {
        state.robot_source = file.robot.clone();
        state.view.drag = None;
        // The scene's pose is what to see.
        state.motion.disengage();
    } else {
        for (held, what) in [
            (state.motion.plan.is_some(), "the trajectory"),
            (state.motion.simulation.is_some(), "the simulation"),
            (state.workspace.result.is_some(), "the workspace study"),
        ] {
            if held {
                dropped.push(what);
            }
        }
        state.replace_robot(std::sync::Arc::new(robot), &file.robot);
    }
    state.inputs = Inputs {
        pose: file.pose,
        wrench: file.wrench,
        method: file.method,
        limits: file.limits,
        cable_limits: file.cable_limits.clone(),
        twist: file.twist,
        grasp: file.grasp,
        cable_model: file.cable_model,
        // Scene files hold no obstacles: the room stays.
        room: state.inputs.room.clone(),
    };
    state.view.sag_exaggeration = file.sag_exaggeration;
    state.camera = file.camera();
    state.view.fit_pending = false;
    state.update();
    Ok(dropped)
}

/// "; dropped the trajectory and the simulation (computed for another robot)" for a load's
/// message, or nothing.
pub fn dropped_note(dropped: &[&str]) -> String {
    match dropped {
        [] => String::new(),
        [one] => format!("; dropped {one} (computed for another robot)"),
        [rest @ .., last] => format!(
            "; dropped {} and {last} (computed for another robot)",
            rest.join(", ")
        ),
    }
}

/// Opens a dialog for `purpose`, starting at the path typed in the panel.
pub fn open_dialog(s: &mut ViewerState, purpose: Purpose) {
    let current = match purpose {
        Purpose::OpenRobot => s.view.robot_path.clone(),
        _ => s.view.scene_path.clone(),
    };
    let (dir, name) = start_of(&current);
    let d = &mut s.session.dialog;
    if native_available() && !d.native_failed {
        let (dir2, name2) = (dir.clone(), name.clone());
        let asked = Job::spawn("file-dialog", move |_| {
            let started = Instant::now();
            let dialog = rfd::FileDialog::new()
                .set_title(purpose.title())
                .set_directory(&dir2)
                .add_filter("TOML", &["toml"]);
            let chosen = match purpose {
                Purpose::SaveSceneAs => dialog.set_file_name(&name2).save_file(),
                _ => dialog.pick_file(),
            };
            (chosen, started.elapsed())
        });
        if let Ok(job) = asked {
            d.native = Some((purpose, job));
            return;
        }
    }
    d.egui = Some(EguiDialog {
        purpose,
        dir,
        name,
        error: None,
    });
}

/// Acts on a chosen path: load (through the prompt), save, or open the robot (through the prompt).
pub fn apply_choice(s: &mut ViewerState, purpose: Purpose, path: PathBuf) {
    match purpose {
        Purpose::OpenScene => s.request(Action::LoadScene(path)),
        Purpose::SaveSceneAs => save_to(s, &path),
        Purpose::OpenRobot => {
            s.view.robot_path = path.display().to_string();
            s.request(Action::OpenRobot(path.display().to_string()));
        }
    }
}

/// Polls a native dialog and draws the egui one.
pub fn dialog_ui(ctx: &egui::Context, s: &mut ViewerState) {
    if let Some((purpose, job)) = &s.session.dialog.native {
        let purpose = *purpose;
        match job.poll() {
            Some(Ok((Some(path), _))) => {
                s.session.dialog.native = None;
                apply_choice(s, purpose, path);
            }
            Some(Ok((None, took))) => {
                s.session.dialog.native = None;
                if took < NATIVE_FAILED_WITHIN {
                    // No portal or zenity answered: the egui dialog, now and from now on.
                    s.session.dialog.native_failed = true;
                    open_dialog(s, purpose);
                }
            }
            Some(Err(_)) => {
                s.session.dialog.native = None;
                s.session.dialog.native_failed = true;
                open_dialog(s, purpose);
            }
            None => {
                ctx.request_repaint_after(Duration::from_millis(100));
            }
        }
    }
    let Some(mut d) = s.session.dialog.egui.take() else {
        return;
    };
    let mut open = true;
    let mut chosen = None;
    let mut cancel = ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape));
    egui::Window::new(d.purpose.title())
        .id(egui::Id::unique("cdpr_file_dialog"))
        .open(&mut open)
        .collapsible(false)
        .resizable(true)
        .pivot(egui::Align2::CENTER_CENTER)
        .default_pos(ctx.content_rect().center())
        .default_size([440.0, 360.0])
        .show(ctx, |ui| {
            chosen = egui_dialog_body(ui, &mut d);
            ui.horizontal(|ui| {
                if ui.button("Cancel").clicked() {
                    cancel = true;
                }
            });
        });
    if let Some(path) = chosen {
        apply_choice(s, d.purpose, path);
    } else if open && !cancel {
        s.session.dialog.egui = Some(d);
    }
}

impl ViewerState {
    /// The current robot and inputs, as an undo step.
    pub fn current_edit(&self) -> Edit {
        Edit {
            robot: self.robot_file.clone(),
            source: self.robot_source.clone(),
            inputs: self.inputs.clone(),
        }
    }

    /// True when the robot or an input differs from what was last saved or loaded.
    pub fn is_modified(&self) -> bool {
        self.session.saved.as_ref() != Some(&self.current_edit())
    }

    /// Records the current state as saved (after a save or a load).
    pub fn mark_saved(&mut self) {
        self.session.saved = Some(self.current_edit());
    }

    /// Where the prompt's Save writes: the scene file last saved or loaded, else the path typed
    /// in the panel.
    pub fn save_target(&self) -> PathBuf {
        self.session
            .document
            .clone()
            .unwrap_or_else(|| PathBuf::from(self.view.scene_path.trim()))
    }

    /// The window title: the scene file, the robot, and a mark when modified.
    pub fn title(&self) -> String {
        let file = self
            .session
            .document
            .as_ref()
            .map_or_else(|| "untitled".to_owned(), |p| p.display().to_string());
        let mark = if self.is_modified() {
            " — modified"
        } else {
            ""
        };
        format!("cdpr viewer — {file} [{}]{mark}", self.robot_file.name)
    }

    /// Asks for `action`: done at once when nothing is unsaved, otherwise the prompt opens.
    pub fn request(&mut self, action: Action) {
        if self.is_modified() {
            self.session.prompt = Some(action);
            self.session.prompt_error = None;
        } else {
            self.perform(action);
        }
    }

    /// Does `action` now, whatever is unsaved.
    pub fn perform(&mut self, action: Action) {
        self.session.prompt = None;
        self.session.prompt_error = None;
        match action {
            Action::Quit => self.session.quit = true,
            Action::LoadScene(path) => match load_scene(self, &path) {
                Ok(dropped) => {
                    self.view.scene_path = path.display().to_string();
                    self.session.document = Some(path.clone());
                    self.mark_saved();
                    self.remember_recent(&path);
                    let note = dropped_note(&dropped);
                    self.say(format!("loaded {}{note}", path.display()), false);
                }
                Err(e) => self.say(e.to_string(), true),
            },
            Action::OpenRobot(source) => {
                let _ = self.open_robot(&source);
            }
        }
    }

    /// Puts back an undo step: the robot (when it differs) and every input.
    pub fn restore_edit(&mut self, edit: Edit) {
        if !Arc::ptr_eq(&edit.robot, &self.robot_file) {
            self.replace_robot(edit.robot, &edit.source);
        }
        self.robot_source = edit.source;
        self.inputs = edit.inputs;
        self.view.drag = None;
    }

    /// Adds `path` to the front of the recent files (at most [`RECENT_MAX`]) and stores the list.
    pub fn remember_recent(&mut self, path: &std::path::Path) {
        let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        let recent = &mut self.session.recent;
        recent.retain(|p| *p != path);
        recent.insert(0, path);
        recent.truncate(RECENT_MAX);
        if let Some(store) = &self.session.store {
            if let Err(e) = store.write_recent(recent) {
                self.say(e.to_string(), true);
            }
        }
    }
}

/// The unsaved-changes prompt, when an action waits for it: save, discard or cancel.
pub fn prompt_ui(ctx: &egui::Context, s: &mut ViewerState) {
    let Some(action) = s.session.prompt.clone() else {
        return;
    };
    let mut answer: Option<Answer> = None;
    let key = |k: Key| ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, k));
    if key(Key::Escape) {
        answer = Some(Answer::Cancel);
    } else if key(Key::S) {
        answer = Some(Answer::Save);
    } else if key(Key::D) {
        answer = Some(Answer::Discard);
    }
    egui::Modal::new(egui::Id::unique("cdpr_unsaved_prompt")).show(ctx, |ui| {
        ui.set_width(360.0);
        ui.heading("Unsaved changes");
        ui.label(format!(
            "The scene has changes that are not saved in '{}'. Save them before {}?",
            s.save_target().display(),
            action.describe()
        ));
        if let Some(e) = &s.session.prompt_error {
            ui.label(RichText::new(e).color(BAD));
        }
        ui.add_space(6.0);
        ui.horizontal(|ui| {
            if ui.button("Save").on_hover_text("S").clicked() {
                answer = Some(Answer::Save);
            }
            // A robot switch carries the changes over (and Ctrl+Z takes it back): nothing is
            // thrown away then.
            let go_on = if matches!(action, Action::OpenRobot(_)) {
                "Don't save"
            } else {
                "Discard"
            };
            if ui.button(go_on).on_hover_text("D").clicked() {
                answer = Some(Answer::Discard);
            }
            if ui.button("Cancel").on_hover_text("Esc").clicked() {
                answer = Some(Answer::Cancel);
            }
        });
    });
    s.session.answer = match answer {
        None => s.session.answer,
        Some(Answer::Save) => Some("save"),
        Some(Answer::Discard) => Some("discard"),
        Some(Answer::Cancel) => Some("cancel"),
    };
    match answer {
        None => {}
        Some(Answer::Cancel) => {
            s.session.prompt = None;
            s.session.prompt_error = None;
        }
        Some(Answer::Discard) => {
            s.session.discarded = action == Action::Quit;
            s.perform(action);
        }
        Some(Answer::Save) => {
            let target = s.save_target();
            let overwrites = matches!(&action, Action::LoadScene(p)
                if crate::atomic_file::same_file(p, &target) || *p == target);
            if overwrites {
                // Saving there would overwrite the very file being loaded.
                s.session.prompt_error = Some(format!(
                    "saving to '{}' would overwrite the scene being loaded: use Save as… first, or Discard",
                    target.display()
                ));
                return;
            }
            save_to(s, &target);
            if s.is_modified() {
                // The save failed: say why in the prompt and keep asking.
                s.session.prompt_error = s.view.message.as_ref().map(|m| m.text.clone());
            } else {
                s.perform(action);
            }
        }
    }
}

impl ViewerState {
    /// What the autosave holds now: the current state, or after "discard" on quitting the state
    /// last saved (with nothing saved, [`ViewerState::autosave`] removes the autosave instead).
    fn autosave_file(&self) -> AutosaveFile {
        let (scene, modified) = match (&self.session.saved, self.session.discarded) {
            (Some(saved), true) => (
                SceneFile::from_parts(
                    &saved.source,
                    &saved.inputs,
                    self.view.sag_exaggeration,
                    &self.camera,
                ),
                false,
            ),
            _ => (SceneFile::from_state(self), self.is_modified()),
        };
        AutosaveFile {
            scene_path: self
                .session
                .document
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            modified,
            gizmo_scale: self.view.gizmo_scale,
            scene,
        }
    }

    /// Writes the autosave when it would differ from the last one written and, unless `now`, the
    /// last was written at least [`AUTOSAVE_INTERVAL`] ago. Returns true when it wrote; when it
    /// did not write only because the last write was too recent, [`Session::autosave_pending`]
    /// is set (the viewer asks for a frame after the interval). A failure is shown.
    ///
    /// [`Session::autosave_pending`]: super::session::Session::autosave_pending
    pub fn autosave(&mut self, now: bool) -> bool {
        let Some(store) = self.session.store.clone() else {
            return false;
        };
        if self.session.discarded && self.session.saved.is_none() {
            // Discarded, and nothing was ever saved: there is no state to come back to.
            let removed = std::fs::remove_file(store.autosave_path()).is_ok();
            self.session.autosaved = None;
            return removed;
        }
        let file = self.autosave_file();
        let Ok(text) = toml::to_string_pretty(&file) else {
            return false;
        };
        let due = match &self.session.autosaved {
            Some((last, _)) if *last == text => false,
            Some((_, at)) => now || at.elapsed() >= AUTOSAVE_INTERVAL,
            None => true,
        };
        self.session.autosave_pending = !due
            && self
                .session
                .autosaved
                .as_ref()
                .is_some_and(|(last, _)| *last != text);
        if !due {
            return false;
        }
        let result = store.write_autosave(&file);
        self.session.autosaved = Some((text, Instant::now()));
        match result {
            Ok(()) => true,
            Err(e) => {
                self.say(format!("autosave: {e}"), true);
                false
            }
        }
    }

    /// Uses `store` for the autosave and the recent files, and restores the autosave found there
    /// (when `restore`). A bad autosave is reported in the status and ignored. Returns true when
    /// a state was restored.
    pub fn use_store(&mut self, store: Store, restore: bool) -> bool {
        self.session.recent = store.read_recent();
        self.session.store = Some(store.clone());
        if !restore {
            return false;
        }
        let file = match store.read_autosave() {
            Ok(Some(f)) => f,
            Ok(None) => return false,
            Err(e) => {
                self.say(e.to_string(), true);
                return false;
            }
        };
        let base = Path::new(&file.scene_path).parent().map(Path::to_path_buf);
        match apply_scene(self, &file.scene, base.as_deref()) {
            Ok(_) => {
                self.view.gizmo_scale = super::gizmo::clamp_gizmo_scale(file.gizmo_scale);
                if !file.scene_path.is_empty() {
                    self.session.document = Some(PathBuf::from(&file.scene_path));
                    self.view.scene_path = file.scene_path;
                }
                self.history.reset(self.current_edit());
                if file.modified {
                    self.session.saved = None;
                } else {
                    self.mark_saved();
                }
                self.say(
                    format!(
                        "restored the last session from {}{}",
                        store.autosave_path().display(),
                        if file.modified {
                            " (with changes not saved yet)"
                        } else {
                            ""
                        }
                    ),
                    false,
                );
                true
            }
            Err(e) => {
                self.say(
                    format!(
                        "the autosave {} could not be restored ({e}); starting fresh",
                        store.autosave_path().display()
                    ),
                    true,
                );
                false
            }
        }
    }
}

impl SceneFile {
    /// The scene of `state`.
    pub fn from_state(state: &ViewerState) -> Self {
        Self::from_parts(
            &state.robot_source,
            &state.inputs,
            state.view.sag_exaggeration,
            &state.camera,
        )
    }
}
