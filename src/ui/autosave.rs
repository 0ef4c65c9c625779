//! The autosave and the recent files, in the user's configuration folder.
//!
//! [`Store::from_env`] picks the folder: `$CDPR_CONFIG_DIR` when set (tests and scripts point it
//! at a temporary folder), otherwise `cdpr` in the platform's configuration folder (the `dirs`
//! crate: `$XDG_CONFIG_HOME/cdpr`, else `~/.config/cdpr` on Linux; `~/Library/Application
//! Support/cdpr` on macOS; `%APPDATA%\cdpr` on Windows). It holds `autosave.toml` (the scene
//! file format of [`SceneFile`] under `[scene]`, with the scene path, whether it was saved and
//! the pose gizmo's size) and `recent.toml` (`files = [...]`, latest first). Both are written atomically
//! ([`crate::atomic_file::write_atomic`]). The viewer writes the autosave at most once a second
//! while something changed ([`crate::ui::ViewerState::autosave`]) and when it closes; the next start restores
//! it ([`crate::ui::ViewerState::use_store`]). A file that cannot be read is reported once, moved
//! aside to `autosave.toml.bad` (so nothing is lost) and ignored.

use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::scene_file::{SceneFile, SceneFileError};
use crate::core::input_file::TomlError;

/// The environment variable that names the configuration folder.
pub const CONFIG_DIR_VAR: &str = "CDPR_CONFIG_DIR";

/// Least time between two autosaves while the user works.
pub const AUTOSAVE_INTERVAL: Duration = Duration::from_secs(1);

/// The configuration folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Store {
    /// The folder (created when first written).
    pub dir: PathBuf,
}

/// Why the store could not be written.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The configuration folder could not be created.
    #[error("cannot create {}: {source}", .dir.display())]
    Folder {
        /// The folder.
        dir: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file could not be written as TOML.
    #[error("cannot write {what} as TOML: {source}")]
    Encode {
        /// "the autosave", "the recent files".
        what: &'static str,
        /// toml's error.
        #[source]
        source: toml::ser::Error,
    },
    /// Writing, syncing or renaming failed (the old file is kept).
    #[error(transparent)]
    Write(#[from] crate::atomic_file::FileError),
}

/// Why an autosave could not be used: what was wrong with it, and where it was moved.
#[derive(Debug, thiserror::Error)]
#[error(
    "the autosave {} could not be read ({cause}); starting fresh (it was {moved})",
    .path.display()
)]
pub struct UnreadableAutosave {
    /// The autosave.
    pub path: PathBuf,
    /// What was wrong.
    #[source]
    pub cause: AutosaveProblem,
    /// "moved to PATH", or why it could not be moved aside.
    pub moved: String,
}

