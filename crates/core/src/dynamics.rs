//! Rigid-body dynamics of the platform and its payload: the wrench the cables must balance in motion.
//!
//! The moving body is the platform (its mass, centre of mass and inertia from the robot file) plus
//! the payload, a mass at the tool origin (or the platform origin without a gripper) with an
//! optional inertia about its own centre. [`RigidBody::of_robot`] combines the two with the
//! parallel-axis theorem into one mass `m`, one centre of mass `c` (platform frame) and one inertia
//! `I_c` about `c` (platform axes).
//!
//! A motion is described at the platform origin `o`, in the world frame: velocity `v`, angular
//! velocity `ω`, acceleration `a`, angular acceleration `α` ([`MotionState`]). With the centre of
//! mass offset `r_c = R c` and the inertia in world axes `I = R I_c Rᵀ`, the centre of mass
//! accelerates with `a_c = a + α × r_c + ω × (ω × r_c)` and Newton–Euler about `o` gives the
//! inertial wrench
//!
//! ```text
//! f_inertia = m a_c
//! m_inertia = I α + ω × (I ω) + r_c × m a_c
//! ```
//!
//! (the rate of change of the body's momentum, written about the moving point `o`). The cables then
//! balance `w = w_gravity + w_applied − w_inertia` through `J_invᵀ τ = w`, with any tension method,
//! exactly as in statics; at rest `w_inertia = 0` and this is the static load. The same relation in
//! matrix form, `w_inertia = M [a; α] + b(ω)`, gives the forward dynamics used by the simulation:
//! [`RigidBody::mass_matrix`] and [`RigidBody::bias_wrench`].

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::pose::Pose;
use super::robot::Robot;
use super::wrench::Wrench;

/// Mass, centre of mass and inertia of the moving body (platform + payload).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Total mass, kg.
    pub mass: f64,
    /// Centre of mass, platform frame, m.
    pub center_of_mass: Vector3<f64>,
    /// Inertia about the centre of mass, platform axes, kg·m².
    pub inertia: Matrix3<f64>,
}

/// Where the platform is and how it moves, at the platform origin, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionState {
    /// `world_from_platform`.
    pub pose: Pose,
    /// Velocity of the platform origin, m/s.
    pub velocity: Vector3<f64>,
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3<f64>,
    /// Acceleration of the platform origin, m/s².
    pub acceleration: Vector3<f64>,
    /// Angular acceleration, rad/s².
    pub angular_acceleration: Vector3<f64>,
}

impl MotionState {
    /// The platform holding still at `pose`.
    pub fn at_rest(pose: Pose) -> Self {
        Self {
            pose,
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
        }
    }

    /// The twist `ξ = [v; ω]` (cable speeds are `J_inv ξ`).
    pub fn twist(&self) -> Vector6<f64> {
        stack(&self.velocity, &self.angular_velocity)
    }

    /// `[a; α]`.
    pub fn acceleration6(&self) -> Vector6<f64> {
        stack(&self.acceleration, &self.angular_acceleration)
    }
}

/// A planned motion that can be sampled at any time in `[0, duration]`: what the simulation
/// follows and the viewer plays. Trajectories implement it.
pub trait PlannedMotion {
    /// Length of the motion, s.
    fn duration(&self) -> f64;
    /// The planned state at time `t` (clamped to `[0, duration]`); at a breakpoint, the state
    /// just after it.
    fn state_at(&self, t: f64) -> MotionState;
    /// The times, in order, at which the planned acceleration may jump (default: none, a smooth
    /// motion). A simulation replaying the plan's tensions ends an integration step at each.
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }
}

fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// The skew-symmetric matrix `[r]×` with `[r]× x = r × x`.
pub fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// Inertia of a point mass `m` at offset `d` from the reference point: `m (|d|² I − d dᵀ)`.
fn point_inertia(m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
}

impl RigidBody {
    /// Platform plus payload of `robot`, combined about their common centre of mass.
    pub fn of_robot(robot: &Robot) -> Self {
        let p = &robot.platform;
        let parts = [
            (p.mass, p.center_of_mass, p.inertia),
            (
                robot.payload_mass,
                robot.payload_center(),
                robot.payload_inertia,
            ),
        ];
        Self::combine(&parts)
    }

    /// One body from parts `(mass, centre of mass, inertia about that centre)`, all in one frame.
    pub fn combine(parts: &[(f64, Vector3<f64>, Matrix3<f64>)]) -> Self {
        let mass: f64 = parts.iter().map(|(m, _, _)| m).sum();
        let center_of_mass = if mass > 0.0 {
            parts
                .iter()
                .fold(Vector3::zeros(), |acc, (m, c, _)| acc + c * *m)
                / mass
        } else {
            Vector3::zeros()
        };
        let inertia = parts.iter().fold(Matrix3::zeros(), |acc, (m, c, i)| {
            acc + i + point_inertia(*m, &(c - center_of_mass))
        });
        Self {
            mass,
            center_of_mass,
            inertia,
        }
    }

