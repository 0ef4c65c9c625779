//! Work that is never lost: undo steps over everything the user set, the "modified" mark, and the
//! unsaved-changes prompt.
//!
//! An [`Edit`] is what one undo step restores: the robot (shared, so a step costs no copy of it),
//! where it came from, and every input. The viewer records the current edit in its
//! [`super::history::History`] once a frame, so a pose drag, a payload typed in, a robot switch or
//! a scene loaded are each one step. [`Session::saved`] is the edit last saved or loaded: the
//! state is modified while the current edit differs from it ([`ViewerState::is_modified`]), which
//! puts the mark in the window title ([`ViewerState::title`]). Quitting (window close, Ctrl+Q),
//! loading a scene and switching robot go through [`ViewerState::request`]: with unsaved changes
//! it opens the prompt ([`prompt_ui`]: save / discard / cancel, also the keys S, D and Esc)
//! instead of acting; [`Session::quit`] tells the host to close the window. The autosave
//! ([`super::autosave`]) and the file dialogs ([`super::file_dialog`]) hang off the same session.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use egui::{Key, RichText};

use crate::core::Robot;

use super::autosave::Store;
use super::file_dialog::DialogState;
use super::inputs::Inputs;
use super::panels::{save_to, BAD};
use super::scene_file::load_scene;
use super::state::ViewerState;

/// What one undo step restores: the robot, its source and every input.
#[derive(Debug, Clone)]
pub struct Edit {
    /// The robot as loaded.
    pub robot: Arc<Robot>,
    /// A built-in name or a path.
    pub source: String,
    /// Everything the user set.
    pub inputs: Inputs,
}

impl PartialEq for Edit {
    fn eq(&self, other: &Self) -> bool {
        (Arc::ptr_eq(&self.robot, &other.robot) || self.robot == other.robot)
            && self.source == other.source
            && self.inputs == other.inputs
    }
}

/// Something that would replace the current work.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Action {
    /// Close the viewer.
    Quit,
    /// Load this scene file.
    LoadScene(PathBuf),
    /// Switch to this robot (a built-in name or a path).
    OpenRobot(String),
}

impl Action {
    fn describe(&self) -> String {
        match self {
            Action::Quit => "quitting".into(),
            Action::LoadScene(p) => format!("loading {}", p.display()),
            Action::OpenRobot(r) => format!("switching to robot '{r}'"),
        }
    }
}

/// The session around the state: what was saved, the prompt, quitting, autosave, dialogs.
#[derive(Default)]
pub struct Session {
    /// The edit last saved or loaded (`None`: nothing saved since the work was restored).
    pub saved: Option<Edit>,
    /// The scene file last saved or loaded: the title names it and the prompt's Save writes it
    /// (`None`: untitled; the prompt then saves to the path typed in the panel).
    pub document: Option<PathBuf>,
    /// The action waiting for an answer to the unsaved-changes prompt.
    pub prompt: Option<Action>,
    /// Why the prompt's save failed, shown in it.
    pub prompt_error: Option<String>,
    /// The last answer to the prompt: `save`, `discard` or `cancel`.
    pub answer: Option<&'static str>,
    /// The host should close the window now.
    pub quit: bool,
    /// The user chose to discard the unsaved changes on quitting (the autosave then keeps the
    /// last saved state, not the discarded one).
    pub discarded: bool,
    /// Where the autosave and the recent files live (`None`: nowhere; tests).
    pub store: Option<Store>,
    /// Scene files saved or loaded, latest first.
    pub recent: Vec<PathBuf>,
    /// The autosave text last written, and when.
    pub(crate) autosaved: Option<(String, Instant)>,
    /// Something changed since the last autosave, which was too recent to write again.
    pub autosave_pending: bool,
    /// An open file dialog.
    pub dialog: DialogState,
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
                Ok(()) => {
                    self.view.scene_path = path.display().to_string();
                    self.session.document = Some(path.clone());
                    self.mark_saved();
                    self.remember_recent(&path);
                    self.say(format!("loaded {}", path.display()), false);
                }
                Err(e) => self.say(e, true),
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
                self.say(e, true);
            }
        }
    }
}

/// Most recent files kept.
pub const RECENT_MAX: usize = 8;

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

enum Answer {
    Save,
    Discard,
    Cancel,
}
