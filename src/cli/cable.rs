//! `cdpr cable`: one cable on its own, as Irvine's elastic catenary between two points.
//!
//! Given the end points and either the unstretched length or the tension at the `--to` end, it
//! solves [`crate::core::cable::catenary`] and prints the end forces, the tensions, the sag, the
//! lengths and the profile, for checking against published cases.

use clap::Args;
use nalgebra::Vector3;
use serde_json::json;

use crate::core::cable::sagging::{SaggingCable, SpanPlane};
use crate::core::cable::CableMaterial;

use super::args::parse_array;
use super::output::{fixed_list, num, nums, print_json};
use super::{CliError, CliResult};

/// Arguments of `cdpr cable`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("given").required(true).args(["unstretched_length", "tension_at_end"])))]
pub struct CableArgs {
    /// First end X,Y,Z (m, world, z up): the exit.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    from: String,
    /// Second end X,Y,Z (m): the platform.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    to: String,
    /// Unstretched length L0, m.
    #[arg(long, value_name = "L0", allow_hyphen_values = true)]
    unstretched_length: Option<String>,
    /// Tension at the --to end, N (the unstretched length follows).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    tension_at_end: Option<String>,
    /// Mass per unstretched length, kg/m.
    #[arg(long, value_name = "KG_M", allow_hyphen_values = true)]
    linear_density: String,
    /// Axial stiffness EA, N (inf: inextensible).
    #[arg(long, value_name = "EA_N", allow_hyphen_values = true)]
    axial_stiffness: String,
    /// Gravity, m/s² (along −z).
    #[arg(
        long,
        default_value = "9.81",
        value_name = "G",
        allow_hyphen_values = true
    )]
    gravity: String,
    /// Points of the profile.
    #[arg(long, default_value_t = 21, value_name = "N")]
    points: usize,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// The ranges `cdpr cable` accepts (docs/computation.md): a room-sized cable, real materials and loads.
const MAX_COORDINATE: f64 = 1e4; // m
const MAX_LENGTH: f64 = 1e5; // m
const MAX_TENSION: f64 = 1e9; // N
const MAX_DENSITY: f64 = 1e3; // kg/m
const MAX_STIFFNESS: f64 = 1e12; // N
const MAX_GRAVITY: f64 = 1e3; // m/s²

/// A number from `text` within `[lo, hi]` (`inf` allowed where `allow_inf`).
fn number(what: &str, text: &str, allow_inf: bool, lo: f64, hi: f64) -> Result<f64, CliError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| CliError::input(format!("{what}: '{text}' is not a number")))?;
    if v.is_nan() || (v.is_infinite() && !(allow_inf && v > 0.0)) {
        return Err(CliError::input(format!(
            "{what}: '{text}' is not allowed here"
        )));
    }
    if v.is_finite() && !(lo..=hi).contains(&v) {
        let short = |x: f64| {
            if x == 0.0 {
                "0".to_owned()
            } else {
                format!("{x:e}")
            }
        };
        return Err(CliError::input(format!(
            "{what}: {} is {}{}",
            text.trim(),
            if lo.is_finite() {
                format!("outside {} … {}", short(lo), short(hi))
            } else {
                format!("above {}", short(hi))
            },
            if allow_inf { " (or inf)" } else { "" }
        )));
    }
    Ok(v)
}

/// An end point within ±[`MAX_COORDINATE`] m on every axis.
fn end(what: &str, text: &str) -> Result<Vector3<f64>, CliError> {
    let p = Vector3::from(parse_array::<3>(what, text)?);
    if p.iter().any(|x| x.abs() > MAX_COORDINATE) {
        return Err(CliError::input(format!(
            "{what}: ({text}) m is outside ±{MAX_COORDINATE:e} m"
        )));
    }
    Ok(p)
}

