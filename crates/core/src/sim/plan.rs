//! What the controllers follow: a planned motion and the inverse dynamics along it.
//!
//! A plan is any [`PlannedMotion`] (a trajectory, or [`Hold`]: one pose for a while) together with
//! the robot the plan assumes (its payload may differ from the one that really moves). At a time
//! `t`, [`Plan::at`] gives the planned state, the cable lengths at the planned pose, and the
//! inverse-dynamics tensions: `J_invᵀ τ = w_gravity + w_applied − w_inertia` solved by the tension
//! method within the cable limits.

use nalgebra::Vector3;

use crate::dynamics::{dynamic_wrench, MotionState, PlannedMotion, RigidBody};
use crate::error::Result;
use crate::kinematics::{CableState, PackedCables};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::tension::{TensionMethod, TensionSolver};
use crate::wrench::Wrench;

/// Holding one pose, at rest, for `duration` seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// The pose held.
    pub pose: Pose,
    /// How long, s.
    pub duration: f64,
}

impl PlannedMotion for Hold {
    fn duration(&self) -> f64 {
        self.duration
    }
    fn state_at(&self, _t: f64) -> MotionState {
        MotionState::at_rest(self.pose)
    }
}

/// The plan at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanPoint {
    /// Planned pose, twist and acceleration.
    pub state: MotionState,
    /// Cable lengths at the planned pose, m.
    pub lengths: Vec<f64>,
    /// Inverse-dynamics tensions, N.
    pub tensions: Vec<f64>,
    /// Whether the tension method found tensions within the limits.
    pub feasible: bool,
}

/// A planned motion with the robot it assumes, evaluated on demand (the last point is cached, so a
/// hold costs one solve).
pub struct Plan<'a> {
    /// The motion.
    pub motion: &'a dyn PlannedMotion,
    /// The robot the plan assumes (its payload).
    pub robot: Robot,
    /// Its platform + payload.
    pub body: RigidBody,
    /// The external wrench the plan assumes besides gravity.
    pub applied: Wrench,
    /// Tension method.
    pub method: TensionMethod,
    solver: TensionSolver,
    packed: PackedCables,
    cables: CableState,
    last: Option<PlanPoint>,
}

impl<'a> Plan<'a> {
    /// The plan of `motion` for `robot` with the tension `method`.
    pub fn new(
        motion: &'a dyn PlannedMotion,
        robot: &Robot,
        applied: Wrench,
        method: TensionMethod,
    ) -> Self {
        Self {
            motion,
            body: RigidBody::of_robot(robot),
            robot: robot.clone(),
            applied,
            method,
            solver: TensionSolver::new(),
            packed: PackedCables::new(robot),
            cables: CableState::with_capacity(robot.n_cables()),
            last: None,
        }
    }

    /// The plan at time `t`.
    pub fn at(&mut self, t: f64) -> Result<&PlanPoint> {
        let state = self.motion.state_at(t);
        let cached = matches!(&self.last, Some(p) if p.state == state);
        if !cached {
            let w = dynamic_wrench(&self.body, &self.robot.gravity, &self.applied, &state);
            self.packed.ik_into(&state.pose, &mut self.cables)?;
            let sol = self
                .solver
                .solve(&self.robot, &self.cables, &w, self.method)?;
            self.last = Some(PlanPoint {
                state,
                lengths: self.cables.lengths.clone(),
                feasible: sol.status.is_feasible(),
                tensions: sol.tensions,
            });
        }
        // Set just above when it was not cached.
        Ok(self.last.as_ref().expect("the plan point is set"))
    }

    /// Tensions that give the planned body the accelerations `acceleration`, `angular_acceleration`
    /// at the (actual) pose and twist of `state`: what computed torque asks of the cables. Also
    /// returns the cable lengths and speeds at that pose.
    pub fn tensions_for(
        &mut self,
        pose: &Pose,
        velocity: &Vector3<f64>,
        angular_velocity: &Vector3<f64>,
        acceleration: &Vector3<f64>,
        angular_acceleration: &Vector3<f64>,
    ) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        let state = MotionState {
            pose: *pose,
            velocity: *velocity,
            angular_velocity: *angular_velocity,
            acceleration: *acceleration,
            angular_acceleration: *angular_acceleration,
        };
        let w = dynamic_wrench(&self.body, &self.robot.gravity, &self.applied, &state);
        self.packed.ik_into(pose, &mut self.cables)?;
        let sol = self
            .solver
            .solve(&self.robot, &self.cables, &w, self.method)?;
        let speeds = self.cables.cable_speeds(&state.twist());
        Ok((sol.tensions, self.cables.lengths.clone(), speeds))
    }
}
