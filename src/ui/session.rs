//! Work that is never lost: undo steps over everything the user set, the "modified" mark, and the
//! unsaved-changes prompt.
//!
//! An [`Edit`] is what one undo step restores: the robot (shared, so a step costs no copy of it),
//! where it came from, and every input. The viewer records the current edit in its
//! [`super::history::History`] once a frame, so a pose drag, a payload typed in, a robot switch or
//! a scene loaded are each one step. [`Session::saved`] is the edit last saved or loaded: the
//! state is modified while the current edit differs from it ([`crate::ui::ViewerState::is_modified`]), which
//! puts the mark in the window title ([`crate::ui::ViewerState::title`]). Quitting (window close, Ctrl+Q),
//! loading a scene and switching robot go through [`crate::ui::ViewerState::request`]: with unsaved changes
//! it opens the prompt ([`super::file_actions::prompt_ui`]: save / discard / cancel, also the keys S, D and Esc)
//! instead of acting; [`Session::quit`] tells the host to close the window. The autosave
//! ([`super::autosave`]) and the file dialogs ([`super::file_dialog`]) hang off the same session.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use crate::core::Robot;

use super::autosave::Store;
use super::file_dialog::DialogState;
use super::inputs::Inputs;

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
    pub(super) fn describe(&self) -> String {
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

/// Most recent files kept.
pub const RECENT_MAX: usize = 8;

pub(super) enum Answer {
    Save,
    Discard,
    Cancel,
}
