//! What the user sets: the inputs of one assessment, as the panel, the gizmo and scene files edit
//! them.
//!
//! Plain numbers in interface units (degrees for angles), cheap to compare: the state compares
//! [`Inputs`] with those last assessed to know whether anything changed. Values are checked where
//! they come in (the panel clamps the pose into [`PoseInput::clamped`]'s box, scene files check
//! their numbers); [`Inputs::scenario`] turns them into the core's [`Scenario`]. This module
//! depends on no other part of the UI.

use glam::{Quat, Vec3};
use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

use crate::core::grasp::{GraspMethod, GraspRequest};
use crate::core::robot::TensionLimits;
use crate::core::workspace::WorkspaceWrench;
use crate::core::{LimitsOverride, Pose, Robot, Scenario, TensionMethod, Wrench};

use super::gizmo::GizmoPose;

/// Platform pose as the panel edits it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseInput {
    /// Position x, y, z, world, m.
    pub position: [f64; 3],
    /// Roll, pitch, yaw, degrees.
    pub rpy_deg: [f64; 3],
}

impl PoseInput {
    /// The robot's home pose (home position, level).
    pub fn home(robot: &Robot) -> Self {
        let h = robot.home_position;
        Self {
            position: [h.x, h.y, h.z],
            rpy_deg: [0.0; 3],
        }
    }

    /// The core pose, or why not.
    pub fn to_pose(&self) -> crate::core::Result<Pose> {
        Pose::from_rpy_deg(self.position, self.rpy_deg)
    }

    /// The gizmo's f32 form.
    pub fn to_gizmo(&self) -> Option<GizmoPose> {
        let pose = self.to_pose().ok()?;
        let q = pose.rotation;
        let p = GizmoPose {
            position: Vec3::new(
                self.position[0] as f32,
                self.position[1] as f32,
                self.position[2] as f32,
            ),
            rotation: Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize(),
        };
        (p.position.is_finite() && p.rotation.is_finite()).then_some(p)
    }

    /// From the gizmo's f32 form; `None` for anything non-finite.
    pub fn from_gizmo(g: &GizmoPose) -> Option<Self> {
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            f64::from(g.rotation.w),
            f64::from(g.rotation.x),
            f64::from(g.rotation.y),
            f64::from(g.rotation.z),
        ));
        let pose = Pose {
            position: Vector3::new(
                f64::from(g.position.x),
                f64::from(g.position.y),
                f64::from(g.position.z),
            ),
            rotation: q,
        };
        if !pose.is_finite() {
            return None;
        }
        // Round to µm and 1e-4° so the panel shows tidy numbers and undo compares exactly.
        let r = |v: f64, k: f64| (v * k).round() / k + 0.0;
        let [a, b, c] = pose.rpy_deg();
        Some(Self {
            position: [
                r(pose.position.x, 1e6),
                r(pose.position.y, 1e6),
                r(pose.position.z, 1e6),
            ],
            rpy_deg: [r(a, 1e4), r(b, 1e4), r(c, 1e4)],
        })
    }

    /// Replaces non-finite numbers by `fallback`'s; returns true when something was replaced.
    pub fn sanitise(&mut self, fallback: &PoseInput) -> bool {
        let mut bad = false;
        for k in 0..3 {
            if !self.position[k].is_finite() {
                self.position[k] = fallback.position[k];
                bad = true;
            }
            if !self.rpy_deg[k].is_finite() {
                self.rpy_deg[k] = fallback.rpy_deg[k];
                bad = true;
            }
        }
        bad
    }
}

/// The external load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WrenchInput {
    /// Payload mass, kg (replaces the model's).
    pub payload_mass: f64,
    /// Extra force on the platform, world, N.
    pub force: [f64; 3],
    /// Extra moment on the platform, world, N·m.
    pub moment: [f64; 3],
    /// Add the weight of platform and payload.
    pub gravity: bool,
}

/// Tension limits: the model's, or one pair for every cable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LimitsInput {
    /// Use `min` and `max` for every cable instead of the model's limits.
    pub override_model: bool,
    /// Least tension, N.
    pub min: f64,
    /// Greatest tension, N (∞: none).
    pub max: f64,
}

/// One cable's own tension limits (set by clicking the cable in the 3D view): they replace the
/// robot file's and the panel's *same limits for every cable* for this cable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableLimitsInput {
    /// The cable, 1..N.
    pub cable: usize,
    /// Least tension, N.
    pub min: f64,
    /// Greatest tension, N (∞: none).
    pub max: f64,
}

