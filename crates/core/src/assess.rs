//! One step from a scenario to everything the tools say about it: [`assess`].
//!
//! A [`Scenario`] is plain data: the robot as loaded, the pose, the load (an external wrench, and
//! whether the weight of platform and payload is added), the tension method, optional limit and
//! payload overrides, an optional twist (for cable speeds) and an optional grasp problem. It is a
//! plain struct with public fields, so later parts of the core (cable models, pulleys) can add
//! theirs. [`assess`] applies the overrides to the robot, runs inverse kinematics, the conditioning
//! of `J_inv`, the cable speeds, the tension distribution and the grasp, and judges the result in
//! one typed [`Verdict`] (worst first: failed, singular, outside the frame, infeasible, outside the
//! limits, the grasp slips, not feasible with sagging cables, feasible), each with its words ([`Verdict::text`]) and what to do about it
//! ([`Verdict::advice`]). The command line (`solve`, `snapshot`), the viewer and the tests all call
//! it; nothing else derives a verdict. It never panics and never returns NaN where a picture needs
//! numbers: a stage that cannot run leaves its results `None` and says why in the verdict.
//! With a cable model other than `ideal` ([`Scenario::cable_model`]) the assessment also holds what
//! the model adds ([`crate::cable::model_statics`]); for `catenary` a pose the straight
//! cables hold is judged by the sagging statics.

use std::fmt;

use nalgebra::Vector6;

use super::cable::{model_statics, CableModel, ModelStatics, SaggingStatus};
use super::error::Error;
use super::grasp::{solve_grasp, GraspRequest, GraspSolution};
use super::kinematics::{ik, outside_frame_text, points_outside_frame, CableState, Conditioning};
use super::pose::Pose;
use super::robot::{Robot, TensionLimits};
use super::room::{check, CollisionReport, Room};
use super::tension::{
    TensionMethod, TensionSolution, TensionSolver, TensionStatus, LIMIT_TOLERANCE,
};
use super::wrench::{gravity_wrench, Wrench};

/// Tension limits that replace the model's for every cable; `None` keeps the model's value.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LimitsOverride {
    /// Least tension for every cable, N.
    pub min: Option<f64>,
    /// Greatest tension for every cable, N (may be infinite).
    pub max: Option<f64>,
}

/// Everything one assessment depends on.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The robot as loaded (its own limits and payload).
    pub robot: Robot,
    /// The platform pose, `world_from_platform`.
    pub pose: Pose,
    /// External wrench on the platform besides gravity, world frame, about the platform origin.
    pub wrench: Wrench,
    /// Add the weight of platform and payload (with the moments of their offsets).
    pub gravity: bool,
    /// Payload mass that replaces the model's, kg.
    pub payload_mass: Option<f64>,
    /// The tension method.
    pub method: TensionMethod,
    /// Limits that replace the model's.
    pub limits: LimitsOverride,
    /// Limits of single cables, `(cable 1..N, limits)`: they replace the model's and the
    /// `limits` override for that cable (a cable clicked in the viewer and given its own).
    pub cable_limits: Vec<(usize, TensionLimits)>,
    /// A twist `[v; ω]` (world, m/s and rad/s) for the cable speeds.
    pub twist: Option<Vector6<f64>>,
    /// A grasp to solve (needs a robot with a gripper; ignored without one).
    pub grasp: Option<GraspRequest>,
    /// The cable model (`ideal`: the straight-cable statics alone). `elastic` adds the
    /// unstretched lengths; `catenary` the sagging statics, whose outcome decides the verdict.
    pub cable_model: CableModel,
    /// The obstacles around the robot and the clearance kept from them (empty: an empty room).
    pub room: Room,
}

impl Scenario {
    /// `robot` at `pose` with no load, the default method and the model's limits.
    pub fn new(robot: Robot, pose: Pose) -> Self {
        Self {
            robot,
            pose,
            wrench: Wrench::zero(),
            gravity: false,
            payload_mass: None,
            method: TensionMethod::DEFAULT,
            limits: LimitsOverride::default(),
            cable_limits: Vec::new(),
            twist: None,
            grasp: None,
            cable_model: CableModel::Ideal,
            room: Room::default(),
        }
    }
}

