//! Typed reports: the documents that `--json` prints and the Python package returns, one struct
//! per command, each field documented (the schema; `docs/reference.md` lists them).
//!
//! Reports are built from what the core computed ([`SolveReport::new`] from an assessment,
//! [`TrajectoryReport::new`] and [`SimulateReport::new`] from the runs of [`crate::request`])
//! and serialised with serde: numbers that are not finite (an unbounded limit, a singular
//! condition number) become `null`, `Option` fields `null` when absent unless documented as
//! omitted.

mod check;
mod plan;
mod simulate;
mod solve;
mod trajectory;

pub use check::{small_distance, CheckReport};
pub use plan::{PlanReport, Waypoint};
pub use simulate::{
    SimulateReport, SimulateSample, SlackReport, WinchCommandsReport, WinchLimitsReport,
};
pub use solve::{SaggingOutcome, SaggingReport, SolveReport};
pub use trajectory::{
    CollisionAt, SegmentReport, TimeOptimalSummary, TrajectoryReport, TrajectorySample,
};

/// A vector's three entries.
pub(crate) fn vec3(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}
