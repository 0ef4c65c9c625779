//! The physical ranges every number entering the core must lie in, and the maxima of counts.
//!
//! Validation happens at the boundary (model files, flags, panel fields): a number outside its
//! range is refused with an error naming it, so that inside the core every product of two inputs
//! (a tension times a lever arm, a mass times gravity, a length squared) is finite by construction
//! and no iterative routine (SVD, Levenberg–Marquardt, the exact tension solvers) is ever fed an
//! overflowing value. The ranges are generous: a hundred times the largest cable robots built
//! (CoGiRo's 15 × 11 × 6 m frame, payloads of a few tonnes).
//!
//! | quantity | range |
//! |---|---|
//! | a coordinate or length (frame and platform points, positions, sizes, offsets) | ±[`MAX_LENGTH`] = 1e4 m |
//! | a mass (platform, payload, grasped object) | 0 ..= [`MAX_MASS`] = 1e6 kg |
//! | an inertia entry | ±[`MAX_INERTIA`] = 1e9 kg·m² |
//! | gravity, each component | ±[`MAX_ACCELERATION`] = 1e3 m/s² |
//! | a force (wrench, finite tension limit, squeeze) | ±[`MAX_FORCE`] = 1e9 N |
//! | a moment | ±[`MAX_MOMENT`] = 1e13 N·m |
//! | a linear / angular speed (twist) | ±[`MAX_SPEED`] = 1e3 m/s, ±[`MAX_ANGULAR_SPEED`] = 1e3 rad/s |
//! | an angle given in degrees | ±[`MAX_ANGLE_DEG`] = 1e6° |
//! | cable diameter, linear density, axial stiffness | ≤ 1 m, ≤ 1e3 kg/m, ≤ 1e12 N |

use super::error::{Error, Result};

/// Below this, a cable length counts as zero (m).
pub const MIN_CABLE_LENGTH: f64 = 1e-9;

/// Largest absolute coordinate or length, m.
pub const MAX_LENGTH: f64 = 1e4;
/// Largest mass, kg.
pub const MAX_MASS: f64 = 1e6;
/// Largest absolute inertia entry, kg·m².
pub const MAX_INERTIA: f64 = 1e9;
/// Largest absolute gravity component, m/s².
pub const MAX_ACCELERATION: f64 = 1e3;
/// Largest absolute force or finite tension, N.
pub const MAX_FORCE: f64 = 1e9;
/// Largest absolute moment, N·m.
pub const MAX_MOMENT: f64 = 1e13;
/// Largest absolute linear speed, m/s.
pub const MAX_SPEED: f64 = 1e3;
/// Largest absolute angular speed, rad/s.
pub const MAX_ANGULAR_SPEED: f64 = 1e3;
/// Largest absolute angle given in degrees.
pub const MAX_ANGLE_DEG: f64 = 1e6;
/// Largest cable diameter, m.
pub const MAX_CABLE_DIAMETER: f64 = 1.0;
/// Largest cable linear density, kg/m.
pub const MAX_LINEAR_DENSITY: f64 = 1e3;
/// Largest axial stiffness EA, N.
pub const MAX_AXIAL_STIFFNESS: f64 = 1e12;

/// Samples of `cdpr sweep` (and the viewer's sweep): 2 ..= this.
pub const MAX_SWEEP_SAMPLES: usize = 100_000;
/// Tilt samples per axis of the total-orientation workspace: 2 ..= this (K² orientations).
pub const MAX_TILT_SAMPLES: usize = 64;
/// Worker threads of `cdpr workspace`.
pub const MAX_THREADS: usize = 256;
/// Grid points per axis of `cdpr workspace --resolution` (and the counts `--step` gives).
pub const MAX_RESOLUTION: usize = 1024;

/// `value` if it is finite and `|value| ≤ max`, else an error naming `what` and `unit`.
pub fn within(what: &str, value: f64, max: f64, unit: &str) -> Result<f64> {
    within_named(value, max, unit, || what.to_string())
}

/// [`within`] with the name made only when the value is refused (`what` formats it): a hot path
/// that checks every number it reads (a batch of poses) builds no string for a good one.
pub fn within_named(
    value: f64,
    max: f64,
    unit: &str,
    what: impl FnOnce() -> String,
) -> Result<f64> {
    if value.is_finite() && value.abs() <= max {
        Ok(value)
    } else if !value.is_finite() {
        Err(Error::NonFinite {
            what: what(),
            value,
        })
    } else {
        let what = what();
        Err(Error::Invalid(format!(
            "{what} is {value:e} {unit}, outside the physical range ±{max:e} {unit}"
        )))
    }
}