impl Scenario {
    /// The robot with the scenario's payload and limit overrides applied (what [`assess`]
    /// solves for), or why they cannot be.
    pub fn robot_with_overrides(&self) -> Result<Robot, Error> {
        effective_robot(self).map_err(|(stage, error)| match error {
            Error::Invalid(text) => Error::Invalid(format!("{stage}: {text}")),
            other => other,
        })
    }
}

/// The stage of [`assess`] that could not run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Applying the payload override.
    Payload,
    /// Applying the tension limits override.
    Limits,
    /// Inverse kinematics.
    Kinematics,
    /// The tension distribution.
    Tensions,
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stage::Payload => "payload",
            Stage::Limits => "tension limits",
            Stage::Kinematics => "inverse kinematics",
            Stage::Tensions => "tension distribution",
        })
    }
}

/// What the tools say about a scenario, worst first.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Verdict {
    /// A stage could not run at all (bad override, inverse kinematics failed).
    Failed {
        /// Which stage.
        stage: Stage,
        /// Why.
        error: Error,
    },
    /// `J_inv` has rank below 6: the cables cannot hold a general load here.
    Singular {
        /// The rank of `J_inv`.
        rank: usize,
    },
    /// These cable attachment points (1-based) are outside the frame's box.
    OutsideFrame {
        /// The cables whose platform points leave the box.
        cables: Vec<usize>,
        /// The words of the core's frame check (the box's extent).
        detail: String,
    },
    /// No tensions within the limits (the method found none, failed, or its choice is undefined).
    Infeasible {
        /// The solver's status.
        status: TensionStatus,
    },
    /// The method's tensions balance the load but these cables (1-based) are outside their limits.
    OutsideLimits {
        /// The cables.
        cables: Vec<usize>,
    },
    /// A simulated state (the viewer playing `core::sim`): the stretched cables' tensions leave
    /// the limits at these cables (1-based); a slack cable is below its minimum.
    SimulatedOutsideLimits {
        /// The cables.
        cables: Vec<usize>,
        /// Every cable slack at this sample alone, taut at the samples before and after it: a
        /// momentary event (a step in the winch references), not the robot's lasting state.
        momentary: bool,
    },
    /// A planned motion (the viewer showing a plan verified by simulation) whose simulation check
    /// failed: the robot's elastic cables and winches cannot follow it.
    PlanNotExecutable {
        /// Why, in words (the check's failure).
        why: String,
    },
    /// The cables hold the load, but the grasp asked for slips: the fingers' friction does not
    /// hold the object at the squeeze given.
    GraspSlips {
        /// The squeeze per finger asked for, N (`None`: the method's own forces).
        squeeze: Option<f64>,
        /// The least squeeze per finger that holds it, N (`None`: no squeeze does).
        min_squeeze: Option<f64>,
    },
    /// The straight-cable tensions hold, but with sagging cables (the catenary model) the
    /// statics do not: the sagging statics' status in words.
    SaggingInfeasible {
        /// What the sagging statics say.
        detail: String,
    },
    /// A cable or the body hits an obstacle, another cable or the platform (the first one in
    /// words; all of them in the assessment's `collisions`).
    Collision {
        /// The first collision, e.g. "cable 3 hits 'rack A' (-0.012 m)".
        first: String,
        /// How many there are.
        count: usize,
    },
    /// Tensions within every limit balance the load, the platform inside the frame.
    Feasible,
}

