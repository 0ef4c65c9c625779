//! The solver core: robot models, kinematics, statics, dynamics, trajectories, grasping and
//! workspace analysis.
//!
//! Plain Rust with nalgebra and clarabel: no GPU, window or UI crate is imported anywhere below
//! this crate (Cargo enforces it: `cargo tree -p cdpr-core -e normal`). Functions are pure and take
//! the types of this module; solvers report infeasibility as a status and keep errors for bad input.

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
