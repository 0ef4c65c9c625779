//! Seeded mutation tests of the three model formats (TOML, CASPR XML, WireX XML): 1,200 mutated
//! files each (byte flips, deleted, duplicated and swapped lines, extreme and non-finite numbers,
//! vectors one too long or too short). Each must give a valid robot that the solvers can use, or a
//! one-line error; never a panic or a hang (the whole run has a generous deadline, a hang guard).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc;
use std::time::Duration;

use cdpr::core::kinematics::{check_inside_frame, conditioning, fk, ik, FkOptions};
use cdpr::core::model_file::{builtin_robot, robot_from_toml, robot_to_toml};
use cdpr::core::model_import::{robot_from_caspr, robot_from_wirex};
use cdpr::core::tension::{TensionMethod, TensionSolver};
use cdpr::core::{gravity_wrench, Pose, Result, Robot};

use super::import::{caspr_cables, wirex_text, BODIES};

const MUTANTS: usize = 1200;

/// SplitMix64: small, seeded, reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const EXTREMES: &[&str] = &[
    "1e155",
    "-1e155",
    "1e308",
    "-1.7976931348623157e308",
    "1e-320",
    "0",
    "-0.0",
    "nan",
    "inf",
    "-inf",
    "NaN",
    "1e10",
    "-1e4",
    "99999999999999999999",
    "-1",
    "3.5e",
    "0x10",
    "",
];

/// Byte offsets of the numbers in `text` (a digit run with its sign, dot and exponent).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts =
            b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        if starts && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b".eE-+".contains(&b[i])) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// One mutation of `text`, chosen by `rng`.
fn mutate(text: &str, rng: &mut Rng, sep: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    match rng.below(8) {
        0 => {
            // A byte flipped to a character that matters to the parsers, or any byte.
            let mut bytes = text.as_bytes().to_vec();
            let k = rng.below(bytes.len());
            const SPECIAL: &[u8] = b"0123456789-+.eE,[]{}<>=\"'/ \n#!&;x";
            bytes[k] = if rng.below(4) == 0 {
                rng.next() as u8
            } else {
                SPECIAL[rng.below(SPECIAL.len())]
            };
            String::from_utf8_lossy(&bytes).into_owned()
        }
        1 => {
            let k = rng.below(lines.len());
            let mut v = lines.clone();
            v.remove(k);
            v.join("\n")
        }
        2 => {
            let k = rng.below(lines.len());
            let mut v = lines.clone();
            v.insert(k, lines[k]);
            v.join("\n")
        }
        3 => {
            let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
            let mut v = lines.clone();
            v.swap(a, b);
            v.join("\n")
        }
        4 | 5 => {
            // A number replaced by an extreme or non-finite one.
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (s, e) = nums[rng.below(nums.len())];
            format!(
                "{}{}{}",
                &text[..s],
                EXTREMES[rng.below(EXTREMES.len())],
                &text[e..]
            )
        }
        6 => {
            // A vector one value too long: a number repeated after itself.
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (s, e) = nums[rng.below(nums.len())];
            format!("{}{sep}{}", &text[..e], &text[s..])
        }
        _ => {
            // A vector one value too short: a number and its separator removed.
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (s, e) = nums[rng.below(nums.len())];
            let rest = &text[e..];
            let rest = rest
                .strip_prefix(sep)
                .or_else(|| rest.strip_prefix(&format!("{sep} ")))
                .unwrap_or(rest);
            format!("{}{}", &text[..s], rest)
        }
    }
}

/// What a mutant did: a robot that was also solved, or an error.
#[derive(Default)]
struct Tally {
    valid: usize,
    errors: usize,
}

/// Uses a robot the way the commands do; must not panic, and what it returns must be finite.
fn exercise(robot: &Robot) {
    assert!(robot.validate().is_ok());
    let pose = Pose::from_position(robot.home_position);
    let Ok(state) = ik(robot, &pose) else { return };
    assert!(state.lengths.iter().all(|l| l.is_finite() && *l > 0.0));
    let cond = conditioning(&state.jacobian);
    assert!(cond.rank <= 6);
    let w = gravity_wrench(robot, &pose);
    assert!(w.to_array().iter().all(|x| x.is_finite()));
    let mut solver = TensionSolver::new();
    for method in [TensionMethod::ExactQp, TensionMethod::Pinv] {
        if let Ok(sol) = solver.solve(robot, &state, &w, method) {
            assert!(sol.tensions.iter().all(|t| t.is_finite()));
            if sol.status.is_feasible() {
                assert!(sol.residual <= 1e-6 * (1.0 + w.to_vector().norm()) + 1e-3);
            }
        }
    }
    if check_inside_frame(robot, &pose).is_ok() {
        let options = FkOptions {
            max_iterations: 30,
            ..FkOptions::default()
        };
        if let Ok(sol) = fk(robot, &state.lengths, &pose, &options) {
            assert!(sol.pose.is_finite());
        }
    }
}

