//! Seeded mutation tests of the input formats beside the robot models (#23): task files,
//! obstacles files, mesh obstacles (OBJ, ASCII STL, binary STL) and the JSON robot model that the
//! Python package ships to Dask workers (`robot_from_json`). 1,000 or more mutants each, made by
//! `tests/common/mutate.rs` (binary STL by its own byte mutations); each must give what the
//! commands can use (planned and sampled, checked for collisions, all finite) or a one-line
//! error; never a panic or a hang.

use std::path::{Path, PathBuf};
use std::time::Duration;

use cdpr::core::kinematics::ik;
use cdpr::core::model_file::builtin_robot;
use cdpr::core::model_json::{robot_from_json, robot_to_json};
use cdpr::core::room::plan::{plan_path, PlanOptions};
use cdpr::core::room::{check, least_clearance, Room, TriMesh};
use cdpr::core::trajectory::{Task, TaskRun};
use cdpr::core::{Pose, Robot};
use nalgebra::Vector3;

use super::mutate::{mutate, run_mutants, with_deadline, Rng, Syntax};

const MUTANTS: usize = 1000;

fn seed8() -> Robot {
    builtin_robot("seed8").unwrap()
}

/// The documented task files, made cheap to run: a coarse time-optimal grid and sampling (the
/// settings the mutants change are the same keys).
fn task_bases() -> Vec<String> {
    let cheap = |t: &str| {
        t.replace("grid = 1000", "grid = 60")
            .replace("dt = 0.001", "dt = 0.05")
    };
    let pick_place = cheap(include_str!("../../assets/tasks/pick_place.toml"));
    let warehouse = cheap(include_str!("../../assets/tasks/warehouse.toml"));
    let quintic = pick_place.replace("profile = \"time-optimal\"", "profile = \"quintic\"");
    let s_curve = pick_place.replace(
        "profile = \"time-optimal\"",
        "profile = \"s-curve\"\nmax_speed = 1.0\nmax_accel = 2.0\nmax_jerk = 10.0\nmax_angular_speed = 30.0\nmax_angular_accel = 60.0\nmax_angular_jerk = 300.0",
    );
    for t in [&pick_place, &warehouse, &quintic, &s_curve] {
        assert!(t.contains("dt = 0.05"), "the base's settings changed");
    }
    vec![pick_place, warehouse, quintic, s_curve]
}

/// What `cdpr trajectory --task` does with a task file: its robot with the task's settings, its
/// room, the planned and sampled motion.
fn run_task(text: &str) -> cdpr::core::Result<(Robot, Room, TaskRun)> {
    let task = Task::from_toml(text, "mutant.toml")?;
    let robot = task.apply_to(&task.load_robot(None)?)?;
    let room = task.room()?;
    let run = task.run(&robot)?;
    Ok((robot, room, run))
}

/// A timed run's samples and summary are finite; a free motion's samples have finite clearances.
fn use_task((robot, room, run): &(Robot, Room, TaskRun)) {
    match run {
        TaskRun::Timed {
            samples, summary, ..
        } => {
            assert!(samples.times.iter().all(|t| t.is_finite()));
            assert!(samples.times.windows(2).all(|w| w[1] > w[0]));
            assert!(summary.peak_tensions.iter().all(|t| t.is_finite()));
            assert!(summary.max_cable_speeds.iter().all(|v| v.is_finite()));
            let mut least = f64::INFINITY;
            for sample in samples.states.iter().step_by(10) {
                let pose = &sample.pose;
                if let Ok(state) = ik(robot, pose) {
                    least = least_clearance(robot, pose, &state, room, least).0;
                }
            }
            assert!(!least.is_nan());
        }
        TaskRun::Untimed(why) => assert!(!why.reason.is_empty()),
    }
}

#[test]
fn task_mutants_plan_or_give_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(240), || {
        let bases = task_bases();
        run_mutants(
            "task",
            21,
            MUTANTS,
            move |rng| {
                mutate(
                    &bases[rng.below(bases.len())],
                    rng,
                    Syntax::Plain { sep: ", " },
                )
            },
            |text| run_task(text),
            use_task,
        )
    });
    tally.assert_both("task", 200, 200);
}