/// Runs `cdpr cable`.
pub fn run(a: &CableArgs) -> CliResult {
    let from = end("--from", &a.from)?;
    let to = end("--to", &a.to)?;
    // Upper bounds here; the material and the solvers say what must be positive.
    let any = f64::NEG_INFINITY;
    let rho = number(
        "--linear-density",
        &a.linear_density,
        false,
        any,
        MAX_DENSITY,
    )?;
    let ea = number(
        "--axial-stiffness",
        &a.axial_stiffness,
        true,
        any,
        MAX_STIFFNESS,
    )?;
    let g = number("--gravity", &a.gravity, false, any, MAX_GRAVITY)?;
    if !(2..=100_000).contains(&a.points) {
        return Err(CliError::input(format!(
            "--points must be between 2 and 100000, got {}",
            a.points
        )));
    }
    let material = CableMaterial::new(rho, ea, g)?;
    let plane = SpanPlane::new(&from, &to, &Vector3::new(0.0, 0.0, -g));
    let catenary = match (&a.unstretched_length, &a.tension_at_end) {
        (Some(l), _) => material.solve_length(
            plane.span,
            plane.rise,
            number("--unstretched-length", l, false, any, MAX_LENGTH)?,
        )?,
        (None, Some(t)) => material.solve_end_tension(
            plane.span,
            plane.rise,
            number("--tension-at-end", t, false, any, MAX_TENSION)?,
            None,
        )?,
        (None, None) => {
            return Err(CliError::input(
                "give --unstretched-length or --tension-at-end",
            ))
        }
    };
    let cable = SaggingCable { plane, catenary };
    // A result is a curve that ends where it was asked to, with finite forces; anything else is
    // a solver that did not converge, never a result.
    let c = &cable.catenary;
    let (x, z) = c.end_point();
    let miss = (x - c.span).hypot(z - c.rise);
    let finite = [
        c.horizontal_force,
        c.vertical_force_at_to,
        c.unstretched_length,
        miss,
    ]
    .iter()
    .all(|v| v.is_finite());
    if !finite || miss > 1e-6 * (1.0 + c.span.hypot(c.rise)) {
        return Err(CliError::input(format!(
            "the catenary did not converge: its end misses the --to point by {miss:.3e} m; the input is extreme for this cable (shorten it, or lower the tension)"
        )));
    }
    let profile = cable.curve(a.points);
    let c = &cable.catenary;
    if a.json {
        print_json(&json!({
            "from": nums(from.as_slice()),
            "to": nums(to.as_slice()),
            "span": num(c.span),
            "rise": num(c.rise),
            "linear_density": num(rho),
            "axial_stiffness": num(ea),
            "gravity": num(g),
            "horizontal_force": num(c.horizontal_force),
            "vertical_force_from": num(c.vertical_force_at_from()),
            "vertical_force_to": num(c.vertical_force_at_to),
            "tension_from": num(c.tension_from()),
            "tension_to": num(c.tension_to()),
            "max_sag": num(c.max_sag()),
            "stretched_length": num(c.stretched_length()),
            "unstretched_length": num(c.unstretched_length),
            "iterations": c.iterations,
            "profile": profile.iter().map(|p| nums(p.as_slice())).collect::<Vec<_>>(),
        }));
        return Ok(());
    }
    crate::outln!(
        "cable from ({}) to ({}) m: span {:.4} m, rise {:.4} m, {} kg/m, EA {} N, g {} m/s²",
        fixed_list(from.as_slice(), 4),
        fixed_list(to.as_slice(), 4),
        c.span,
        c.rise,
        rho,
        ea,
        g
    );
    crate::outln!(
        "horizontal force {:.4} N; vertical force {:.4} N at from, {:.4} N at to (up, on the cable)",
        c.horizontal_force,
        c.vertical_force_at_from(),
        c.vertical_force_at_to
    );
    crate::outln!(
        "tension {:.4} N at from, {:.4} N at to; max sag {:.3} mm below the chord",
        c.tension_from(),
        c.tension_to(),
        c.max_sag() * 1000.0
    );
    crate::outln!(
        "unstretched length {:.6} m, stretched length {:.6} m ({} Newton iterations)",
        c.unstretched_length,
        c.stretched_length(),
        c.iterations
    );
    crate::outln!("profile ({} points, m):", profile.len());
    for p in &profile {
        crate::outln!("  {}", fixed_list(p.as_slice(), 4));
    }
    Ok(())
}
