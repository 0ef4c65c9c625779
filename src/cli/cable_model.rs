//! What `--cable-model` adds to the output of `cdpr solve`: the unstretched lengths (elastic,
//! catenary), and the sagging statics (catenary): tensions at both ends, the change from the ideal
//! tensions, the sag, the iterations and the residual. The numbers come from
//! [`crate::core::cable::model_statics`]; this file only prints them.

use crate::core::cable::{CableModel, ModelStatics};
use crate::core::Robot;

use super::output::{fixed, print_table};
use super::{CliError, CliResult};

/// Prints the model's table and summary line under `solve`'s table (nothing for `ideal`).
pub fn print_text(robot: &Robot, statics: &ModelStatics) {
    match (&statics.model, &statics.sagging) {
        (CableModel::Ideal, _) => {}
        (CableModel::Elastic, _) | (_, None) => {
            let rows: Vec<Vec<String>> = statics
                .unstretched_lengths
                .iter()
                .enumerate()
                .map(|(i, l)| vec![(i + 1).to_string(), format!("{l:.5}")])
                .collect();
            print_table(&["cable", "unstretched m"], &rows);
            crate::outln!(
                "cable model elastic (straight cables that stretch: L0 = l / (1 + t/EA))"
            );
        }
        (CableModel::Catenary, Some(sag)) => {
            let n = robot.n_cables();
            let rows: Vec<Vec<String>> = if sag.cables.len() == n {
                let change = sag.change_from_ideal();
                (0..n)
                    .map(|i| {
                        vec![
                            (i + 1).to_string(),
                            format!("{:.5}", sag.unstretched_lengths[i]),
                            format!("{:.5}", sag.stretched_lengths[i]),
                            format!("{:.3}", sag.tensions[i]),
                            format!("{:.3}", sag.tensions_at_exit[i]),
                            format!("{:.3}", sag.tensions_at_platform[i]),
                            format!("{:+.3}", change[i]),
                            fixed(sag.max_sag[i] * 1000.0, 2),
                        ]
                    })
                    .collect()
            } else {
                Vec::new()
            };
            if !rows.is_empty() {
                print_table(
                    &[
                        "cable",
                        "unstretched m",
                        "stretched m",
                        "tension N",
                        "at exit N",
                        "at platform N",
                        "change N",
                        "sag mm",
                    ],
                    &rows,
                );
            }
            crate::outln!(
                "cable model catenary  status {}  iterations {}  residual {:.3e}  tensions {}",
                sag.status,
                sag.iterations,
                sag.residual,
                sag.tension_status
            );
        }
    }
}

/// The exit status the model decides (`catenary`: its statics), or `None` for the ideal verdict.
pub fn verdict(statics: &ModelStatics) -> Option<CliResult> {
    let sag = statics.sagging.as_ref()?;
    Some(if sag.is_feasible() {
        Ok(())
    } else if sag.status == crate::core::cable::SaggingStatus::Converged {
        Err(CliError::input(format!(
            "tension distribution with sagging cables: {}",
            sag.tension_status
        )))
    } else {
        Err(CliError::input(format!("sagging cables: {}", sag.status)))
    })
}
