//! The "tensions along a line" data: every cable's tension as the platform moves along x, y or z
//! through the current pose.
//!
//! [`SweepView::update`] runs the core's [`sweep`] over the frame's extent along the chosen axis
//! ([`SWEEP_SAMPLES`] samples, the load of the inputs) and finds where feasibility changes. The
//! state calls it in its update step, only while the panel section is open ([`SweepView::open`])
//! and only when the robot, the inputs or the axis changed since the last sweep; the panel only
//! draws what it holds. The feasibility changes also go into the 3D scene as a layer.

use crate::core::workspace::{sweep, SweepSample};
use crate::core::Robot;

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
    /// Sweeps done so far (for tests: recomputed only when needed).
    pub sweeps: u64,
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
        let result = inputs.pose.to_pose().and_then(|pose| {
            sweep(
                robot,
                &pose,
                axis,
                lo[axis],
                hi[axis],
                SWEEP_SAMPLES,
                inputs.workspace_wrench(),
            )
        });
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