/// Poses of seed8 around the warehouse bay: the pick, the place, the traverse's middle, home.
fn bay_poses() -> Vec<Pose> {
    [
        [-1.5, -1.0, 0.7],
        [1.5, 1.0, 0.7],
        [0.0, 0.0, 1.6],
        [0.0, 0.0, 1.0],
    ]
    .into_iter()
    .map(|p| Pose::from_position(Vector3::from(p)))
    .collect()
}

/// Checks a room as `cdpr solve --obstacles` and the planner do: every pose's report agrees
/// with the cheap tests (`least_clearance`), clearances are never NaN; one mutant in `plan_every`
/// is also planned through (a short search).
fn use_room(robot: &Robot, room: &Room, plan: bool) {
    let poses = bay_poses();
    for pose in &poses {
        let state = ik(robot, pose).unwrap();
        let report = check(robot, pose, &state, room);
        assert!(!report.min_clearance.is_nan());
        let (least, found) = least_clearance(robot, pose, &state, room, f64::INFINITY);
        assert_eq!(found.is_none(), report.is_free(), "{report:?}");
        assert!(!least.is_nan());
    }
    if plan {
        let opts = PlanOptions {
            time_limit: 0.2,
            restarts: 1,
            shortcuts: 20,
            ..PlanOptions::default()
        };
        if let Ok(p) = plan_path(robot, room, &poses[0], &poses[1], &opts) {
            assert!(p.length.is_finite() || !p.found());
            assert!(p.path.iter().all(Pose::is_finite));
        }
    }
}

fn rooms_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/rooms")
}

#[test]
fn obstacle_file_mutants_check_or_give_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(240), || {
        let bases = [
            include_str!("../../assets/rooms/warehouse.toml").to_string(),
            include_str!("../../assets/rooms/tank.toml").to_string(),
        ];
        let robot = seed8();
        let planned = std::cell::Cell::new(0usize);
        run_mutants(
            "obstacles",
            22,
            MUTANTS,
            move |rng| mutate(&bases[rng.below(2)], rng, Syntax::Plain { sep: ", " }),
            |text| Room::from_toml_in(text, "mutant.toml", Some(&rooms_dir())),
            move |room| {
                planned.set(planned.get() + 1);
                use_room(&robot, room, planned.get().is_multiple_of(25));
            },
        )
    });
    tally.assert_both("obstacles", 200, 200);
}

/// A closed unit cube as an ASCII STL (12 facets).
fn cube_stl_ascii() -> String {
    let mut s = String::from("solid cube\n");
    for (a, b, c) in cube_triangles() {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for v in [a, b, c] {
            s += &format!("      vertex {} {} {}\n", v[0], v[1], v[2]);
        }
        s += "    endloop\n  endfacet\n";
    }
    s + "endsolid cube\n"
}

/// The same cube as a binary STL: 80-byte header, count, 50 bytes a facet.
fn cube_stl_binary() -> Vec<u8> {
    let tris = cube_triangles();
    let mut b = vec![0u8; 80];
    b.extend((tris.len() as u32).to_le_bytes());
    for (a, p, c) in tris {
        b.extend([0f32; 3].iter().flat_map(|x| x.to_le_bytes()));
        for v in [a, p, c] {
            b.extend(v.iter().flat_map(|x| (*x as f32).to_le_bytes()));
        }
        b.extend([0u8; 2]);
    }
    b
}

type Tri = ([f64; 3], [f64; 3], [f64; 3]);

fn cube_triangles() -> Vec<Tri> {
    let v = |i: usize| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64];
    // Two triangles per face, outward.
    super::common::BOX_FACES
        .iter()
        .flat_map(|f| [(v(f[0]), v(f[1]), v(f[2])), (v(f[0]), v(f[2]), v(f[3]))])
        .collect()
}

