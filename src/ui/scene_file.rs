//! Scene files: the robot, pose, load, method, limits (and single cables' own limits, as
//! `[[cable_limits]]`), twist, grasp, cable model (with the sag exaggeration it is drawn with) and
//! camera as TOML.
//!
//! [`SceneFile`] is the serde form (`version = 1`; unknown keys are errors, so typos do not pass
//! silently). `SceneFile::from_state` (in [`super::file_actions`]) captures a viewer state; `save_scene` writes it to a
//! temporary file beside the destination and renames it over, so a reader never sees half a file.
//! [`super::file_actions::load_scene`] parses, checks every number is finite and in range, and loads the robot (a
//! built-in name, or a path, tried as written and then relative to the scene file) *before*
//! touching the state: any error is returned with the file name and the current scene stays.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::core::cable::CableModel;
use crate::core::input_file::TomlError;
use crate::core::tension::TensionMethod;
use crate::render::camera::Projection;
use crate::render::Camera;

use super::inputs::{
    CableLimitsInput, GraspInput, Inputs, LimitsInput, PoseInput, TwistInput, WrenchInput,
};

/// Why a scene could not be read, put into the viewer or written.
#[derive(Debug, thiserror::Error)]
pub enum SceneFileError {
    /// Not TOML, or not a scene's keys and types: where, and what.
    #[error("{0}")]
    Syntax(#[source] TomlError),
    /// A value a scene may not hold (not finite, out of range, a cable the robot lacks).
    #[error("{0}")]
    Value(String),
    /// The scene's robot could not be loaded.
    #[error("robot '{robot}': {source}")]
    Robot {
        /// The robot as the file names it.
        robot: String,
        /// Why it could not be loaded.
        #[source]
        source: crate::core::Error,
    },
    /// The scene could not be written as TOML.
    #[error("cannot write the scene as TOML: {0}")]
    Write(#[from] toml::ser::Error),
}

/// The sag exaggerations the panel offers and files may hold.
pub const SAG_EXAGGERATION: std::ops::RangeInclusive<f32> = 1.0..=100.0;

/// The version written and understood.
pub const SCENE_VERSION: u32 = 1;

/// The camera as stored.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraFile {
    /// Point looked at, m.
    pub target: [f32; 3],
    /// Degrees.
    pub azimuth_deg: f32,
    /// Degrees.
    pub elevation_deg: f32,
    /// m.
    pub distance: f32,
    /// Degrees.
    pub fov_y_deg: f32,
    /// An orthographic view (front, top, side…); absent in older files: perspective.
    #[serde(default)]
    pub orthographic: bool,
}

/// A scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Format version, 1.
    pub version: u32,
    /// Built-in robot name or a path to a robot TOML file.
    pub robot: String,
    /// Tension method name.
    pub method: TensionMethod,
    /// The pose.
    pub pose: PoseInput,
    /// The load.
    pub wrench: WrenchInput,
    /// The limits.
    pub limits: LimitsInput,
    /// Cables given their own limits (none in files written before they were saved).
    #[serde(default)]
    pub cable_limits: Vec<CableLimitsInput>,
    /// The twist for cable speeds.
    pub twist: TwistInput,
    /// The grasp.
    pub grasp: GraspInput,
    /// The cable model of the statics (`ideal` in files written before it was saved).
    #[serde(default)]
    pub cable_model: CableModel,
    /// How many times the catenary sag is drawn (1 in files written before it was saved).
    #[serde(default = "one")]
    pub sag_exaggeration: f32,
    /// The camera.
    pub camera: CameraFile,
}

fn one() -> f32 {
    1.0
}

impl SceneFile {
    /// The scene of a robot source, inputs, the sag exaggeration and a camera.
    pub fn from_parts(robot: &str, i: &Inputs, sag_exaggeration: f32, c: &Camera) -> Self {
        Self {
            version: SCENE_VERSION,
            robot: robot.to_owned(),
            method: i.method,
            pose: i.pose,
            wrench: i.wrench,
            limits: i.limits,
            cable_limits: i.cable_limits.clone(),
            twist: i.twist,
            grasp: i.grasp,
            cable_model: i.cable_model,
            sag_exaggeration,
            camera: CameraFile {
                target: c.target.to_array(),
                azimuth_deg: c.azimuth_deg,
                elevation_deg: c.elevation_deg,
                distance: c.distance,
                fov_y_deg: c.fov_y_deg,
                orthographic: c.projection == Projection::Orthographic,
            },
        }
    }

    /// The TOML text.
    pub fn to_toml(&self) -> Result<String, SceneFileError> {
        Ok(toml::to_string_pretty(self)?)
    }

