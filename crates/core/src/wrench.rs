//! External wrenches on the platform.
//!
//! A [`Wrench`] `w = [f; m]` is the external force (N) and moment (N·m) acting on the platform,
//! world frame, moment about the platform origin `o`. Cables answer it: `J_invᵀ τ = w`. A 150 kg
//! load hanging at the origin is `w = [0, 0, −1470, 0, 0, 0]` (g = 9.8).

use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::error::Result;
use super::limits::{within_named, MAX_FORCE, MAX_MOMENT};
use super::pose::Pose;
use super::robot::Robot;

/// Force and moment on the platform, world frame, about the platform origin.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Wrench {
    /// Force, N.
    pub force: Vector3<f64>,
    /// Moment about the platform origin, N·m.
    pub moment: Vector3<f64>,
}

impl Wrench {
    /// No force, no moment.
    pub fn zero() -> Self {
        Self::default()
    }

    /// From `[fx, fy, fz, mx, my, mz]`, each checked to be finite and in range (forces within
    /// ±1e9 N, moments within ±1e13 N·m: see [`super::limits`]), so sums and residuals cannot
    /// overflow.
    pub fn from_array(w: [f64; 6]) -> Result<Self> {
        let names = ["fx", "fy", "fz", "mx", "my", "mz"];
        for (k, (name, v)) in names.iter().zip(w).enumerate() {
            let (max, unit) = if k < 3 {
                (MAX_FORCE, "N")
            } else {
                (MAX_MOMENT, "N·m")
            };
            within_named(v, max, unit, || format!("wrench {name}"))?;
        }
        Ok(Self {
            force: Vector3::new(w[0], w[1], w[2]),
            moment: Vector3::new(w[3], w[4], w[5]),
        })
    }

    /// As the 6-vector `[f; m]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.force.x,
            self.force.y,
            self.force.z,
            self.moment.x,
            self.moment.y,
            self.moment.z,
        )
    }

    /// As `[fx, fy, fz, mx, my, mz]`.
    pub fn to_array(&self) -> [f64; 6] {
        let v = self.to_vector();
        [v[0], v[1], v[2], v[3], v[4], v[5]]
    }

    /// A force `f` acting at the world-frame offset `r` from the platform origin.
    pub fn force_at(f: Vector3<f64>, r: Vector3<f64>) -> Self {
        Self {
            force: f,
            moment: r.cross(&f),
        }
    }
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force + o.force,
            moment: self.moment + o.moment,
        }
    }
}

/// The load rule, one for the command line, the viewer and Python: the weight of platform and
/// payload is part of the load when asked (`gravity = Some(true)`), not when refused
/// (`Some(false)`), and otherwise exactly when no external wrench is given: no load given = the
/// weight; a wrench alone = exactly that wrench.
pub fn weight_included(wrench_given: bool, gravity: Option<bool>) -> bool {
    gravity.unwrap_or(!wrench_given)
}

/// The weight of platform and payload at `pose`: the platform's at its centre of mass, the
/// payload's at the tool origin (gripper) or the platform origin, with the moments of both offsets.
pub fn gravity_wrench(robot: &Robot, pose: &Pose) -> Wrench {
    let g = robot.gravity;
    let platform = Wrench::force_at(
        g * robot.platform.mass,
        pose.rotation * robot.platform.center_of_mass,
    );
    let payload = Wrench::force_at(
        g * robot.payload_mass,
        pose.rotation * robot.payload_center(),
    );
    platform + payload
}