fn list(v: &[usize]) -> String {
    v.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

impl Verdict {
    /// True only for [`Verdict::Feasible`].
    pub fn is_ok(&self) -> bool {
        matches!(self, Verdict::Feasible)
    }

    /// A short word: feasible, grasp-slips, outside-limits, simulated-outside-limits,
    /// plan-not-executable, collision, infeasible, singular, outside-frame, failed.
    pub fn kind(&self) -> &'static str {
        match self {
            Verdict::Feasible => "feasible",
            Verdict::OutsideLimits { .. } => "outside-limits",
            Verdict::SimulatedOutsideLimits { .. } => "simulated-outside-limits",
            Verdict::PlanNotExecutable { .. } => "plan-not-executable",
            Verdict::Collision { .. } => "collision",
            Verdict::GraspSlips { .. } => "grasp-slips",
            Verdict::SaggingInfeasible { .. } => "sagging-infeasible",
            Verdict::Infeasible { .. } => "infeasible",
            Verdict::Singular { .. } => "singular",
            Verdict::OutsideFrame { .. } => "outside-frame",
            Verdict::Failed { .. } => "failed",
        }
    }

    /// One line saying what is the matter.
    pub fn text(&self) -> String {
        match self {
            Verdict::Feasible => "feasible: every tension within its limits".into(),
            Verdict::OutsideLimits { cables } => {
                format!("not feasible: cables {} outside their limits", list(cables))
            }
            Verdict::SimulatedOutsideLimits {
                cables,
                momentary: true,
            } => format!(
                "simulated: cables {} slack at this sample only (the samples before and after are taut: a momentary step in the winch references)",
                list(cables)
            ),
            Verdict::SimulatedOutsideLimits { cables, .. } => format!(
                "simulated: cables {} outside their limits (a slack cable is below its minimum)",
                list(cables)
            ),
            Verdict::PlanNotExecutable { why } => {
                format!("the plan failed its simulation check: {why}")
            }
            Verdict::Collision { first, count } => match count {
                1 => format!("collision: {first}"),
                n => format!("collision: {first} (and {} more)", n - 1),
            },
            Verdict::GraspSlips {
                squeeze,
                min_squeeze,
            } => {
                let at = squeeze.map_or_else(String::new, |s| format!(" at {s:.1} N per finger"));
                match min_squeeze {
                    Some(m) => format!(
                        "the grasp slips{at}: the object needs at least {m:.1} N per finger"
                    ),
                    None => format!("the grasp slips{at}: friction cannot hold the object"),
                }
            }
            Verdict::Infeasible {
                status: TensionStatus::Infeasible { reason },
            } => format!("infeasible: {reason}"),
            Verdict::Infeasible { status } => format!("infeasible: {status}"),
            Verdict::SaggingInfeasible { detail } => {
                format!("not feasible with sagging cables: {detail}")
            }
            Verdict::Singular { rank } => format!(
                "singular: J_inv has rank {rank} < 6; the cables cannot hold a general load here"
            ),
            Verdict::OutsideFrame { cables, .. } => format!(
                "outside the frame: attachment points {} are outside the frame's box",
                list(cables)
            ),
            Verdict::Failed { stage, error } => format!("cannot solve: {stage}: {error}"),
        }
    }

    /// What to do about it, one sentence.
    pub fn advice(&self) -> &'static str {
        match self {
            Verdict::Feasible => "nothing to do",
            Verdict::OutsideLimits { .. } => {
                "use a method that respects the limits (exact-qp), or reduce the load"
            }
            Verdict::SimulatedOutsideLimits { .. } => {
                "verify the plan by simulation, with the payload carried; or stiffer cables (EA)"
            }
            Verdict::PlanNotExecutable { .. } => {
                "stiffer cables (EA), a larger tracking tolerance, or lower winch limits to plan with"
            }
            Verdict::Collision { .. } => {
                "move the platform away from the obstacle, or plan around it (cdpr plan)"
            }
            Verdict::GraspSlips {
                min_squeeze: Some(_),
                ..
            } => "squeeze harder (at least the least squeeze), or raise the friction",
            Verdict::GraspSlips { .. } => "raise the friction coefficient μ or lighten the object",
            Verdict::Infeasible {
                status: TensionStatus::MethodFailed { .. },
            } => "this method is conservative: try exact-qp",
            Verdict::Infeasible { .. } => {
                "reduce the load, widen the limits, or move the platform towards the centre"
            }
            Verdict::SaggingInfeasible { .. } => {
                "raise the minimum tension (sagging cables go slack near 0 N), or move the platform"
            }
            Verdict::Singular { .. } => "move or turn the platform away from this configuration",
            Verdict::OutsideFrame { .. } => "move the platform back inside the frame",
            Verdict::Failed {
                stage: Stage::Payload,
                ..
            } => "give a payload mass of 0 kg or more",
            Verdict::Failed {
                stage: Stage::Limits,
                ..
            } => "give finite limits with the minimum below the maximum",
            Verdict::Failed { .. } => "choose another pose",
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text())
    }
}