fn run_format(name: &str, seed: u64, make: impl Fn(&mut Rng) -> (String, Result<Robot>)) -> Tally {
    let mut rng = Rng(seed);
    let mut tally = Tally::default();
    for k in 0..MUTANTS {
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            let (text, result) = make(&mut rng);
            match result {
                Ok(robot) => {
                    exercise(&robot);
                    (text, None)
                }
                Err(e) => (text, Some(e.to_string())),
            }
        }));
        match outcome {
            Ok((_, None)) => tally.valid += 1,
            Ok((text, Some(message))) => {
                assert!(
                    !message.trim().is_empty() && !message.contains('\n'),
                    "{name} mutant {k}: the error is not one line: {message:?}\n{text}"
                );
                tally.errors += 1;
            }
            Err(_) => panic!("{name} mutant {k} (seed {seed}) panicked"),
        }
    }
    tally
}

/// Runs `f` on another thread and fails if it takes longer than `limit` (a hang guard).
fn with_deadline<T: Send + 'static>(limit: Duration, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(catch_unwind(AssertUnwindSafe(f)));
    });
    match rx.recv_timeout(limit) {
        Ok(Ok(v)) => v,
        Ok(Err(p)) => std::panic::resume_unwind(p),
        Err(_) => panic!("mutation run did not finish within {limit:?}: a hang"),
    }
}

#[test]
fn toml_mutants_give_a_robot_or_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(120), || {
        let base = [
            robot_to_toml(&builtin_robot("seed8").unwrap()),
            include_str!("../../assets/robots/seed6.toml").to_string(),
        ];
        run_format("toml", 12, move |rng| {
            let text = mutate(&base[rng.below(2)], rng, ", ");
            let r = robot_from_toml(&text, "mutant.toml");
            (text, r)
        })
    });
    // The mix must exercise both outcomes.
    assert!(
        tally.errors > 300 && tally.valid > 100,
        "{} valid, {} errors",
        tally.valid,
        tally.errors
    );
}

#[test]
fn caspr_mutants_give_a_robot_or_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(120), || {
        let cables = caspr_cables();
        run_format("caspr", 13, move |rng| {
            if rng.below(3) == 0 {
                let bodies = mutate(BODIES, rng, " ");
                let r = robot_from_caspr("m", &cables, Some(&bodies), "m_cables.xml");
                (bodies, r)
            } else {
                let text = mutate(&cables, rng, " ");
                let r = robot_from_caspr("m", &text, Some(BODIES), "m_cables.xml");
                (text, r)
            }
        })
    });
    assert!(
        tally.errors > 200 && tally.valid > 100,
        "{} valid, {} errors",
        tally.valid,
        tally.errors
    );
}

#[test]
fn wirex_mutants_give_a_robot_or_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(120), || {
        let base = wirex_text();
        run_format("wirex", 14, move |rng| {
            let text = mutate(&base, rng, " ");
            let r = robot_from_wirex("m", &text, "m.wcrfx");
            (text, r)
        })
    });
    assert!(
        tally.errors > 200 && tally.valid > 100,
        "{} valid, {} errors",
        tally.valid,
        tally.errors
    );
}

#[test]
fn huge_coordinates_are_refused_in_every_format() {
    let seed = robot_to_toml(&builtin_robot("seed8").unwrap());
    let text = seed.replacen("frame_point = [-3.5", "frame_point = [-1e155", 1);
    let e = robot_from_toml(&text, "big.toml")
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        e.contains("cable 1: frame_point") && e.contains("±1e4 m"),
        "{e}"
    );
    let e = robot_from_caspr(
        "f",
        &caspr_cables().replacen("<location>-2 -2 0", "<location>-2e155 -2 0", 1),
        None,
        "f.xml",
    )
    .err()
    .map(|e| e.to_string())
    .unwrap_or_default();
    assert!(
        e.contains("cable 1: frame_point") && e.contains("±1e4 m"),
        "{e}"
    );
    let e = robot_from_wirex(
        "w",
        &wirex_text().replacen("x=\"-2\"", "x=\"-1e200\"", 1),
        "w.wcrfx",
    )
    .err()
    .map(|e| e.to_string())
    .unwrap_or_default();
    assert!(e.contains("±1e4 m"), "{e}");
}