/// What was wrong with an autosave.
#[derive(Debug, thiserror::Error)]
pub enum AutosaveProblem {
    /// It could not be read.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// It is not an autosave's TOML.
    #[error("{0}")]
    Syntax(#[source] TomlError),
    /// Its scene holds a value a scene may not.
    #[error("{0}")]
    Scene(#[from] SceneFileError),
}

/// `autosave.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutosaveFile {
    /// The scene file last saved or loaded (empty: untitled).
    pub scene_path: String,
    /// True when the state had changes not saved in `scene_path`.
    pub modified: bool,
    /// The pose gizmo's size, times its default (1 in autosaves written before it was kept).
    #[serde(default = "one")]
    pub gizmo_scale: f32,
    /// The state.
    pub scene: SceneFile,
}

fn one() -> f32 {
    1.0
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RecentFile {
    files: Vec<PathBuf>,
}

impl Store {
    /// The folder `dir`.
    pub fn at(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// `$CDPR_CONFIG_DIR`, or `cdpr` in the platform's configuration folder; `None` when there is
    /// neither.
    pub fn from_env() -> Option<Self> {
        match std::env::var_os(CONFIG_DIR_VAR) {
            Some(d) if !d.is_empty() => Some(Self::at(d)),
            _ => dirs::config_dir().map(|d| Self::at(d.join("cdpr"))),
        }
    }

    /// The autosave's path.
    pub fn autosave_path(&self) -> PathBuf {
        self.dir.join("autosave.toml")
    }

    fn recent_path(&self) -> PathBuf {
        self.dir.join("recent.toml")
    }

    fn write(&self, path: &Path, text: &str) -> Result<(), StoreError> {
        std::fs::create_dir_all(&self.dir).map_err(|source| StoreError::Folder {
            dir: self.dir.clone(),
            source,
        })?;
        Ok(crate::atomic_file::write_atomic(path, text.as_bytes())?)
    }

    /// Writes the autosave.
    pub fn write_autosave(&self, file: &AutosaveFile) -> Result<(), StoreError> {
        let text = toml::to_string_pretty(file).map_err(|source| StoreError::Encode {
            what: "the autosave",
            source,
        })?;
        self.write(&self.autosave_path(), &text)
    }

    /// The autosave: `Ok(None)` when there is none; an error (the file moved aside) when it cannot
    /// be read or checked.
    pub fn read_autosave(&self) -> Result<Option<AutosaveFile>, UnreadableAutosave> {
        let path = self.autosave_path();
        let parsed = match std::fs::read_to_string(&path) {
            Ok(text) => toml::from_str::<AutosaveFile>(&text)
                .map_err(|e| AutosaveProblem::Syntax(TomlError::new(&text, e)))
                .and_then(|f| f.scene.check().map(|()| f).map_err(AutosaveProblem::from)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => Err(e.into()),
        };
        parsed
            .map(Some)
            .map_err(|cause| self.set_aside(&path, cause))
    }

    fn set_aside(&self, path: &Path, cause: AutosaveProblem) -> UnreadableAutosave {
        let bad = path.with_extension("toml.bad");
        let moved = match std::fs::rename(path, &bad) {
            Ok(()) => format!("moved to {}", bad.display()),
            Err(e) => format!("could not be moved aside: {e}"),
        };
        UnreadableAutosave {
            path: path.to_path_buf(),
            cause,
            moved,
        }
    }

    /// The recent files (empty when there are none or the list cannot be read).
    pub fn read_recent(&self) -> Vec<PathBuf> {
        std::fs::read_to_string(self.recent_path())
            .ok()
            .and_then(|t| toml::from_str::<RecentFile>(&t).ok())
            .map(|r| r.files)
            .unwrap_or_default()
    }

    /// Writes the recent files.
    pub fn write_recent(&self, files: &[PathBuf]) -> Result<(), StoreError> {
        let text = toml::to_string_pretty(&RecentFile {
            files: files.to_vec(),
        })
        .map_err(|source| StoreError::Encode {
            what: "the recent files",
            source,
        })?;
        self.write(&self.recent_path(), &text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::TensionMethod;
    #[allow(unused_imports)]
    use crate::ui::file_actions::*;
    #[allow(unused_imports)]
    use crate::ui::state::ViewerState;

    #[test]
    fn the_autosave_restores_the_state_and_its_modified_mark() {
        let dir = tempfile::tempdir().expect("tempdir");
        let store = Store::at(dir.path().join("cfg"));
        let mut s = ViewerState::seed();
        s.use_store(store.clone(), true);
        s.inputs.pose.position = [0.5, -0.25, 1.5];
        s.inputs.method = TensionMethod::Barycentric;
        s.camera.azimuth_deg = 12.5;
        // A cable's own limits, the cable model and the sag drawn come back too.
        s.inputs
            .set_own_limits(super::super::inputs::CableLimitsInput {
                cable: 4,
                min: 25.0,
                max: 1500.0,
            });
        s.inputs.cable_model = crate::core::cable::CableModel::Catenary;
        s.view.sag_exaggeration = 8.0;
        s.view.gizmo_scale = 1.75;
        assert!(s.is_modified());
        assert!(s.autosave(true));
        // Nothing new: nothing written.
        assert!(!s.autosave(true));
        let mut t = ViewerState::load("seed6").expect("seed6");
        assert!(t.use_store(store.clone(), true));
        assert_eq!(t.robot_file.name, "seed8");
        assert_eq!(t.inputs, s.inputs);
        assert_eq!(
            t.inputs.own_limits(4).map(|c| (c.min, c.max)),
            Some((25.0, 1500.0))
        );
        assert_eq!(t.assessment.robot.cables[3].limits.min, 25.0);
        assert_eq!(t.view.sag_exaggeration, 8.0);
        assert_eq!(t.view.gizmo_scale, 1.75);
        assert_eq!(t.camera, s.camera);
        assert!(t.is_modified(), "unsaved work stays marked unsaved");
        assert_eq!(t.history.undo_len(), 0);
    }

    #[test]
    fn a_corrupt_autosave_is_reported_once_and_kept_aside() {
        let dir = tempfile::tempdir().expect("tempdir");
        let store = Store::at(dir.path());
        for text in ["this is [not toml", "scene_path = 1", ""] {
            std::fs::write(store.autosave_path(), text).expect("write");
            let mut s = ViewerState::seed();
            assert!(!s.use_store(store.clone(), true));
            let m = s.view.message.clone().expect("a message");
            assert!(m.is_error && m.text.contains("autosave"), "{m:?}");
            assert_eq!(s.robot_file.name, "seed8");
            assert!(!s.is_modified());
            assert!(dir.path().join("autosave.toml.bad").exists());
            // Set aside: the next start says nothing.
            let mut t = ViewerState::seed();
            assert!(!t.use_store(store.clone(), true));
            assert_eq!(t.view.message, None);
        }
    }

    #[test]
    fn discarding_on_quit_autosaves_the_saved_state() {
        let dir = tempfile::tempdir().expect("tempdir");
        let store = Store::at(dir.path());
        let mut s = ViewerState::seed();
        s.use_store(store.clone(), true);
        let saved = s.inputs.clone();
        s.inputs.wrench.payload_mass = 20.0;
        s.session.discarded = true;
        assert!(s.autosave(true));
        let mut t = ViewerState::seed();
        t.use_store(store.clone(), true);
        assert_eq!(t.inputs, saved);
        assert!(!t.is_modified());
        // Restored unsaved work that is then discarded: nothing saved, so nothing to restore.
        t.inputs.wrench.payload_mass = 30.0;
        t.autosave(true);
        let mut u = ViewerState::seed();
        u.use_store(store.clone(), true);
        assert!(u.is_modified() && u.session.saved.is_none());
        u.session.discarded = true;
        assert!(u.autosave(true));
        assert!(!store.autosave_path().exists());
    }

    #[test]
    fn recent_files_are_kept_latest_first_without_repeats() {
        let dir = tempfile::tempdir().expect("tempdir");
        let store = Store::at(dir.path());
        let mut s = ViewerState::seed();
        s.use_store(store.clone(), false);
        for name in ["a.toml", "b.toml", "a.toml"] {
            s.remember_recent(&dir.path().join(name));
        }
        let names: Vec<String> = store
            .read_recent()
            .iter()
            .map(|p| p.file_name().expect("name").to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["a.toml", "b.toml"]);
    }
}