impl CableLimitsInput {
    /// The core's limits, or why these are not limits (negative, NaN, min above max).
    pub fn limits(&self) -> crate::core::Result<TensionLimits> {
        TensionLimits::new(self.min, self.max)
    }
}

/// The twist for which cable speeds are shown.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TwistInput {
    /// Linear velocity, world, m/s.
    pub linear: [f64; 3],
    /// Angular velocity, world, rad/s.
    pub angular: [f64; 3],
}

impl TwistInput {
    /// True when any component is non-zero (only then are cable speeds computed and shown).
    pub fn is_set(&self) -> bool {
        self.linear.iter().chain(&self.angular).any(|v| *v != 0.0)
    }
}

/// The grasp problem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GraspInput {
    /// Solve the grasp (needs a robot with a gripper).
    pub enabled: bool,
    /// Object mass, kg.
    pub object_mass: f64,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Torsional friction coefficient γ.
    pub gamma: f64,
    /// Squeeze force per finger, N.
    pub squeeze: f64,
    /// Method.
    pub method: GraspMethod,
}

/// Everything an assessment depends on (besides the robot).
#[derive(Debug, Clone, PartialEq)]
pub struct Inputs {
    /// The pose.
    pub pose: PoseInput,
    /// The load.
    pub wrench: WrenchInput,
    /// The tension method.
    pub method: TensionMethod,
    /// The limits.
    pub limits: LimitsInput,
    /// Cables given their own limits, by cable number (at most one entry a cable).
    pub cable_limits: Vec<CableLimitsInput>,
    /// The twist for cable speeds.
    pub twist: TwistInput,
    /// The grasp.
    pub grasp: GraspInput,
    /// The cable model of the statics (ideal, elastic, catenary).
    pub cable_model: crate::core::cable::CableModel,
    /// The room's obstacles and clearance (`--obstacles`, a task's `[[obstacle]]`): every pose is
    /// checked against them and the scene draws them.
    pub room: crate::core::room::Room,
}

impl Inputs {
    /// Cable `number`'s own limits, if it has them.
    pub fn own_limits(&self, number: usize) -> Option<CableLimitsInput> {
        self.cable_limits
            .iter()
            .find(|c| c.cable == number)
            .copied()
    }

    /// Gives cable `limits.cable` these limits (replacing its earlier ones), kept in cable order.
    pub fn set_own_limits(&mut self, limits: CableLimitsInput) {
        self.clear_own_limits(limits.cable);
        self.cable_limits.push(limits);
        self.cable_limits.sort_by_key(|c| c.cable);
    }

    /// Cable `number` goes back to the limits of the robot file or the panel.
    pub fn clear_own_limits(&mut self, number: usize) {
        self.cable_limits.retain(|c| c.cable != number);
    }
}

impl Inputs {
    /// Defaults for `robot`: home pose, its payload and limits, gravity on, exact-qp, no twist.
    pub fn for_robot(robot: &Robot) -> Self {
        let (min, max) = robot
            .cables
            .first()
            .map_or((0.0, 1000.0), |c| (c.limits.min, c.limits.max));
        let g = robot.gripper;
        Self {
            pose: PoseInput::home(robot),
            wrench: WrenchInput {
                payload_mass: robot.payload_mass,
                force: [0.0; 3],
                moment: [0.0; 3],
                gravity: true,
            },
            method: TensionMethod::DEFAULT,
            limits: LimitsInput {
                override_model: false,
                min,
                // The robot file's maximum, ∞ included: nothing invented.
                max,
            },
            cable_limits: Vec::new(),
            // No twist unless the user sets one: the speed column stays empty.
            twist: TwistInput {
                linear: [0.0; 3],
                angular: [0.0; 3],
            },
            grasp: GraspInput {
                enabled: g.is_some(),
                object_mass: 1.0,
                mu: g.map_or(0.5, |g| g.mu),
                gamma: g.map_or(0.01, |g| g.gamma),
                squeeze: 30.0,
                method: GraspMethod::Socp,
            },
            cable_model: crate::core::cable::CableModel::Ideal,
            room: crate::core::room::Room::default(),
        }
    }
}

