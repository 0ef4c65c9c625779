//! Real cables: pulleys at the exits, elastic stretch and sag.
//!
//! - [`pulley`]: the swivelling exit pulley (Pott's WireX, Bruckmann et al.): the true exit point
//!   (the tangent point), the free segment's direction and the winch length `r β + l_f`. It is part
//!   of the robot (`CableProperties::pulley`) and applies to every cable model: inverse kinematics
//!   takes it whenever a robot has one.
//! - [`elastic`]: straight cables that stretch: `L0 = l / (1 + τ/EA)`.
//! - [`catenary`]: Irvine's elastic catenary for one cable.
//! - [`sagging`]: the platform's statics with catenary cables.
//!
//! [`CableModel`] names the three models of the command line (`--cable-model`), and
//! [`model_statics`] adds what a model says to an ideal solve: nothing for `ideal`, the unstretched
//! lengths for `elastic`, the sagging statics for `catenary`.

pub mod catenary;
pub mod elastic;
pub mod pulley;
pub mod sagging;

use std::fmt;
use std::str::FromStr;

use nalgebra::Vector3;

use super::error::{Error, Result};
use super::kinematics::CableState;
use super::pose::Pose;
use super::robot::Robot;
use super::tension::{TensionMethod, TensionSolution};
use super::wrench::Wrench;

pub use catenary::{CableMaterial, Catenary};
pub use pulley::{pulley_path, Pulley, PulleyPath, PulleySide};
pub use sagging::{SaggingCable, SaggingOptions, SaggingSolver, SaggingStatics, SaggingStatus};

/// How cables are modelled in the statics (in files by its [`CableModel::name`]).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum CableModel {
    /// Massless, inextensible straight lines (the model so far).
    #[default]
    Ideal,
    /// Straight lines that stretch: the same tensions, and the unstretched lengths.
    Elastic,
    /// Elastic catenaries that sag under their own weight.
    Catenary,
}

impl CableModel {
    /// All models.
    pub const ALL: &'static [CableModel] =
        &[CableModel::Ideal, CableModel::Elastic, CableModel::Catenary];

    /// The name on the command line: `ideal`, `elastic`, `catenary`.
    pub fn name(self) -> &'static str {
        match self {
            CableModel::Ideal => "ideal",
            CableModel::Elastic => "elastic",
            CableModel::Catenary => "catenary",
        }
    }
}

impl fmt::Display for CableModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CableModel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "ideal" => Ok(CableModel::Ideal),
            "elastic" => Ok(CableModel::Elastic),
            "catenary" => Ok(CableModel::Catenary),
            other => Err(Error::Invalid(format!(
                "unknown cable model '{other}'; choose ideal, elastic or catenary"
            ))),
        }
    }
}

/// What a cable model adds to an ideal solve.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelStatics {
    /// The model.
    pub model: CableModel,
    /// Unstretched lengths, m (empty for `ideal`).
    pub unstretched_lengths: Vec<f64>,
    /// The sagging statics (`catenary` only).
    pub sagging: Option<SaggingStatics>,
}

/// The model's view of a solved state: `state` and `ideal` are the straight-cable IK and
/// tensions at `pose` for `wrench` with `method`.
pub fn model_statics(
    robot: &Robot,
    state: &CableState,
    pose: &Pose,
    wrench: &Wrench,
    method: TensionMethod,
    ideal: &TensionSolution,
    model: CableModel,
) -> ModelStatics {
    match model {
        CableModel::Ideal => ModelStatics {
            model,
            unstretched_lengths: Vec::new(),
            sagging: None,
        },
        CableModel::Elastic => ModelStatics {
            model,
            unstretched_lengths: elastic::unstretched_lengths(
                robot,
                &state.lengths,
                &ideal.tensions,
            ),
            sagging: None,
        },
        CableModel::Catenary => {
            let sag = SaggingSolver::new().solve(
                robot,
                state,
                &pose.position,
                &wrench.to_vector(),
                method,
                &ideal.tensions,
            );
            ModelStatics {
                model,
                unstretched_lengths: sag.unstretched_lengths.clone(),
                sagging: Some(sag),
            }
        }
    }
}

/// Points along each cable from its exit to the platform, world, m, for drawing: the catenary
/// (`n` points) where `statics` has one, else the straight free segment (2 points).
pub fn cable_curves(
    robot: &Robot,
    state: &CableState,
    statics: Option<&ModelStatics>,
    n: usize,
) -> Vec<Vec<Vector3<f64>>> {
    let sag = statics.and_then(|s| s.sagging.as_ref());
    (0..robot.n_cables())
        .map(|i| match sag.and_then(|s| s.cables.get(i)) {
            Some(c) => c.curve(n),
            None => vec![state.exit_point(robot, i), state.platform_points_world[i]],
        })
        .collect()
}