/// One mutation of a binary STL: a byte, a float made extreme or non-finite, the facet count
/// made large or small, the file cut short or grown.
fn mutate_binary(bytes: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut b = bytes.to_vec();
    match rng.below(5) {
        0 => {
            let k = rng.below(b.len());
            b[k] = rng.next() as u8;
        }
        1 => {
            let facet = rng.below(12);
            let field = rng.below(12);
            let at = 84 + 50 * facet + 4 * field;
            let x = [
                f32::NAN,
                f32::INFINITY,
                -f32::INFINITY,
                1e38,
                -1e30,
                0.0,
                1e-40,
            ][rng.below(7)];
            b[at..at + 4].copy_from_slice(&x.to_le_bytes());
        }
        2 => {
            let n = [0u32, 1, 11, 13, 1000, 500_001, u32::MAX][rng.below(7)];
            b[80..84].copy_from_slice(&n.to_le_bytes());
        }
        3 => b.truncate(rng.below(b.len())),
        _ => {
            let extra = rng.below(120);
            b.extend((0..extra).map(|_| rng.next() as u8));
        }
    }
    b
}

/// A mesh file's mutant: its extension and bytes.
#[derive(Debug)]
struct MeshMutant {
    ext: &'static str,
    bytes: Vec<u8>,
}

#[test]
fn mesh_mutants_check_or_give_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().to_path_buf();
    let tally = with_deadline(Duration::from_secs(240), move || {
        let obj = include_str!("../../assets/rooms/tank.obj").to_string();
        let ascii = cube_stl_ascii();
        let binary = cube_stl_binary();
        let robot = seed8();
        let counter = std::cell::Cell::new(0usize);
        let tally = run_mutants(
            "mesh",
            23,
            1200,
            move |rng| match rng.below(3) {
                0 => MeshMutant {
                    ext: "obj",
                    bytes: mutate(&obj, rng, Syntax::Plain { sep: " " }).into_bytes(),
                },
                1 => MeshMutant {
                    ext: "stl",
                    bytes: mutate(&ascii, rng, Syntax::Plain { sep: " " }).into_bytes(),
                },
                _ => MeshMutant {
                    ext: "stl",
                    bytes: mutate_binary(&binary, rng),
                },
            },
            |m| {
                counter.set(counter.get() + 1);
                let file = folder.join(format!("m{}.{}", counter.get(), m.ext));
                std::fs::write(&file, &m.bytes).unwrap();
                // Placed where the platform and the cables pass: the pick pose's fingers.
                let spec = format!(
                    "[[obstacle]]\nmesh = {:?}\nposition = [-1.8, -1.3, 0.0]\nscale = 0.5\n",
                    file.display().to_string()
                );
                let room = Room::from_toml(&spec, "mesh.toml");
                let _ = std::fs::remove_file(&file);
                room
            },
            |room| use_room(&robot, room, false),
        );
        tally
    });
    tally.assert_both("mesh", 200, 200);
}

#[test]
fn the_mesh_bases_are_valid_closed_meshes() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in [
        ("a.stl", cube_stl_ascii().into_bytes()),
        ("b.stl", cube_stl_binary()),
    ] {
        let file = dir.path().join(name);
        std::fs::write(&file, bytes).unwrap();
        let m = TriMesh::read(&file, [0.0; 3], [0.0; 3], 1.0).unwrap();
        assert_eq!(m.triangles().len(), 12, "{name}");
        assert!(m.is_closed(), "{name}");
        assert!(m.contains(&Vector3::new(0.5, 0.5, 0.5)), "{name}");
        assert!(!m.contains(&Vector3::new(1.5, 0.5, 0.5)), "{name}");
    }
}

#[test]
fn json_model_mutants_give_a_robot_or_a_clear_error() {
    let tally = with_deadline(Duration::from_secs(180), || {
        let bases: Vec<String> = ["seed8", "cogiro"]
            .iter()
            .map(|n| serde_json::to_string_pretty(&robot_to_json(&builtin_robot(n).unwrap())))
            .collect::<Result<_, _>>()
            .unwrap();
        run_mutants(
            "json",
            24,
            MUTANTS,
            move |rng| mutate(&bases[rng.below(2)], rng, Syntax::Plain { sep: "," }),
            |text| {
                let value: serde_json::Value =
                    serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
                robot_from_json(&value).map_err(|e| e.to_string())
            },
            super::mutation::exercise,
        )
    });
    tally.assert_both("json", 100, 300);
}