    /// Parses TOML text and checks its numbers.
    pub fn from_toml(text: &str) -> Result<Self, SceneFileError> {
        let file: SceneFile =
            toml::from_str(text).map_err(|e| SceneFileError::Syntax(TomlError::new(text, e)))?;
        file.check()?;
        Ok(file)
    }

    /// An error naming the first bad value.
    pub fn check(&self) -> Result<(), SceneFileError> {
        let bad = SceneFileError::Value;
        if self.version != SCENE_VERSION {
            return Err(bad(format!(
                "version {} is not supported (this viewer reads version {SCENE_VERSION})",
                self.version
            )));
        }
        let finite = |what: &str, v: &[f64]| {
            if v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(bad(format!("{what} must be finite numbers, got {v:?}")))
            }
        };
        finite("pose.position", &self.pose.position)?;
        finite("pose.rpy_deg", &self.pose.rpy_deg)?;
        finite("wrench.force", &self.wrench.force)?;
        finite("wrench.moment", &self.wrench.moment)?;
        finite("twist.linear", &self.twist.linear)?;
        finite("twist.angular", &self.twist.angular)?;
        let g = &self.grasp;
        finite("grasp", &[g.object_mass, g.mu, g.gamma, g.squeeze])?;
        if self.wrench.payload_mass.is_nan() || self.wrench.payload_mass < 0.0 {
            return Err(bad(format!(
                "wrench.payload_mass must be >= 0 kg, got {}",
                self.wrench.payload_mass
            )));
        }
        let l = &self.limits;
        if !(l.min.is_finite() && l.min >= 0.0 && !l.max.is_nan() && l.max > l.min) {
            return Err(bad(format!(
                "limits must satisfy 0 <= min < max, got min {} max {}",
                l.min, l.max
            )));
        }
        for (k, c) in self.cable_limits.iter().enumerate() {
            if c.cable == 0 {
                return Err(bad(
                    "cable_limits: cables are numbered from 1, got cable 0".into()
                ));
            }
            if self.cable_limits[..k].iter().any(|d| d.cable == c.cable) {
                return Err(bad(format!(
                    "cable_limits: cable {} is listed twice; keep one",
                    c.cable
                )));
            }
            c.limits()
                .map_err(|e| bad(format!("cable_limits: cable {}: {e}", c.cable)))?;
        }
        if !SAG_EXAGGERATION.contains(&self.sag_exaggeration) {
            return Err(bad(format!(
                "sag_exaggeration must be a number from {} to {}, got {}",
                SAG_EXAGGERATION.start(),
                SAG_EXAGGERATION.end(),
                self.sag_exaggeration
            )));
        }
        let c = &self.camera;
        let cam = [c.azimuth_deg, c.elevation_deg, c.distance, c.fov_y_deg];
        if !(c.target.iter().chain(&cam).all(|x| x.is_finite()) && c.distance > 0.0) {
            return Err(bad(
                "camera values must be finite and the distance > 0".into()
            ));
        }
        Ok(())
    }

    /// The camera.
    pub fn camera(&self) -> Camera {
        let c = &self.camera;
        Camera {
            target: Vec3::from_array(c.target),
            azimuth_deg: c.azimuth_deg,
            elevation_deg: c
                .elevation_deg
                .clamp(-Camera::MAX_ELEVATION_DEG, Camera::MAX_ELEVATION_DEG),
            distance: c.distance,
            fov_y_deg: c.fov_y_deg.clamp(5.0, 120.0),
            projection: if c.orthographic {
                Projection::Orthographic
            } else {
                Projection::Perspective
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[allow(unused_imports)]
    use crate::ui::file_actions::*;
    #[allow(unused_imports)]
    use crate::ui::state::ViewerState;

    #[test]
    fn round_trip_keeps_everything() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("a.toml");
        let mut s = ViewerState::seed();
        s.inputs.pose.position = [0.3, -0.2, 1.1];
        s.inputs.pose.rpy_deg = [5.0, -3.0, 12.0];
        s.inputs.wrench.force = [10.0, 0.0, -5.0];
        s.inputs.method = TensionMethod::Barycentric;
        s.inputs.limits.override_model = true;
        s.inputs.limits.max = 2500.0;
        s.camera.azimuth_deg = 33.0;
        s.camera.projection = Projection::Orthographic;
        s.inputs.cable_model = CableModel::Catenary;
        s.view.sag_exaggeration = 12.5;
        s.inputs.set_own_limits(CableLimitsInput {
            cable: 5,
            min: 20.0,
            max: f64::INFINITY,
        });
        s.inputs.set_own_limits(CableLimitsInput {
            cable: 2,
            min: 50.0,
            max: 900.0,
        });
        save_scene(&s, &path).expect("save");
        let text = std::fs::read_to_string(&path).expect("read");
        assert!(text.contains("cable_model = \"catenary\""), "{text}");
        let mut t = ViewerState::load("seed6").expect("seed6");
        load_scene(&mut t, &path).expect("load");
        assert_eq!(t.robot_file.name, s.robot_file.name);
        assert_eq!(t.inputs, s.inputs);
        assert_eq!(t.camera, s.camera);
        assert_eq!(t.inputs.cable_model, CableModel::Catenary);
        assert_eq!(t.view.sag_exaggeration, 12.5);
        let own: Vec<(usize, f64, f64)> = t
            .inputs
            .cable_limits
            .iter()
            .map(|c| (c.cable, c.min, c.max))
            .collect();
        assert_eq!(own, [(2, 50.0, 900.0), (5, 20.0, f64::INFINITY)]);
        assert_eq!(t.assessment.robot.cables[1].limits.max, 900.0);
        assert_eq!(SceneFile::from_state(&t), SceneFile::from_state(&s));
        // A file written before the cable model and the cables' own limits were saved loads as
        // ideal cables drawn to scale, with none.
        let mut old: toml::Table = toml::from_str(&text).expect("toml");
        for key in ["cable_model", "sag_exaggeration", "cable_limits"] {
            assert!(old.remove(key).is_some(), "{key}");
        }
        let f = SceneFile::from_toml(&toml::to_string(&old).expect("toml")).expect("older file");
        assert!(f.cable_limits.is_empty());
        assert_eq!(
            (f.cable_model, f.sag_exaggeration),
            (CableModel::Ideal, 1.0)
        );
        // No temporary file is left behind.
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("dir")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn bad_files_keep_the_scene_and_say_why() {
        let dir = tempfile::tempdir().expect("tempdir");
        let mut s = ViewerState::seed();
        s.inputs.pose.position = [0.1, 0.1, 1.0];
        let before = s.inputs.clone();
        let good = SceneFile::from_state(&s).to_toml().expect("toml");
        // No cable has its own limits: the empty list goes, so tables of them can be added.
        assert!(good.contains("cable_limits = []\n"), "{good}");
        let good = good.replace("cable_limits = []\n", "");
        let own = |cable: usize, min: f64, max: f64| {
            format!("\n[[cable_limits]]\ncable = {cable}\nmin = {min:?}\nmax = {max:?}\n")
        };
        let cases = [
            ("garbage.toml", "this is [not toml".to_owned()),
            ("nan.toml", good.replace("distance = ", "distance = nan #")),
            (
                "robot.toml",
                good.replace("robot = \"seed8\"", "robot = \"no-such-robot\""),
            ),
            ("version.toml", good.replace("version = 1", "version = 7")),
            ("extra.toml", format!("{good}\nbogus = 1\n")),
            (
                "model.toml",
                good.replace("cable_model = \"ideal\"", "cable_model = \"rubber\""),
            ),
            (
                "sag.toml",
                good.replace("sag_exaggeration = 1.0", "sag_exaggeration = 0.0"),
            ),
            ("cable9.toml", format!("{good}{}", own(9, 0.0, 10.0))),
            ("cable0.toml", format!("{good}{}", own(0, 0.0, 10.0))),
            ("minmax.toml", format!("{good}{}", own(3, 500.0, 300.0))),
            ("negative.toml", format!("{good}{}", own(3, -5.0, 300.0))),
            (
                "twice.toml",
                format!("{good}{}{}", own(3, 5.0, 300.0), own(3, 5.0, 400.0)),
            ),
        ];
        for (name, text) in cases {
            let path = dir.path().join(name);
            std::fs::write(&path, text).expect("write");
            let err = load_scene(&mut s, &path).expect_err(name).to_string();
            assert!(err.contains(name), "{err}");
            // One line, for the status bar: toml's own message quotes the line with a caret.
            assert!(!err.contains('\n'), "{err}");
            if name.starts_with("cable") || name.ends_with("minmax.toml") || name == "twice.toml" {
                assert!(err.contains("cable_limits: cable"), "{err}");
            }
            assert_eq!(s.inputs, before, "{name}");
            assert_eq!(s.robot_file.name, "seed8");
        }
        let err = load_scene(&mut s, &dir.path().join("garbage.toml")).expect_err("garbage");
        assert!(
            matches!(
                &err,
                SceneError::Content {
                    source: SceneFileError::Syntax(e),
                    ..
                } if e.problem.at == Some((1, 6))
            ),
            "{err:?}"
        );
        let err = load_scene(&mut s, &dir.path().join("missing.toml")).expect_err("missing");
        assert!(matches!(err, SceneError::Read(_)), "{err:?}");
        assert!(err.to_string().contains("cannot read"), "{err}");
    }
}
