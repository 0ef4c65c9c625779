//! The timeline's side of the motion state: the samples shown at the timeline's time, playback
//! (play, pause, the speed factor, the end), whether a result is stale, and what the state
//! assesses and draws instead of the panel's pose while the motion is shown: the sample's
//! scenario, the simulated tensions laid over it, the path and the simulation's ghost layers.

use nalgebra::UnitQuaternion;

use super::{sample_index, DisplayKey, MotionView, PlanOutcome, PlanResult, SimOutcome, Source};
use crate::core::tension::LIMIT_TOLERANCE;
use crate::core::trajectory::Samples;
use crate::core::{Assessment, PlannedMotion, Pose, Robot, Scenario, TensionStatus, Verdict};
use crate::render::path::PathLayer;
use crate::ui::inputs::PoseInput;

impl MotionView {
    /// The timed trajectory's samples, if one was computed.
    pub fn samples(&self) -> Option<&Samples> {
        match &self.plan {
            Some(PlanResult {
                outcome: PlanOutcome::Timed { samples, .. },
                ..
            }) => Some(samples),
            _ => None,
        }
    }

    /// The timeline's length, s: the trajectory's duration (0 without one).
    pub fn duration(&self) -> f64 {
        match &self.plan {
            Some(PlanResult {
                outcome: PlanOutcome::Timed { trajectory, .. },
                ..
            }) => trajectory.duration(),
            _ => 0.0,
        }
    }

    /// True when the trajectory was computed for another robot or other settings than these.
    pub fn plan_is_stale(&self, robot: &Robot) -> bool {
        self.plan.as_ref().is_some_and(|p| {
            self.planning_robot(robot)
                .map_or(true, |r| r != p.key.robot || self.task != p.key.task)
        })
    }

    /// True when the simulation was run with other settings than these.
    pub fn simulation_is_stale(&self) -> bool {
        self.simulation
            .as_ref()
            .is_some_and(|s| s.settings != self.sim)
    }

    /// Shows the timeline in the 3D view from now on (until the pose is edited), the panel's pose
    /// being `pose`.
    pub fn engage(&mut self, pose: &PoseInput) {
        if self.samples().is_some() && self.showing.is_none() {
            self.showing = Some(*pose);
            self.generation += 1;
        }
    }

    /// Shows the panel's pose again.
    pub fn disengage(&mut self) {
        if self.showing.take().is_some() {
            self.playing = false;
            self.generation += 1;
        }
    }

    /// True while the 3D view shows the timeline.
    pub fn showing(&self) -> bool {
        self.showing.is_some() && self.samples().is_some()
    }

    /// Starts or pauses playback (from the start when at the end).
    pub fn toggle_play(&mut self, pose: &PoseInput) {
        self.playing = !self.playing;
        if self.playing && self.time >= self.duration() {
            self.time = 0.0;
        }
        self.engage(pose);
    }

    /// Once a frame, before the state assesses: engages the timeline after a new result,
    /// disengages it when the panel's pose was edited, and advances a playing timeline to `now`
    /// (s, the UI's clock) at the speed factor, stopping at the end.
    pub fn tick(&mut self, now: f64, pose: &PoseInput) {
        if self.engage_pending {
            self.engage_pending = false;
            self.showing = None;
            self.engage(pose);
        }
        if self.showing.is_some_and(|p| p != *pose) {
            self.disengage();
        }
        let last = self.last_tick.replace(now);
        if !self.playing {
            return;
        }
        let step = last.map_or(0.0, |l| (now - l).clamp(0.0, 0.25));
        let d = self.duration();
        self.time = (self.time + step * self.speed).clamp(0.0, d);
        if self.time >= d {
            self.playing = false;
        }
    }

    /// The simulation being played, when the source is the simulation and it follows the
    /// current trajectory.
    pub fn played_simulation(&self) -> Option<&SimOutcome> {
        (self.source == Source::Simulation)
            .then_some(self.simulation.as_ref())
            .flatten()
            .filter(|s| s.plan_generation == self.plan_generation && !s.times.is_empty())
    }

    /// What the assessment shown now depends on, beyond the inputs: `None` when the pose is
    /// shown, else the results' generation, the source and the sample index.
    pub fn display_key(&self) -> DisplayKey {
        if !self.showing() {
            return None;
        }
        // The results' generation (a new plan or a new simulation of the same plan), not only
        // the plan's: a simulation run again at the same instant is another assessment.
        Some(match self.played_simulation() {
            Some(sim) => (
                self.generation,
                Source::Simulation,
                sample_index(&sim.times, self.time),
            ),
            None => (
                self.generation,
                Source::Plan,
                sample_index(&self.samples()?.times, self.time),
            ),
        })
    }

