//! The "tensions along a line" data: every cable's tension as the platform moves along x, y or z
//! through the current pose.
//!
//! [`SweepView::update`] runs the core's [`sweep()`] over the frame's extent along the chosen axis
//! ([`SWEEP_SAMPLES`] samples, the load of the inputs) and finds where feasibility changes. The
//! tensions are those of the method chosen in the panel: for `exact-qp` the core's sweep (the
//! same numbers as `cdpr sweep`), for any other method one [`assess_with`] per sample with that
//! method (so the plot and the results table agree), feasible where the verdict is. The
//! state calls it in its update step, only while the panel section is open ([`SweepView::open`])
//! and only when the robot, the inputs or the axis changed since the last sweep; the panel only
//! draws what it holds. The feasibility changes also go into the 3D scene as a layer.

use crate::core::workspace::{sweep, SweepSample};
use crate::core::{assess_with, Robot, TensionMethod, TensionSolver};

use super::inputs::Inputs;

/// Samples of a sweep.
pub const SWEEP_SAMPLES: usize = 41;

/// The tensions-along-a-line plot's state.
#[derive(Debug, Clone, Default)]
pub struct SweepView {
    /// The panel section is open (set by the panel each frame): only then does it sweep.
    pub open: bool,
    /// The swept axis: 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// The samples (empty before the first sweep or after a failure).
    pub samples: Vec<SweepSample>,
    /// Coordinates where feasibility changes (midway between neighbouring samples).
    pub changes: Vec<f64>,
    /// Why the last sweep failed, if it did.
    pub error: Option<String>,
    /// The swept range, m.
    pub range: (f64, f64),
    computed_for: Option<(u64, Inputs, usize)>,
    /// Sweeps done so far ([`SweepView::generation`]).
    sweeps: u64,
    /// The tension method of the samples (`None` before the first sweep).
    pub method: Option<TensionMethod>,
}

impl SweepView {
    /// Sweeps `robot` (limits and payload applied; the viewer's robot of `robot_generation`) along
    /// the axis through the pose of `inputs`, if any of them changed since the last sweep.
    /// Returns true when it swept.
    pub fn update(&mut self, robot: &Robot, inputs: &Inputs, robot_generation: u64) -> bool {
        let axis = self.axis.min(2);
        let key = (robot_generation, inputs.clone(), axis);
        if self.computed_for.as_ref() == Some(&key) {
            return false;
        }
        let (lo, hi) = robot.frame_bounds();
        let result = if inputs.method == TensionMethod::ExactQp {
            inputs.pose.to_pose().and_then(|pose| {
                sweep(
                    robot,
                    &pose,
                    axis,
                    lo[axis],
                    hi[axis],
                    SWEEP_SAMPLES,
                    inputs.workspace_wrench(),
                )
            })
        } else {
            sweep_assessed(robot, inputs, axis, [lo[axis], hi[axis]])
        };
        self.method = Some(inputs.method);
        self.axis = axis;
        self.range = (lo[axis], hi[axis]);
        self.sweeps += 1;
        match result {
            Ok(samples) => {
                self.changes = samples
                    .windows(2)
                    .filter(|w| w[0].feasible != w[1].feasible)
                    .map(|w| 0.5 * (w[0].coordinate + w[1].coordinate))
                    .collect();
                self.samples = samples;
                self.error = None;
            }
            Err(e) => {
                self.samples.clear();
                self.changes.clear();
                self.error = Some(e.to_string());
            }
        }
        self.computed_for = Some(key);
        true
    }

    /// The sweep's generation: changes whenever what it holds changes.
    pub fn generation(&self) -> u64 {
        self.sweeps
    }
}

/// The sweep with the inputs' own method: one assessment per sample (no grasp, no twist), the
/// tensions empty where the pose cannot be served (outside the frame, no kinematics).
fn sweep_assessed(
    robot: &Robot,
    inputs: &Inputs,
    axis: usize,
    [from, to]: [f64; 2],
) -> crate::core::Result<Vec<SweepSample>> {
    let mut solver = TensionSolver::new();
    let mut at = inputs.clone();
    at.grasp.enabled = false;
    (0..SWEEP_SAMPLES)
        .map(|k| {
            let c = from + (to - from) * k as f64 / (SWEEP_SAMPLES - 1) as f64;
            at.pose.position[axis] = c;
            let a = assess_with(&mut solver, &at.scenario(robot)?);
            let tensions = match &a.solution {
                Some(sol) if a.outside_frame.is_empty() => sol.tensions.clone(),
                _ => Vec::new(),
            };
            Ok(SweepSample {
                coordinate: c,
                tensions,
                feasible: a.verdict.is_ok(),
            })
        })
        .collect()
}
