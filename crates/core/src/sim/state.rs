//! The mutable state of a simulation: the rigid body (what the integrator advances) and the winches.
//!
//! The body's state is the pose of the platform origin and its twist, world frame. The rotation is
//! a unit quaternion `q` with `q̇ = ½ (0, ω) ⊗ q` for the world-frame angular velocity `ω`; the
//! integrator treats `q` as four numbers and normalises it after each step.

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector6};

use crate::dynamics::MotionState;
use crate::pose::Pose;

/// Pose and twist of the platform origin, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Platform origin, m.
    pub position: Vector3<f64>,
    /// `world_from_platform` rotation as a quaternion (unit after every step; stages may hold a
    /// slightly unnormalised one, which [`BodyState::pose`] normalises).
    pub orientation: Quaternion<f64>,
    /// Velocity of the platform origin, m/s.
    pub velocity: Vector3<f64>,
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3<f64>,
}

/// The time derivative of a [`BodyState`]: velocities and accelerations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyRate {
    /// `ṗ = v`, m/s.
    pub velocity: Vector3<f64>,
    /// `q̇ = ½ (0, ω) ⊗ q`.
    pub orientation: Quaternion<f64>,
    /// `v̇ = a`, m/s².
    pub acceleration: Vector3<f64>,
    /// `ω̇ = α`, rad/s².
    pub angular_acceleration: Vector3<f64>,
}

impl BodyState {
    /// At rest at `pose`.
    pub fn at_rest(pose: &Pose) -> Self {
        Self::moving(pose, &Vector3::zeros(), &Vector3::zeros())
    }

    /// At `pose`, moving with `velocity` and `angular_velocity`.
    pub fn moving(pose: &Pose, velocity: &Vector3<f64>, angular_velocity: &Vector3<f64>) -> Self {
        Self {
            position: pose.position,
            orientation: *pose.rotation.quaternion(),
            velocity: *velocity,
            angular_velocity: *angular_velocity,
        }
    }

    /// Where a planned motion is at one instant (its accelerations are not state).
    pub fn of_motion(m: &MotionState) -> Self {
        Self::moving(&m.pose, &m.velocity, &m.angular_velocity)
    }

    /// The pose (orientation normalised).
    pub fn pose(&self) -> Pose {
        Pose {
            position: self.position,
            rotation: UnitQuaternion::new_normalize(self.orientation),
        }
    }

    /// The twist `ξ = [v; ω]`.
    pub fn twist(&self) -> Vector6<f64> {
        let (v, w) = (self.velocity, self.angular_velocity);
        Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
    }

    /// Every number finite.
    pub fn is_finite(&self) -> bool {
        self.position.iter().all(|x| x.is_finite())
            && self.orientation.coords.iter().all(|x| x.is_finite())
            && self.velocity.iter().all(|x| x.is_finite())
            && self.angular_velocity.iter().all(|x| x.is_finite())
    }

    /// `self + h · rate` (an Euler stage; the orientation is left unnormalised).
    pub fn advanced(&self, rate: &BodyRate, h: f64) -> Self {
        Self {
            position: self.position + rate.velocity * h,
            orientation: self.orientation + rate.orientation * h,
            velocity: self.velocity + rate.acceleration * h,
            angular_velocity: self.angular_velocity + rate.angular_acceleration * h,
        }
    }

    /// The same state with a unit quaternion.
    pub fn normalised(mut self) -> Self {
        let n = self.orientation.norm();
        if n > 0.0 {
            self.orientation /= n;
        }
        self
    }
}

/// `½ (0, ω) ⊗ q`: the rate of the quaternion `q` turning with the world-frame angular velocity ω.
pub fn quaternion_rate(q: &Quaternion<f64>, angular_velocity: &Vector3<f64>) -> Quaternion<f64> {
    let w = Quaternion::from_imag(*angular_velocity);
    (w * q) * 0.5
}

impl BodyRate {
    /// `a·self + b·other` (for the weighted sum of Runge–Kutta stages).
    pub fn combine(&self, a: f64, other: &BodyRate, b: f64) -> BodyRate {
        BodyRate {
            velocity: self.velocity * a + other.velocity * b,
            orientation: self.orientation * a + other.orientation * b,
            acceleration: self.acceleration * a + other.acceleration * b,
            angular_acceleration: self.angular_acceleration * a + other.angular_acceleration * b,
        }
    }
}