impl Inputs {
    /// The inputs for `new` when switching to it from `old` with these inputs: every value the
    /// user changed from `old`'s default is kept where it still applies (load, method, limits set
    /// for every cable, a cable's own limits while `new` has that cable, twist, grasp, cable
    /// model); values left at `old`'s default take `new`'s. The pose goes
    /// to `new`'s home (a pose in one frame means nothing in another); the grasp stays enabled
    /// only on a robot with a gripper.
    pub fn carried_to(&self, old: &Robot, new: &Robot) -> Inputs {
        let was = Inputs::for_robot(old);
        let mut out = Inputs::for_robot(new);
        let keep = |mine: f64, old_default: f64, new_default: f64| {
            if mine == old_default {
                new_default
            } else {
                mine
            }
        };
        out.wrench = WrenchInput {
            payload_mass: keep(
                self.wrench.payload_mass,
                was.wrench.payload_mass,
                out.wrench.payload_mass,
            ),
            ..self.wrench
        };
        out.method = self.method;
        out.cable_model = self.cable_model;
        // The room is the building's, whichever robot stands in it.
        out.room = self.room.clone();
        if self.limits.override_model {
            out.limits = self.limits;
        }
        // A cable's own limits stay while the new robot has that cable.
        out.cable_limits = self
            .cable_limits
            .iter()
            .filter(|c| c.cable <= new.n_cables())
            .copied()
            .collect();
        out.twist = self.twist;
        let g = &self.grasp;
        out.grasp = GraspInput {
            enabled: new.gripper.is_some() && (g.enabled || old.gripper.is_none()),
            object_mass: g.object_mass,
            mu: keep(g.mu, was.grasp.mu, out.grasp.mu),
            gamma: keep(g.gamma, was.grasp.gamma, out.grasp.gamma),
            squeeze: g.squeeze,
            method: g.method,
        };
        out
    }
}

impl PoseInput {
    /// This pose with non-finite numbers replaced by `fallback`'s and the position clamped into
    /// the box `lo..hi` (m); the second value is true when a non-finite number was replaced.
    pub fn clamped(&self, fallback: &PoseInput, lo: Vec3, hi: Vec3) -> (PoseInput, bool) {
        let mut p = *self;
        let bad = p.sanitise(fallback);
        for k in 0..3 {
            p.position[k] = p.position[k].clamp(f64::from(lo[k]), f64::from(hi[k]));
        }
        (p, bad)
    }
}

impl Inputs {
    /// The external wrench besides gravity: the panel's force and moment.
    pub fn extra_wrench(&self) -> Wrench {
        Wrench {
            force: Vector3::from(self.wrench.force),
            moment: Vector3::from(self.wrench.moment),
        }
    }

    /// The load as the workspace and the sweep take it: the extra force and moment, plus the
    /// weight of platform and payload when gravity is on.
    pub fn workspace_wrench(&self) -> WorkspaceWrench {
        let extra = self.extra_wrench();
        if self.wrench.gravity {
            WorkspaceWrench::FixedPlusWeight(extra)
        } else {
            WorkspaceWrench::Fixed(extra)
        }
    }

    /// The core's scenario for `robot` (as loaded): the pose, the load, the method, the limits
    /// override, the payload, the twist and the grasp (when enabled). Fails only on a pose the
    /// core cannot make (non-finite numbers).
    pub fn scenario(&self, robot: &Robot) -> crate::core::Result<Scenario> {
        let pose = self.pose.to_pose()?;
        let t = &self.twist;
        let g = &self.grasp;
        Ok(Scenario {
            wrench: self.extra_wrench(),
            gravity: self.wrench.gravity,
            payload_mass: Some(self.wrench.payload_mass),
            method: self.method,
            limits: if self.limits.override_model {
                LimitsOverride {
                    min: Some(self.limits.min),
                    max: Some(self.limits.max),
                }
            } else {
                LimitsOverride::default()
            },
            // Checked by the core (a bad pair is the verdict, named at the editor's fields).
            cable_limits: self
                .cable_limits
                .iter()
                .map(|c| {
                    (
                        c.cable,
                        TensionLimits {
                            min: c.min,
                            max: c.max,
                        },
                    )
                })
                .collect(),
            twist: t.is_set().then(|| {
                Vector6::new(
                    t.linear[0],
                    t.linear[1],
                    t.linear[2],
                    t.angular[0],
                    t.angular[1],
                    t.angular[2],
                )
            }),
            grasp: g.enabled.then_some(GraspRequest {
                object_mass: g.object_mass,
                com_offset: Vector3::zeros(),
                mu: g.mu,
                gamma: g.gamma,
                squeeze: Some(g.squeeze),
                method: g.method,
            }),
            cable_model: self.cable_model,
            room: self.room.clone(),
            ..Scenario::new(robot.clone(), pose)
        })
    }
}