    /// The planned sample index at the timeline's time.
    pub fn plan_index(&self) -> Option<usize> {
        self.samples().map(|s| sample_index(&s.times, self.time))
    }

    /// The scenario the 3D view shows while the timeline is engaged: the planned sample at the
    /// timeline's time (its pose, its dynamic wrench, its twist for the cable speeds, the plan's
    /// robot and method), or, playing the simulation, the simulated pose at the simulation
    /// sample with the plan's wrench at that time. `None` when the pose is shown.
    pub fn scenario(&self) -> Option<Scenario> {
        let (_, source, k) = self.display_key()?;
        let plan = self.plan.as_ref()?;
        let samples = self.samples()?;
        let (pose, j) = match (source, self.played_simulation()) {
            (Source::Simulation, Some(sim)) => {
                let s = sim.result.samples.get(k)?;
                (s.state.pose(), sample_index(&samples.times, s.t))
            }
            _ => (samples.states.get(k)?.pose, k),
        };
        Some(Scenario {
            pose,
            ..samples.scenario_at(j, &plan.key.robot, plan.method)?
        })
    }

    /// Playing the simulation: replaces the assessment's tensions by the simulated ones (what
    /// the stretched cables carry), and judges those: cables outside their limits (a slack cable
    /// below its minimum) make the status "outside limits" and the verdict
    /// [`Verdict::SimulatedOutsideLimits`], whose advice is about the cables and the plan.
    ///
    /// Showing a plan whose simulation check failed: the verdict is
    /// [`Verdict::PlanNotExecutable`], never feasible.
    pub fn adjust(&self, assessment: &mut Assessment) {
        if let Some((_, Source::Plan, _)) = self.display_key() {
            if let Some(PlanResult {
                outcome: PlanOutcome::Timed { check: Some(c), .. },
                ..
            }) = &self.plan
            {
                if !c.passed && matches!(assessment.verdict, Verdict::Feasible) {
                    assessment.verdict = Verdict::PlanNotExecutable {
                        why: c.failure.clone().unwrap_or_default(),
                    };
                }
            }
            return;
        }
        let Some((_, Source::Simulation, k)) = self.display_key() else {
            return;
        };
        let (Some(sim), Some(sol)) = (self.played_simulation(), assessment.solution.as_mut())
        else {
            return;
        };
        let Some(s) = sim.result.samples.get(k) else {
            return;
        };
        if s.tensions.len() != sol.tensions.len() || !s.tensions.iter().all(|t| t.is_finite()) {
            return;
        }
        sol.tensions.clone_from(&s.tensions);
        let outside = sol.cables_outside_limits(&assessment.robot, LIMIT_TOLERANCE);
        if !outside.is_empty() {
            sol.status = TensionStatus::OutsideLimits {
                cables: outside.clone(),
            };
            if matches!(assessment.verdict, Verdict::Feasible) {
                let momentary = sim.result.momentary_slack(k);
                assessment.verdict = Verdict::SimulatedOutsideLimits {
                    cables: outside,
                    momentary,
                };
            }
        }
    }

    /// The layers' generation: changes whenever what [`MotionView::simulation_layers`] and [`MotionView::path_layer`] gives may change.
    pub fn layer_generation(&self) -> (u64, u64, bool, DisplayKey) {
        (
            self.generation,
            self.plan_generation,
            self.show_path,
            self.display_key(),
        )
    }

    /// The path layer (when shown and computed).
    pub fn path_layer(&self) -> Option<PathLayer<'_>> {
        match &self.plan {
            Some(PlanResult {
                outcome:
                    PlanOutcome::Timed {
                        path,
                        vias,
                        margin_scale,
                        ..
                    },
                ..
            }) if self.show_path => Some(PathLayer {
                points: path,
                vias,
                margin_scale: *margin_scale,
            }),
            _ => None,
        }
    }

    /// Playing the simulation: the planned pose at the simulation sample (the ghost) and, per
    /// cable, how much longer than its chord a slack cable is (m; 0 for a taut one).
    pub fn simulation_layers(&self) -> Option<(Pose, Vec<f64>)> {
        let Some((_, Source::Simulation, k)) = self.display_key() else {
            return None;
        };
        let s = self.played_simulation()?.result.samples.get(k)?;
        let [w, x, y, z] = s.planned_quaternion;
        let ghost = Pose {
            position: s.planned_position,
            rotation: UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
        };
        let slack = s
            .tensions
            .iter()
            .zip(s.lengths.iter().zip(&s.unstretched_lengths))
            .map(|(t, (l, l0))| {
                if *t > 0.0 {
                    0.0
                } else {
                    // A slack cable under force control has no unstretched length of its own:
                    // draw it a little longer than its chord.
                    (l0 - l).max(1e-3 * l)
                }
            })
            .collect();
        Some((ghost, slack))
    }
}