/// The answer for a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    /// The robot with the overrides applied (the scenario's robot where they failed).
    pub robot: Robot,
    /// The pose.
    pub pose: Pose,
    /// The method.
    pub method: TensionMethod,
    /// The total external wrench used (with the weight when asked), world frame.
    pub wrench: Wrench,
    /// Inverse kinematics: lengths, unit vectors, `J_inv` (`None` when it failed).
    pub cables: Option<CableState>,
    /// The conditioning of `J_inv`.
    pub conditioning: Option<Conditioning>,
    /// Cable speeds for the scenario's twist, m/s (empty without a twist or kinematics).
    pub speeds: Vec<f64>,
    /// The tension distribution (`None` when kinematics failed).
    pub solution: Option<TensionSolution>,
    /// Cables (1-based) whose platform points are outside the frame's box.
    pub outside_frame: Vec<usize>,
    /// The grasp, or why it could not be solved; `None` when not asked or without a gripper.
    pub grasp: Option<Result<GraspSolution, Error>>,
    /// What the scenario's cable model adds (`None` for `ideal`).
    pub cable_statics: Option<ModelStatics>,
    /// The room the pose was checked in (the scenario's).
    pub room: Room,
    /// The collision check in the scenario's room (`None` in an empty room or without
    /// kinematics).
    pub collisions: Option<CollisionReport>,
    /// The judgement.
    pub verdict: Verdict,
}

