//! The solver core: robot models, kinematics, statics, dynamics, trajectories, grasping and
//! workspace analysis.
//!
//! Plain Rust with nalgebra and clarabel: no GPU, window or UI crate is imported anywhere below
//! this crate (Cargo enforces it: `cargo tree -p cdpr-core -e normal`). Functions are pure and take
//! the types of this module; solvers report infeasibility as a status and keep errors for bad input.
//!
//! The everyday names are re-exported at the top and gathered in [`prelude`]; the modules hold
//! the rest. The seed robot at home, holding its 150 kg load:
//!
//! ```
//! use cdpr_core::prelude::*;
//!
//! let robot = load_robot("seed8")?; // a built-in name or a robot file
//! let pose = Pose::from_rpy_deg([0.0, 0.0, 1.0], [0.0, 0.0, 0.0])?;
//! let cables = ik(&robot, &pose)?;
//! assert!((cables.lengths[0] - 5.70263).abs() < 1e-5);
//! // The load rule: no wrench given, the weight of platform and payload.
//! let weight = gravity_wrench(&robot, &pose);
//! let solution = TensionSolver::new().solve(&robot, &cables, &weight, TensionMethod::Pinv)?;
//! assert!(solution.status.is_feasible());
//! assert!((solution.tensions[0] - 419.143).abs() < 1e-3);
//! # Ok::<(), cdpr_core::Error>(())
//! ```

pub mod assess;
pub mod cable;
pub mod conic;
pub mod dynamics;
pub mod error;
pub mod executable;
pub mod grasp;
pub mod input_file;
pub mod kinematics;
pub(crate) mod lanes;
pub mod limits;
pub mod lp;
pub mod model_file;
pub mod model_import;
pub mod model_json;
pub mod pose;
pub mod report;
pub mod request;
pub mod robot;
pub mod room;
pub mod sim;
pub mod stiffness;
pub mod tension;
pub mod trajectory;
pub mod workspace;
pub mod wrench;

pub use assess::{assess, assess_with, Assessment, LimitsOverride, Scenario, Stage, Verdict};
pub use dynamics::{dynamic_wrench, MotionState, PlannedMotion, RigidBody};
pub use error::{Error, Result};
pub use kinematics::{fk, ik, CableState, FkOptions, FkSolution};
pub use model_file::{builtin_robot, load_robot, robot_from_toml, robot_to_toml};
pub use pose::Pose;
pub use robot::{Cable, CableProperties, Gripper, Platform, Robot, TensionLimits};
pub use tension::{TensionMethod, TensionSolution, TensionSolver, TensionStatus};
pub use wrench::{gravity_wrench, weight_included, Wrench};

/// The names most programs use, to import at once (`use cdpr_core::prelude::*;`): robots and
/// poses, the kinematics, the tension solver, the one assessment step, tasks and the room.
pub mod prelude {
    pub use crate::assess::{assess, Assessment, Scenario, Verdict};
    pub use crate::error::{Error, Result};
    pub use crate::kinematics::{fk, ik, CableState, FkOptions};
    pub use crate::model_file::{builtin_robot, load_robot};
    pub use crate::pose::Pose;
    pub use crate::robot::Robot;
    pub use crate::room::Room;
    pub use crate::tension::{TensionMethod, TensionSolution, TensionSolver, TensionStatus};
    pub use crate::trajectory::{Task, TaskRun};
    pub use crate::wrench::{gravity_wrench, Wrench};
}