    /// Centre of mass offset from the platform origin in world axes, `r_c = R c`, m.
    pub fn com_offset(&self, pose: &Pose) -> Vector3<f64> {
        pose.rotation * self.center_of_mass
    }

    /// Inertia about the centre of mass in world axes, `R I_c Rᵀ`, kg·m².
    pub fn world_inertia(&self, pose: &Pose) -> Matrix3<f64> {
        let r = pose.rotation.to_rotation_matrix();
        r.matrix() * self.inertia * r.matrix().transpose()
    }

    /// The Newton–Euler inertial wrench about the platform origin, world frame (see the module doc).
    pub fn inertial_wrench(&self, state: &MotionState) -> Wrench {
        let r_c = self.com_offset(&state.pose);
        let inertia = self.world_inertia(&state.pose);
        let w = state.angular_velocity;
        let alpha = state.angular_acceleration;
        let a_c = state.acceleration + alpha.cross(&r_c) + w.cross(&w.cross(&r_c));
        let force = a_c * self.mass;
        Wrench {
            force,
            moment: inertia * alpha + w.cross(&(inertia * w)) + r_c.cross(&force),
        }
    }

    /// The 6×6 spatial mass matrix about the platform origin, world frame:
    /// `M = [[m I₃, −m [r_c]×], [m [r_c]×, I − m [r_c]×²]]`, so `w_inertia = M [a; α] + b(ω)`.
    /// Symmetric, and positive definite when the body has mass and a non-degenerate inertia.
    pub fn mass_matrix(&self, pose: &Pose) -> Matrix6<f64> {
        let m = self.mass;
        let s = skew(&self.com_offset(pose));
        let inertia = self.world_inertia(pose);
        let mut mm = Matrix6::zeros();
        mm.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        mm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s * m));
        mm.fixed_view_mut::<3, 3>(3, 0).copy_from(&(s * m));
        mm.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(inertia - s * s * m));
        mm
    }

    /// The velocity terms of the inertial wrench, `b(ω) = [m ω×(ω×r_c); ω×(Iω) + r_c × m ω×(ω×r_c)]`.
    pub fn bias_wrench(&self, pose: &Pose, angular_velocity: &Vector3<f64>) -> Wrench {
        let r_c = self.com_offset(pose);
        let inertia = self.world_inertia(pose);
        let w = angular_velocity;
        let centripetal = w.cross(&w.cross(&r_c)) * self.mass;
        Wrench {
            force: centripetal,
            moment: w.cross(&(inertia * w)) + r_c.cross(&centripetal),
        }
    }

    /// Linear momentum `m v_c` and angular momentum about the world origin
    /// `p_c × m v_c + I ω` of the body moving with `v` (at the platform origin) and `ω`.
    pub fn momentum(
        &self,
        pose: &Pose,
        velocity: &Vector3<f64>,
        angular_velocity: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let r_c = self.com_offset(pose);
        let linear = (velocity + angular_velocity.cross(&r_c)) * self.mass;
        let p_c = pose.position + r_c;
        let angular = p_c.cross(&linear) + self.world_inertia(pose) * angular_velocity;
        (linear, angular)
    }

    /// Kinetic energy `½ m |v_c|² + ½ ωᵀ I ω`, J.
    pub fn kinetic_energy(
        &self,
        pose: &Pose,
        velocity: &Vector3<f64>,
        angular_velocity: &Vector3<f64>,
    ) -> f64 {
        let v_c = velocity + angular_velocity.cross(&self.com_offset(pose));
        0.5 * self.mass * v_c.norm_squared()
            + 0.5 * angular_velocity.dot(&(self.world_inertia(pose) * angular_velocity))
    }

    /// The weight of the whole body at its centre of mass, as a wrench about the platform origin.
    /// Equal to [`super::wrench::gravity_wrench`] for the body of a robot.
    pub fn weight(&self, pose: &Pose, gravity: &Vector3<f64>) -> Wrench {
        Wrench::force_at(gravity * self.mass, self.com_offset(pose))
    }
}

/// The wrench the cables must balance in motion, `w = w_gravity + w_applied − w_inertia`
/// (world frame, about the platform origin); `J_invᵀ τ = w` then gives the tensions.
pub fn dynamic_wrench(
    body: &RigidBody,
    gravity: &Vector3<f64>,
    applied: &Wrench,
    state: &MotionState,
) -> Wrench {
    let weight = body.weight(&state.pose, gravity);
    let inertial = body.inertial_wrench(state);
    Wrench {
        force: weight.force + applied.force - inertial.force,
        moment: weight.moment + applied.moment - inertial.moment,
    }
}
