//! The `simulation_check` object of the trajectory and simulate reports: what simulating a plan
//! on the elastic cables showed ([`crate::executable::SimulationCheck`]).

use serde::Serialize;

use crate::executable::SimulationCheck;

/// What simulating the plan showed (keys of `simulation_check`).
#[derive(Debug, Clone, Serialize)]
pub struct CheckReport {
    /// Whether the last round met every criterion.
    pub passed: bool,
    /// Planning rounds taken (1 ... 6).
    pub rounds: usize,
    /// Times a cable went slack in the last round's simulation.
    pub slack_events: usize,
    /// Least simulated tension, N.
    pub min_tension: f64,
    /// Greatest simulated tension, N.
    pub max_tension: f64,
    /// Greatest distance of the platform from the plan, m.
    pub max_position_error: f64,
    /// Greatest winch command speed, m/s.
    pub max_winch_speed: f64,
    /// Greatest winch command acceleration, m/s².
    pub max_winch_accel: f64,
    /// Greatest winch command jerk, m/s³.
    pub max_winch_jerk: f64,
    /// Greatest rate of change of a planned tension, N/s.
    pub max_tension_rate: f64,
    /// The cables' axial stiffness EA, N.
    pub stiffness: f64,
    /// The cables' damping ratio.
    pub damping_ratio: f64,
    /// Width of the moving averages that smooth the timing, s.
    pub smoothing: f64,
    /// The rigid-cable time-optimal duration, s.
    pub rigid_duration: f64,
    /// The verified plan's duration, s.
    pub duration: f64,
    /// The failed criterion in words (`null` when passed).
    pub failure: Option<String>,
}

impl From<&SimulationCheck> for CheckReport {
    fn from(c: &SimulationCheck) -> Self {
        Self {
            passed: c.passed,
            rounds: c.rounds,
            slack_events: c.slack_events,
            min_tension: c.min_tension,
            max_tension: c.max_tension,
            max_position_error: c.max_position_error,
            max_winch_speed: c.max_winch_speed,
            max_winch_accel: c.max_winch_accel,
            max_winch_jerk: c.max_winch_jerk,
            max_tension_rate: c.max_tension_rate,
            stiffness: c.stiffness,
            damping_ratio: c.damping_ratio,
            smoothing: c.smoothing,
            rigid_duration: c.rigid_duration,
            duration: c.duration,
            failure: c.failure.clone(),
        }
    }
}

impl CheckReport {
    /// The check in words (one line).
    pub fn line(&self) -> String {
        let verdict = if self.passed {
            format!(
                "passed in {} round{}",
                self.rounds,
                if self.rounds == 1 { "" } else { "s" }
            )
        } else {
            format!(
                "NOT passed after {} rounds: {}",
                self.rounds,
                self.failure.as_deref().unwrap_or("")
            )
        };
        format!(
            "simulation check (EA {:.3e} N, damping ratio {}, lengths control): {verdict}; {:.4} s ({:.3}x the rigid {:.4} s, smoothing {:.1} ms); tracking {:.3} mm, tensions {:.1} … {:.1} N, {} slack events; winch commands {:.3} m/s, {:.3} m/s², {:.0} m/s³; tension rate {:.0} N/s",
            self.stiffness,
            self.damping_ratio,
            self.duration,
            self.duration / self.rigid_duration,
            self.rigid_duration,
            self.smoothing * 1e3,
            self.max_position_error * 1e3,
            self.min_tension,
            self.max_tension,
            self.slack_events,
            self.max_winch_speed,
            self.max_winch_accel,
            self.max_winch_jerk,
            self.max_tension_rate
        )
    }
}
