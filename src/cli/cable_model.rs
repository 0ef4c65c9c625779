//! What `--cable-model` adds to the output of `cdpr solve`: the unstretched lengths (elastic,
//! catenary), and the sagging statics (catenary): tensions at both ends, the change from the ideal
//! tensions, the sag, the iterations and the residual. The numbers come from
//! [`crate::core::cable::model_statics`]; this file only prints them.

use serde_json::{json, Value};

use crate::core::cable::{CableModel, ModelStatics};
use crate::core::{CableState, Robot};

use super::output::{fixed, nums, print_table};
use super::{CliError, CliResult};

/// Adds `cable_model` (always) and the model's keys to the JSON of `solve`.
pub fn extend_json(v: &mut Value, cables: &CableState, statics: &ModelStatics) {
    let Some(obj) = v.as_object_mut() else {
        return;
    };
    obj.insert("cable_model".into(), json!(statics.model.name()));
    if !cables.exit_points.is_empty() {
        obj.insert(
            "exit_points".into(),
            cables
                .exit_points
                .iter()
                .map(|p| nums(p.as_slice()))
                .collect::<Vec<_>>()
                .into(),
        );
    }
    if statics.model == CableModel::Ideal {
        return;
    }
    obj.insert(
        "unstretched_lengths".into(),
        nums(&statics.unstretched_lengths),
    );
    let Some(sag) = &statics.sagging else {
        return;
    };
    obj.insert("ideal_tensions".into(), nums(&sag.ideal_tensions));
    obj.insert("tensions".into(), nums(&sag.tensions));
    obj.insert("tensions_at_exit".into(), nums(&sag.tensions_at_exit));
    obj.insert(
        "tensions_at_platform".into(),
        nums(&sag.tensions_at_platform),
    );
    obj.insert("tension_change".into(), nums(&sag.change_from_ideal()));
    obj.insert("stretched_lengths".into(), nums(&sag.stretched_lengths));
    obj.insert("max_sag".into(), nums(&sag.max_sag));
    obj.insert("status".into(), json!(sag.tension_status.kind()));
    obj.insert(
        "status_detail".into(),
        json!(sag.tension_status.to_string()),
    );
    obj.insert(
        "sagging".into(),
        json!({
            "status": sag.status.kind(),
            "status_detail": sag.status.to_string(),
            "iterations": sag.iterations,
            "residual": super::output::num(sag.residual),
        }),
    );
}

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