/// `value` if it is finite and `0 ≤ value ≤ max`.
pub fn non_negative(what: &str, value: f64, max: f64, unit: &str) -> Result<f64> {
    if value.is_finite() && (0.0..=max).contains(&value) {
        Ok(value)
    } else {
        Err(Error::Invalid(format!(
            "{what} must be a number of {unit} from 0 to {max:e}, got {}",
            super::error::Short(value)
        )))
    }
}

/// Every entry of `values` [`within`] `±max`; entry `k` is named `what[k]`.
pub fn all_within(what: &str, values: &[f64], max: f64, unit: &str) -> Result<()> {
    for (k, &v) in values.iter().enumerate() {
        within_named(v, max, unit, || format!("{what} entry {}", k + 1))?;
    }
    Ok(())
}

/// A count: `min ..= max`, else an error that says what the request would need (`bytes_each`
/// bytes per unit; 0 to leave memory out).
pub fn count(what: &str, value: usize, min: usize, max: usize, bytes_each: u128) -> Result<usize> {
    if value < min {
        return Err(Error::Invalid(format!(
            "{what} must be at least {min}, got {value}"
        )));
    }
    if value > max {
        let need = if bytes_each > 0 {
            format!(
                " (it would need {} of memory)",
                human_bytes(value as u128 * bytes_each)
            )
        } else {
            String::new()
        };
        return Err(Error::Invalid(format!(
            "{what} is {value}, above the maximum {max}{need}"
        )));
    }
    Ok(value)
}

/// Bytes in words: `1.5 GiB`.
pub fn human_bytes(b: u128) -> String {
    const UNITS: [&str; 7] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let mut v = b as f64;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{b} B")
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

/// The memory this process may still take, bytes: the system's available memory
/// (`MemAvailable`) and, under an address-space limit (`ulimit -v`), what is left of it; `None`
/// where neither can be read (not Linux).
pub fn memory_available() -> Option<u64> {
    let field = |text: &str, key: &str| -> Option<u64> {
        let line = text.lines().find(|l| l.starts_with(key))?;
        line[key.len()..].split_whitespace().next()?.parse().ok()
    };
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok();
    let mut best = meminfo
        .as_deref()
        .and_then(|m| field(m, "MemAvailable:"))
        .map(|kb| kb * 1024);
    let limits = std::fs::read_to_string("/proc/self/limits").ok();
    let limit = limits.as_deref().and_then(|l| {
        let line = l.lines().find(|x| x.starts_with("Max address space"))?;
        line.split_whitespace().nth(3)?.parse::<u64>().ok()
    });
    if let Some(limit) = limit {
        let used = std::fs::read_to_string("/proc/self/status")
            .ok()
            .and_then(|s| field(&s, "VmSize:"))
            .map_or(0, |kb| kb * 1024);
        let left = limit.saturating_sub(used);
        best = Some(best.map_or(left, |b| b.min(left)));
    }
    best
}

/// Errors, before any of it is allocated, when `count` items of about `bytes_each` would take
/// more than 80 % of [`memory_available`]: one line with what it would need and what to change
/// (`advice`). An allocation that fails aborts the process: this is where it is prevented.
pub fn fits_in_memory(what: &str, count: usize, bytes_each: u64, advice: &str) -> Result<()> {
    let need = count as u128 * u128::from(bytes_each);
    if let Some(free) = memory_available() {
        if need > u128::from(free) * 4 / 5 {
            return Err(Error::Invalid(format!(
                "{count} {what} would need about {} of memory, more than the {} this process can take; {advice}",
                human_bytes(need),
                human_bytes(u128::from(free))
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_counts() {
        assert_eq!(within("x", 3.0, MAX_LENGTH, "m").ok(), Some(3.0));
        assert!(within("x", 1e155, MAX_LENGTH, "m").is_err());
        assert!(within("x", f64::NAN, MAX_LENGTH, "m").is_err());
        assert!(non_negative("m", -1.0, MAX_MASS, "kg").is_err());
        let e = count("--samples", 4_294_967_297, 2, MAX_SWEEP_SAMPLES, 112)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(
            e.contains("above the maximum 100000") && e.contains("448.0 GiB"),
            "{e}"
        );
        assert_eq!(human_bytes(1536), "1.5 KiB");
    }
}
