//! The `simulation_check` object of the trajectory and simulate reports: what simulating a plan
//! on the elastic cables showed ([`crate::executable::SimulationCheck`]).

use crate::executable::SimulationCheck;

/// What simulating the plan showed: the reports' `simulation_check` object, keys `passed`,
/// `rounds`, `slack_events`, `min_tension`, `max_tension`, `max_position_error`,
/// `max_winch_speed`, `max_winch_accel`, `max_winch_jerk`, `max_tension_rate`, `stiffness`,
/// `damping_ratio`, `smoothing`, `rigid_duration`, `duration`, `failure` (the fields of
/// [`SimulationCheck`], documented there).
pub type CheckReport = SimulationCheck;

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
            "simulation check (EA {:.3e} N, damping ratio {}, lengths control): {verdict}; {:.4} s ({:.3}x the rigid {:.4} s, smoothing {:.1} ms); tracking {}, tensions {:.1} … {:.1} N, {} slack events; winch commands {:.3} m/s, {:.3} m/s², {:.0} m/s³; tension rate {:.0} N/s",
            self.stiffness,
            self.damping_ratio,
            self.duration,
            self.duration / self.rigid_duration,
            self.rigid_duration,
            self.smoothing * 1e3,
            small_distance(self.max_position_error),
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

/// A tracking error in words: `0.469 mm` from 0.1 mm up, `2.85 µm` from 0.01 µm, `3.00e-9 m`
/// below (`0.000 mm` says nothing).
pub fn small_distance(m: f64) -> String {
    if m.abs() >= 1e-4 {
        format!("{:.3} mm", m * 1e3)
    } else if m.abs() >= 1e-8 {
        format!("{:.2} µm", m * 1e6)
    } else {
        format!("{m:.2e} m")
    }
}

#[cfg(test)]
mod tests {
    use super::small_distance;

    #[test]
    fn small_distances_keep_their_digits() {
        assert_eq!(small_distance(4.686e-4), "0.469 mm");
        assert_eq!(small_distance(1e-4), "0.100 mm");
        assert_eq!(small_distance(2.853e-6), "2.85 µm");
        assert_eq!(small_distance(4.73e-7), "0.47 µm");
        assert_eq!(small_distance(1e-9), "1.00e-9 m");
    }
}
