//! Requests: what a user asks the core to compute, as the command line and the Python package
//! both give it (numbers already read, choices by name), and the one way each is computed.
//!
//! - [`plan`]: the path settings shared by trajectories and simulations, laid over a task file;
//!   the robot a task names; the load rule.
//! - [`trajectory`]: plan and sample a trajectory ([`trajectory::compute`]).
//! - [`simulate`]: simulate a plan or a held pose ([`simulate::compute`]).
//! - [`planning`]: plan a motion among obstacles and time it ([`planning::compute`]).
//!
//! Their documents are in [`crate::report`]. Settings are named in messages as the command line
//! spells them (`--max-speed`); the Python keywords are the same names (`max_speed`).

pub mod plan;
pub mod planning;
pub mod simulate;
pub mod trajectory;