impl Assessment {
    /// What to do about the verdict, for this pose: [`Verdict::advice`], except that tensions
    /// that cannot balance the load get no repeat of the reason's own advice ("lower the load or
    /// widen the limits") and no "towards the centre" where the platform is at the centre (within
    /// a tenth of the frame's half-width): there nothing is left to say but the reason.
    pub fn advice(&self) -> &'static str {
        if let Verdict::Infeasible {
            status: TensionStatus::Infeasible { .. },
        } = &self.verdict
        {
            let (lo, hi) = self.robot.frame_bounds();
            let centre = (lo + hi) / 2.0;
            let half = ((hi.x - lo.x).min(hi.y - lo.y) / 2.0).max(1e-9);
            let off = (self.pose.position.x - centre.x).hypot(self.pose.position.y - centre.y);
            return if off < 0.1 * half {
                ""
            } else {
                "or move the platform towards the centre of the frame, where the cables share the load best"
            };
        }
        self.verdict.advice()
    }

    /// `cond(J_inv)`, ∞ when singular; `None` without kinematics.
    pub fn condition_number(&self) -> Option<f64> {
        self.conditioning.map(|c| c.condition_number)
    }

    /// The tensions the tools show, N: under the catenary model, once the sagging statics
    /// converged with one force per cable, their larger end force per cable (what the limits and
    /// the verdict apply to); otherwise the tension solution's. `None` without a solution.
    pub fn tensions(&self) -> Option<&[f64]> {
        let sol = self.solution.as_ref()?;
        let sagging = self
            .cable_statics
            .as_ref()
            .and_then(|m| m.sagging.as_ref())
            .filter(|s| {
                s.status == SaggingStatus::Converged && s.tensions.len() == sol.tensions.len()
            });
        Some(sagging.map_or(sol.tensions.as_slice(), |s| s.tensions.as_slice()))
    }

    /// The cables outside their limits (1-based): those the method flagged, those beyond the
    /// limits by more than [`LIMIT_TOLERANCE`], and those with a non-finite tension.
    pub fn cables_outside_limits(&self) -> Vec<usize> {
        let Some(sol) = &self.solution else {
            return Vec::new();
        };
        let mut out = sol.cables_outside_limits(&self.robot, LIMIT_TOLERANCE);
        if let TensionStatus::OutsideLimits { cables } = &sol.status {
            out.extend(cables.iter().copied());
        }
        for (i, t) in sol.tensions.iter().enumerate() {
            if !t.is_finite() {
                out.push(i + 1);
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

/// Assesses `scenario` with a fresh tension solver.
pub fn assess(scenario: &Scenario) -> Assessment {
    assess_with(&mut TensionSolver::new(), scenario)
}

fn effective_robot(s: &Scenario) -> Result<Robot, (Stage, Error)> {
    let mut robot = s.robot.clone();
    if let Some(m) = s.payload_mass {
        if !(m.is_finite() && m >= 0.0) {
            return Err((
                Stage::Payload,
                Error::Invalid(format!(
                    "the payload mass must be a number >= 0 kg, got {m}"
                )),
            ));
        }
        robot.payload_mass = m;
    }
    let l = s.limits;
    if l.min.is_some() || l.max.is_some() {
        if let (Some(lo), Some(hi)) = (l.min, l.max) {
            TensionLimits::new(lo, hi).map_err(|e| (Stage::Limits, e))?;
        }
        robot
            .set_all_limits(l.min, l.max)
            .map_err(|e| (Stage::Limits, e))?;
    }
    let n = robot.n_cables();
    for &(number, limits) in &s.cable_limits {
        let bad = |text: String| (Stage::Limits, Error::Invalid(text));
        let cable = number
            .checked_sub(1)
            .and_then(|i| robot.cables.get_mut(i))
            .ok_or_else(|| bad(format!("cable {number} does not exist (the robot has {n})")))?;
        cable.limits = TensionLimits::new(limits.min, limits.max)
            .map_err(|e| bad(format!("cable {number}: {e}")))?;
    }
    Ok(robot)
}

/// Assesses `scenario` with `solver` (which keeps the set-up of its iterative methods between
/// calls: the viewer passes its one solver every frame).
pub fn assess_with(solver: &mut TensionSolver, scenario: &Scenario) -> Assessment {
    let pose = scenario.pose;
    let mut out = Assessment {
        robot: scenario.robot.clone(),
        pose,
        method: scenario.method,
        wrench: scenario.wrench,
        cables: None,
        conditioning: None,
        speeds: Vec::new(),
        solution: None,
        outside_frame: Vec::new(),
        grasp: None,
        cable_statics: None,
        room: scenario.room.clone(),
        collisions: None,
        verdict: Verdict::Feasible,
    };
    let robot = match effective_robot(scenario) {
        Ok(r) => r,
        Err((stage, error)) => {
            out.verdict = Verdict::Failed { stage, error };
            return out;
        }
    };
    if scenario.gravity {
        out.wrench = scenario.wrench + gravity_wrench(&robot, &pose);
    }
    out.outside_frame = points_outside_frame(&robot, &pose);
    out.robot = robot;
    let robot = &out.robot;
    let cables = match ik(robot, &pose) {
        Ok(c) => c,
        Err(error) => {
            out.verdict = Verdict::Failed {
                stage: Stage::Kinematics,
                error,
            };
            return out;
        }
    };
    out.conditioning = Some(cables.conditioning());
    if let Some(t) = &scenario.twist {
        out.speeds = cables.cable_speeds(t);
    }
    if let (Some(request), Some(_)) = (&scenario.grasp, robot.gripper) {
        out.grasp = Some(solve_grasp(robot, &pose, request));
    }
    let solution = match solver.solve(robot, &cables, &out.wrench, scenario.method) {
        Ok(s) => s,
        Err(error) => {
            out.cables = Some(cables);
            out.verdict = Verdict::Failed {
                stage: Stage::Tensions,
                error,
            };
            return out;
        }
    };
    out.verdict = match &solution.status {
        TensionStatus::Singular { rank } => Verdict::Singular { rank: *rank },
        _ if !out.outside_frame.is_empty() => Verdict::OutsideFrame {
            cables: out.outside_frame.clone(),
            detail: outside_frame_text(robot, &out.outside_frame),
        },
        TensionStatus::Feasible => {
            let bad = solution.cables_outside_limits(robot, LIMIT_TOLERANCE);
            if bad.is_empty() {
                Verdict::Feasible
            } else {
                Verdict::OutsideLimits { cables: bad }
            }
        }
        TensionStatus::OutsideLimits { cables } => Verdict::OutsideLimits {
            cables: cables.clone(),
        },
        status => Verdict::Infeasible {
            status: status.clone(),
        },
    };
    if !scenario.room.is_empty() {
        let report = check(robot, &pose, &cables, &scenario.room);
        // A collision outranks what the tensions say; a pose the kinematics or the frame refuse
        // keeps that verdict.
        let judged = !matches!(
            out.verdict,
            Verdict::Singular { .. } | Verdict::OutsideFrame { .. }
        );
        if let (true, Some(first)) = (judged, report.collisions.first()) {
            out.verdict = Verdict::Collision {
                first: first.describe(),
                count: report.collisions.len(),
            };
        }
        out.collisions = Some(report);
    }
    if let (Verdict::Feasible, Some(Ok(g))) = (&out.verdict, &out.grasp) {
        if !g.holds {
            out.verdict = Verdict::GraspSlips {
                squeeze: scenario.grasp.as_ref().and_then(|r| r.squeeze),
                min_squeeze: g.min_squeeze,
            };
        }
    }
    if scenario.cable_model != CableModel::Ideal {
        let statics = model_statics(
            robot,
            &cables,
            &pose,
            &out.wrench,
            scenario.method,
            &solution,
            scenario.cable_model,
        );
        // One verdict: with sagging cables their statics decide a pose the straight cables hold.
        if let (Verdict::Feasible, Some(sag)) = (&out.verdict, &statics.sagging) {
            if !sag.is_feasible() {
                out.verdict = Verdict::SaggingInfeasible {
                    detail: if sag.status == SaggingStatus::Converged {
                        sag.tension_status.to_string()
                    } else {
                        sag.status.to_string()
                    },
                };
            }
        }
        out.cable_statics = Some(statics);
    }
    out.cables = Some(cables);
    out.solution = Some(solution);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_file::load_robot;

    fn seed(position: [f64; 3]) -> Scenario {
        let robot = load_robot("seed8").expect("seed8");
        let pose = Pose::from_rpy_deg(position, [0.0; 3]).expect("pose");
        Scenario {
            gravity: true,
            ..Scenario::new(robot, pose)
        }
    }

    #[test]
    fn the_seed_home_pose_is_feasible_with_the_seed_numbers() {
        let a = assess(&seed([0.0, 0.0, 1.0]));
        assert_eq!(a.verdict, Verdict::Feasible);
        let t = &a.solution.as_ref().expect("solution").tensions;
        assert!((t[0] - 419.143).abs() < 1e-3, "{t:?}");
        assert!((t[1] - 399.342).abs() < 1e-3, "{t:?}");
        assert!((a.wrench.force.z + 1470.0).abs() < 1e-9);
        let q = &a.cables.as_ref().expect("ik").lengths;
        assert!((q[0] - 5.70263).abs() < 1e-5);
    }

    #[test]
    fn each_verdict_has_its_variant_words_and_advice() {
        // A huge sideways force: no tensions within the limits.
        let mut s = seed([0.0, 0.0, 1.0]);
        s.wrench = Wrench::from_array([50_000.0, 0.0, 0.0, 0.0, 0.0, 0.0]).expect("wrench");
        let a = assess(&s);
        assert!(
            matches!(a.verdict, Verdict::Infeasible { .. }),
            "{:?}",
            a.verdict
        );
        assert!(a.verdict.text().starts_with("infeasible: "));
        assert!(!a.verdict.text().starts_with("infeasible: infeasible"));
        // At the centre nothing is added to the reason (which already says "lower the load or
        // widen the limits"); away from it, only the move towards the centre.
        assert!(a
            .verdict
            .text()
            .contains("lower the load or widen the limits"));
        assert_eq!(a.advice(), "");
        s.pose = Pose::from_rpy_deg([1.5, 1.0, 1.0], [0.0; 3]).expect("pose");
        let off = assess(&s);
        assert!(matches!(off.verdict, Verdict::Infeasible { .. }));
        assert!(off
            .advice()
            .starts_with("or move the platform towards the centre"));
        assert!(!off.advice().contains("lower the load"));
        // The pseudo-inverse at a sideways load: cables outside their limits.
        s.wrench = Wrench::from_array([3000.0, 0.0, 0.0, 0.0, 0.0, 0.0]).expect("wrench");
        s.method = TensionMethod::Pinv;
        let a = assess(&s);
        let Verdict::OutsideLimits { cables } = &a.verdict else {
            panic!("{:?}", a.verdict)
        };
        assert!(!cables.is_empty());
        assert_eq!(&a.cables_outside_limits(), cables);
        assert!(a.verdict.advice().contains("exact-qp"));
        // Outside the frame: the platform points leave the box, the detail names the box.
        let a = assess(&seed([3.4, 0.0, 1.0]));
        let Verdict::OutsideFrame { cables, detail } = &a.verdict else {
            panic!("{:?}", a.verdict)
        };
        assert!(!cables.is_empty());
        assert!(detail.contains("outside the frame"), "{detail}");
        // Bad limits: the override fails, nothing else runs.
        let mut s = seed([0.0, 0.0, 1.0]);
        s.limits = LimitsOverride {
            min: Some(10.0),
            max: Some(5.0),
        };
        let a = assess(&s);
        assert!(matches!(
            a.verdict,
            Verdict::Failed {
                stage: Stage::Limits,
                ..
            }
        ));
        assert!(a.cables.is_none() && a.solution.is_none());
        assert!(a.verdict.text().contains("tension limits"));
        // A negative payload.
        let mut s = seed([0.0, 0.0, 1.0]);
        s.payload_mass = Some(-1.0);
        assert_eq!(assess(&s).verdict.kind(), "failed");
    }

    #[test]
    fn overrides_twist_and_grasp_are_applied() {
        let mut s = seed([0.0, 0.0, 1.0]);
        s.payload_mass = Some(50.0);
        s.limits = LimitsOverride {
            min: Some(10.0),
            max: Some(3000.0),
        };
        s.twist = Some(Vector6::new(0.1, 0.0, 0.0, 0.0, 0.0, 0.0));
        s.grasp = Some(GraspRequest {
            object_mass: 1.0,
            com_offset: nalgebra::Vector3::zeros(),
            mu: 1.0,
            gamma: 1.0,
            squeeze: Some(6.0),
            method: crate::grasp::GraspMethod::Socp,
        });
        let a = assess(&s);
        assert_eq!(a.robot.payload_mass, 50.0);
        assert!((a.wrench.force.z + 50.0 * 9.8).abs() < 1e-9);
        assert!(a.robot.cables.iter().all(|c| c.limits.min == 10.0));
        // A third of the seed's load: smaller tensions than its 399–419 N, and at least t_min.
        let t = &a.solution.as_ref().expect("solution").tensions;
        assert!(
            t.iter().all(|t| *t >= 10.0 - 1e-9 && *t < 399.0),
            "{t:?} {:?}",
            a.verdict
        );
        assert_eq!(a.speeds.len(), 8);
        assert!((a.speeds[0] - 0.06664).abs() < 1e-4, "{:?}", a.speeds);
        let g = a.grasp.as_ref().expect("asked").as_ref().expect("solved");
        assert!(g.holds);
        assert_eq!(a.verdict, Verdict::Feasible);
    }

    /// The tensions shown: the solution's with straight cables; with sagging cables the sagging
    /// statics' larger end forces (what the verdict judges), which differ from the ideal ones by
    /// the cables' weight.
    #[test]
    fn the_tensions_shown_are_the_sagging_ones_under_the_catenary_model() {
        let s = seed([0.0, 0.0, 1.0]);
        let ideal = assess(&s);
        let t = ideal.solution.as_ref().expect("solution").tensions.clone();
        assert_eq!(ideal.tensions(), Some(t.as_slice()));
        let cat = assess(&Scenario {
            cable_model: CableModel::Catenary,
            ..s
        });
        let sag = cat
            .cable_statics
            .as_ref()
            .and_then(|m| m.sagging.as_ref())
            .expect("sagging statics");
        assert_eq!(sag.status, SaggingStatus::Converged);
        assert_eq!(cat.tensions(), Some(sag.tensions.as_slice()));
        let shown = cat.tensions().expect("tensions");
        assert!(
            shown.iter().zip(&t).any(|(a, b)| (a - b).abs() > 1e-3),
            "{shown:?} {t:?}"
        );
        // Each is the larger of the two end forces.
        for (i, v) in shown.iter().enumerate() {
            let larger = sag.tensions_at_platform[i].max(sag.tensions_at_exit[i]);
            assert!((v - larger).abs() < 1e-9, "cable {}", i + 1);
        }
    }

    /// A cable's own limits replace the model's and the all-cable override for that cable only;
    /// the solver keeps the others as they were, and a bad pair or cable fails at the limits.
    #[test]
    fn one_cables_own_limits_apply_to_it_alone() {
        let mut s = seed([0.0, 0.0, 1.0]);
        s.limits = LimitsOverride {
            min: Some(10.0),
            max: Some(3000.0),
        };
        let base = assess(&s);
        let t3 = base.solution.as_ref().expect("solution").tensions[2];
        // Cable 3 must carry at least 100 N more than it does: the exact solver obeys.
        let own = TensionLimits::new(t3 + 100.0, 2000.0).expect("limits");
        s.cable_limits = vec![(3, own)];
        let a = assess(&s);
        assert_eq!(a.verdict, Verdict::Feasible);
        assert_eq!(a.robot.cables[2].limits, own);
        for (i, c) in a.robot.cables.iter().enumerate().filter(|(i, _)| *i != 2) {
            assert_eq!(
                (c.limits.min, c.limits.max),
                (10.0, 3000.0),
                "cable {}",
                i + 1
            );
        }
        let t = &a.solution.as_ref().expect("solution").tensions;
        assert!(t[2] >= t3 + 100.0 - 1e-6, "{t:?}");
        assert!(t.iter().all(|t| *t >= 10.0 - 1e-6), "{t:?}");
        // Still in equilibrium with the same load.
        let j = &a.cables.as_ref().expect("ik").jacobian;
        let w = j.transpose() * nalgebra::DVector::from_column_slice(t);
        assert!((w[2] - a.wrench.force.z).abs() < 1e-6, "{w}");
        for (cable_limits, words) in [
            (vec![(9, own)], "cable 9 does not exist (the robot has 8)"),
            (vec![(0, own)], "cable 0 does not exist"),
            (
                vec![(
                    2,
                    TensionLimits {
                        min: 500.0,
                        max: 300.0,
                    },
                )],
                "cable 2: the maximum tension (300 N) must not be below the minimum (500 N)",
            ),
        ] {
            s.cable_limits = cable_limits;
            let a = assess(&s);
            let Verdict::Failed {
                stage: Stage::Limits,
                error,
            } = &a.verdict
            else {
                panic!("{:?}", a.verdict)
            };
            assert!(error.to_string().contains(words), "{error}");
        }
    }

    #[test]
    fn a_slipping_grasp_is_the_verdict_when_the_cables_hold() {
        // 1 kg between two fingers with μ = 1: each finger must squeeze at least m g / (2 μ) =
        // 4.9 N (the seed's g = 9.8); 3 N slips, 6 N holds.
        let grasp = |squeeze| GraspRequest {
            object_mass: 1.0,
            com_offset: nalgebra::Vector3::zeros(),
            mu: 1.0,
            gamma: 1.0,
            squeeze: Some(squeeze),
            method: crate::grasp::GraspMethod::Socp,
        };
        let mut s = seed([0.0, 0.0, 1.0]);
        s.grasp = Some(grasp(3.0));
        let a = assess(&s);
        let Verdict::GraspSlips {
            squeeze: Some(sq),
            min_squeeze: Some(m),
        } = a.verdict
        else {
            panic!("{:?}", a.verdict)
        };
        assert_eq!(sq, 3.0);
        assert!((m - 4.9).abs() < 1e-3, "{m}");
        assert_eq!(a.verdict.kind(), "grasp-slips");
        assert!(
            a.verdict.text().contains("4.9 N per finger"),
            "{}",
            a.verdict
        );
        assert!(!a.verdict.is_ok());
        s.grasp = Some(grasp(6.0));
        assert_eq!(assess(&s).verdict, Verdict::Feasible);
        // Worse verdicts come first: outside the frame beats a slipping grasp.
        s.grasp = Some(grasp(3.0));
        s.pose = Pose::from_rpy_deg([3.4, 0.0, 1.0], [0.0; 3]).expect("pose");
        assert_eq!(assess(&s).verdict.kind(), "outside-frame");
    }
}
