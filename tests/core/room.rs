//! Obstacles and collision checks (`core::room`): the exact distances against analytical values
//! and dense sampling, the pose check (what collides with what, by name), the fast verdict
//! against the full report, and the certified sweep of a motion that collides only between its
//! ends.

use cdpr::core::kinematics::ik;
use cdpr::core::room::distance::{box_box, point_box, segment_box, Cuboid};
use cdpr::core::room::sweep::{interpolate, sweep, Sweep};
use cdpr::core::room::{check, is_free, least_clearance, slack_up_to, Obstacle, Room};
use cdpr::core::Pose;
use nalgebra::{UnitQuaternion, Vector3};
use proptest::prelude::*;

use super::seed8;

#[test]
fn point_and_segment_distances_to_a_box_are_the_analytical_ones() {
    let h = Vector3::new(1.0, 2.0, 3.0);
    assert_eq!(point_box(&Vector3::new(4.0, 0.0, 0.0), &h), 3.0);
    assert!((point_box(&Vector3::new(4.0, 6.0, 0.0), &h) - 5.0).abs() < 1e-15);
    assert_eq!(point_box(&Vector3::new(0.5, 0.0, 0.0), &h), -0.5);
    // A segment parallel to a face, 2 m above it.
    let d = segment_box(
        &Vector3::new(-5.0, 0.0, 5.0),
        &Vector3::new(5.0, 0.0, 5.0),
        &h,
    );
    assert!((d - 2.0).abs() < 1e-15, "{d}");
    // A segment passing a corner edge diagonally: closest at the edge x = 1, y = 2.
    let d = segment_box(
        &Vector3::new(3.0, 2.0, -9.0),
        &Vector3::new(1.0, 4.0, 9.0),
        &h,
    );
    assert!((d - 2f64.sqrt()).abs() < 1e-12, "{d}");
    // Through the centre along z: as deep as the smallest half edge.
    let d = segment_box(
        &Vector3::new(0.0, 0.0, -9.0),
        &Vector3::new(0.0, 0.0, 9.0),
        &h,
    );
    assert!((d + 1.0).abs() < 1e-15, "{d}");
    // Two boxes 0.25 m apart along x; and the 45° box whose corner points at a face.
    let unit = |c: [f64; 3], yaw: f64| Cuboid {
        center: Vector3::from(c),
        half: Vector3::repeat(0.5),
        rotation: UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
    };
    assert!((box_box(&unit([0.0; 3], 0.0), &unit([1.25, 0.0, 0.0], 0.0)) - 0.25).abs() < 1e-12);
    let turned = box_box(
        &unit([0.0; 3], 0.0),
        &unit([2.0, 0.0, 0.0], 45f64.to_radians()),
    );
    assert!(
        (turned - (1.5 - 0.5 * 2f64.sqrt())).abs() < 1e-12,
        "{turned}"
    );
    // Overlapping by 0.1 m along x: minus the depth that pulls them apart.
    let d = box_box(&unit([0.0; 3], 0.0), &unit([0.9, 0.0, 0.0], 0.0));
    assert!((d + 0.1).abs() < 1e-12, "{d}");
}

fn vec3() -> impl Strategy<Value = Vector3<f64>> {
    (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The exact segment distance is the least of the point distances along the segment: no
    /// sample is closer, and the densest sampling comes within its step (the signed distance is
    /// 1-Lipschitz).
    #[test]
    fn segment_box_is_the_least_point_distance(
        p0 in vec3(), p1 in vec3(),
        h in (0.05..2.0f64, 0.05..2.0f64, 0.05..2.0f64)
    ) {
        let h = Vector3::new(h.0, h.1, h.2);
        let exact = segment_box(&p0, &p1, &h);
        let n = 4000;
        let sampled = (0..=n)
            .map(|k| point_box(&(p0 + (p1 - p0) * (k as f64 / n as f64)), &h))
            .fold(f64::INFINITY, f64::min);
        let step = (p1 - p0).norm() / n as f64;
        prop_assert!(exact <= sampled + 1e-12, "exact {exact} > sampled {sampled}");
        prop_assert!(exact >= sampled - step, "exact {exact} < sampled {sampled} - {step}");
    }

    /// Box to box: no point of a dense grid on one box is closer to the other than the distance,
    /// and the closest grid point is within the grid's resolution of it.
    #[test]
    fn box_box_is_the_least_distance_between_their_points(
        c in vec3(), yaw in -3.1..3.1f64, pitch in -1.5..1.5f64,
        h in (0.1..1.0f64, 0.1..1.0f64, 0.1..1.0f64)
    ) {
        let a = Cuboid { center: Vector3::zeros(), half: Vector3::new(0.5, 0.3, 0.2), rotation: UnitQuaternion::identity() };
        let b = Cuboid {
            center: c,
            half: Vector3::new(h.0, h.1, h.2),
            rotation: UnitQuaternion::from_euler_angles(0.3, pitch, yaw),
        };
        let exact = box_box(&a, &b);
        let n = 24;
        let mut sampled = f64::INFINITY;
        for i in 0..=n { for j in 0..=n { for k in 0..=n {
            let f = |m: usize| 2.0 * m as f64 / n as f64 - 1.0;
            let p = a.half.component_mul(&Vector3::new(f(i), f(j), f(k)));
            sampled = sampled.min(point_box(&b.to_local(&p), &b.half));
        }}}
        let res = (a.half * 2.0 / n as f64).norm() / 2.0;
        if exact > 0.0 {
            prop_assert!(exact <= sampled + 1e-12, "exact {exact} > sampled {sampled}");
            prop_assert!(exact >= sampled - res, "exact {exact} < sampled {sampled} - {res}");
        } else {
            // Overlapping: some point of a is inside b.
            prop_assert!(sampled <= res, "overlap {exact} but the points are {sampled} away");
        }
    }

    /// Boxes that a face axis separates by more than a margin are farther apart than it.
    #[test]
    fn boxes_apart_beyond_a_margin_are_farther_than_it(
        c in vec3(), h in (0.05..1.0f64, 0.05..1.0f64, 0.05..1.0f64),
        rpy in (-90.0..90.0f64, -60.0..60.0f64, -90.0..90.0f64), margin in 0.0..0.5f64
    ) {
        let a = Obstacle::new("a", [0.0; 3], [1.0, 0.6, 0.4], [10.0, -20.0, 30.0]).expect("box").cuboid;
        let b = Obstacle::new("b", [c.x, c.y, c.z], [2.0 * h.0, 2.0 * h.1, 2.0 * h.2], [rpy.0, rpy.1, rpy.2]).expect("box").cuboid;
        if a.apart_beyond(&b, margin) {
            prop_assert!(box_box(&a, &b) > margin, "{} ≤ {}", box_box(&a, &b), margin);
        }
        if box_box(&a, &b) <= 0.0 {
            prop_assert!(!a.apart_beyond(&b, 0.0));
        }
    }

    /// The slab test's verdict, whether a segment comes within a margin of a rotated box, is the
    /// exact distance's: a miss of the grown box is never a near segment, and a hit is decided by
    /// the distance. Many segments pass close (the margin is of the order of the gap).
    #[test]
    fn the_distance_below_a_margin_is_the_distance_where_it_is_below(
        a in vec3(), b in vec3(), half in (0.05..1.0f64, 0.05..1.0f64, 0.05..1.0f64),
        yaw in -90.0..90.0f64, pitch in -60.0..60.0f64, margin in 0.0..0.5f64
    ) {
        let o = Obstacle::new("b", [0.1, -0.2, 0.3], [2.0 * half.0, 2.0 * half.1, 2.0 * half.2], [15.0, pitch, yaw]).expect("box");
        let d = o.cuboid.segment_distance(&a, &b);
        prop_assert_eq!(o.segment_distance_below(&a, &b, margin), (d < margin).then_some(d));
    }

    /// The fast verdict is the full report's, on random poses among random boxes, and so is the
    /// sweep's capped slack.
    #[test]
    fn is_free_agrees_with_the_report(
        p in (-2.0..2.0f64, -2.0..2.0f64, 0.8..2.8f64), yaw in -30.0..30.0f64,
        boxes in proptest::collection::vec((vec3(), 0.1..1.5f64), 1..8)
    ) {
        let robot = seed8();
        let pose = Pose::from_rpy_deg([p.0, p.1, p.2], [0.0, 0.0, yaw]).expect("pose");
        let state = ik(&robot, &pose).expect("ik");
        let specs: Vec<Obstacle> = boxes
            .iter()
            .enumerate()
            .map(|(k, (c, s))| Obstacle::new(&format!("b{k}"), [c.x, c.y, c.z + 1.0], [*s; 3], [0.0, 0.0, 10.0 * k as f64]).expect("box"))
            .collect();
        let room = Room { obstacles: specs, clearance: 0.05 };
        let report = check(&robot, &pose, &state, &room);
        prop_assert_eq!(report.is_free(), is_free(&robot, &pose, &state, &room));
        // The least clearance folded over poses: the report's below what it is given.
        for below in [f64::INFINITY, 0.3, 0.0, -0.1] {
            let (least, full) = least_clearance(&robot, &pose, &state, &room, below);
            let want = below.min(report.min_clearance);
            prop_assert!((least - want).abs() < 1e-12, "below {}: {} vs {}", below, least, want);
            prop_assert_eq!(full.is_some(), !report.is_free());
        }
        // The sweep's capped slack: the report's where it is below the cap.
        for cap in [0.0, 0.05, 0.3, 10.0] {
            let slack = slack_up_to(&robot, &pose, &state, &room, cap);
            if report.is_free() {
                let want = (report.min_clearance - room.clearance).min(cap);
                let got = slack.expect("free");
                prop_assert!((got - want).abs() < 1e-12, "cap {}: {} vs {}", cap, got, want);
            } else {
                prop_assert!(slack.is_none());
            }
        }
    }
}

#[test]
fn a_box_across_cable_1_is_named_and_the_rest_is_free() {
    let robot = seed8();
    let pose = Pose::from_position(Vector3::new(0.0, 0.0, 1.0));
    let state = ik(&robot, &pose).expect("ik");
    let mid = (state.exit_point(&robot, 0) + state.platform_points_world[0]) / 2.0;
    let room = Room {
        obstacles: vec![
            Obstacle::new("rack A", [mid.x, mid.y, mid.z], [0.2, 0.2, 0.2], [0.0; 3]).expect("box"),
            // A pallet on the floor, 0.5 m below the fingers' underside (z = 1 - 0.4 - 0.1).
            Obstacle::new("pallet", [0.0, 0.0, -0.1], [1.0, 1.0, 0.2], [0.0; 3]).expect("box"),
        ],
        clearance: 0.05,
    };
    let report = check(&robot, &pose, &state, &room);
    assert_eq!(report.collisions.len(), 1, "{:?}", report.collisions);
    let c = &report.collisions[0];
    assert_eq!((c.cable, c.obstacle.as_str()), (Some(1), "rack A"));
    // The cable's axis passes through the box's centre: as deep as the half edge, plus its radius.
    let r = robot.cables[0].properties.diameter / 2.0;
    assert!((c.distance + 0.1 + r).abs() < 1e-9, "{}", c.distance);
    assert!(
        c.describe().starts_with("cable 1 hits 'rack A' (-0.1"),
        "{}",
        c.describe()
    );
    assert!(!is_free(&robot, &pose, &state, &room));
    // Without the rack: free, and the least clearance is the fingers' height above the pallet.
    let pallet = Room {
        obstacles: room.obstacles[1..].to_vec(),
        clearance: 0.05,
    };
    let report = check(&robot, &pose, &state, &pallet);
    assert!(report.is_free());
    assert!(
        (report.min_clearance - 0.5).abs() < 1e-9,
        "{}",
        report.min_clearance
    );
    // Lowered 0.47 m, the fingers come within 3 cm of the pallet: closer than the clearance.
    let low = Pose::from_position(Vector3::new(0.0, 0.0, 0.53));
    let report = check(&robot, &low, &ik(&robot, &low).expect("ik"), &pallet);
    let names: Vec<_> = report.collisions.iter().map(|c| c.body).collect();
    assert_eq!(names, [Some("finger 1"), Some("finger 2")]);
}

#[test]
fn a_wall_the_cables_cross_only_mid_move_is_found_between_the_free_ends() {
    let robot = seed8();
    let a = Pose::from_position(Vector3::new(-1.5, 0.0, 1.0));
    let b = Pose::from_position(Vector3::new(1.5, 0.0, 1.0));
    // A small box where cable 1's midpoint is half way through the move: free at both ends (the
    // cable's midpoint is 0.75 m away then), cut in the middle.
    let m = interpolate(&a, &b, 0.5);
    let sm = ik(&robot, &m).expect("ik");
    let c = (sm.exit_point(&robot, 0) + sm.platform_points_world[0]) / 2.0;
    let wall = Room {
        obstacles: vec![
            Obstacle::new("beam", [c.x, c.y, c.z], [0.1, 0.1, 0.1], [0.0; 3]).expect("box"),
        ],
        clearance: 0.0,
    };
    for p in [&a, &b] {
        assert!(check(&robot, p, &ik(&robot, p).expect("ik"), &wall).is_free());
    }
    let hit = match sweep(&robot, &wall, &a, &b, 1e-4).expect("sweep") {
        Sweep::Hits(t) => t,
        Sweep::Clear => panic!("the beam cuts the cables mid-move"),
    };
    let p = interpolate(&a, &b, hit);
    assert!(!check(&robot, &p, &ik(&robot, &p).expect("ik"), &wall).is_free());
    // Lower down, out of every cable's way: the whole move is certified clear.
    let floor = Room {
        obstacles: vec![
            Obstacle::new("low", [0.0, 0.0, 0.1], [0.1, 0.4, 0.1], [0.0; 3]).expect("box"),
        ],
        clearance: 0.05,
    };
    assert_eq!(
        sweep(&robot, &floor, &a, &b, 1e-4).expect("sweep"),
        Sweep::Clear
    );
}

#[test]
fn obstacles_files_read_merge_and_refuse_bad_boxes() {
    let text = r#"
clearance = 0.05
[[obstacle]]
name = "rack A"
center = [0.0, -2.4, 0.9]
size = [4.0, 1.0, 1.8]
[[obstacle]]
center = [2.0, 2.0, 0.5]
size = [0.4, 0.4, 1.0]
rpy = [0.0, 0.0, 30.0]
"#;
    let mut room = Room::from_toml(text, "shelves.toml").expect("valid");
    assert_eq!(room.obstacles.len(), 2);
    assert_eq!(room.obstacles[1].name, "obstacle 2");
    assert_eq!(room.clearance, 0.05);
    let (lo, hi) = room.obstacles[0].bounds(0.0);
    assert!(
        (lo - Vector3::new(-2.0, -2.9, 0.0)).norm() < 1e-12
            && (hi - Vector3::new(2.0, -1.9, 1.8)).norm() < 1e-12
    );
    let other = Room::from_toml(
        "[[obstacle]]\ncenter = [0, 0, 0]\nsize = [1, 1, 1]\n",
        "b.toml",
    )
    .expect("valid");
    room.merge(other);
    assert_eq!(room.obstacles[2].name, "obstacle 3");
    for (bad, says) in [
        (
            "[[obstacle]]\ncenter = [0, 0, 0]\nsize = [0, 1, 1]\n",
            "size x must be a positive length",
        ),
        (
            "[[obstacle]]\ncenter = [0, 0, 1e9]\nsize = [1, 1, 1]\n",
            "center z",
        ),
        ("clearance = -1\n", "clearance must lie in 0..10 m"),
        (
            "[[obstacle]]\ncentre = [0, 0, 0]\nsize = [1, 1, 1]\n",
            "unknown field `centre`",
        ),
        (
            "[[obstacle]]\ncenter = [0, 0, nan]\nsize = [1, 1, 1]\n",
            "center z",
        ),
    ] {
        let e = Room::from_toml(bad, "bad.toml").expect_err(bad).to_string();
        assert!(e.contains(says) && e.contains("bad.toml"), "{bad}: {e}");
    }
}

mod planning {
    use super::*;
    use cdpr::core::room::plan::{plan_path, PlanOptions, Validity};
    use cdpr::core::room::sweep::sweep;
    use cdpr::core::tension::TensionMethod;

    fn machine_room() -> Room {
        Room {
            obstacles: vec![
                Obstacle::new("machine", [0.0, 0.0, 0.6], [0.7, 0.7, 1.2], [0.0; 3]).expect("box"),
            ],
            clearance: 0.05,
        }
    }

    fn robot() -> cdpr::core::Robot {
        seed8().with_payload_mass(150.0).expect("payload")
    }

    #[test]
    fn a_path_around_the_machine_is_valid_at_every_pose_and_move_and_repeats_with_its_seed() {
        let (robot, room) = (robot(), machine_room());
        let start = Pose::from_position(Vector3::new(-1.2, -0.8, 1.5));
        let goal = Pose::from_position(Vector3::new(1.2, 0.8, 1.5));
        let opts = PlanOptions {
            seed: 7,
            ..PlanOptions::default()
        };
        // The straight move hits the machine (its fingers pass 0.1 m below the top).
        let mid = interpolate(&start, &goal, 0.5);
        assert!(!check(&robot, &mid, &ik(&robot, &mid).expect("ik"), &room).is_free());
        let p = plan_path(&robot, &room, &start, &goal, &opts).expect("plans");
        assert!(p.found(), "{:?}", p.reason);
        assert_eq!((p.path[0], *p.path.last().expect("goal")), (start, goal));
        assert!(p.path.len() >= 3 && p.length > (goal.position - start.position).norm());
        let mut v = Validity::new(&robot, &room, TensionMethod::ExactQp, 0.05);
        for w in p.path.windows(2) {
            assert!(v.pose(&w[0]) && v.pose(&w[1]));
            assert_eq!(
                sweep(&robot, &room, &w[0], &w[1], 1e-4).expect("sweep"),
                Sweep::Clear
            );
            // Dense poses along each move are free too (an independent look at the certificate).
            for k in 0..=200 {
                let q = interpolate(&w[0], &w[1], k as f64 / 200.0);
                let r = check(&robot, &q, &ik(&robot, &q).expect("ik"), &room);
                assert!(r.is_free() && r.min_clearance >= room.clearance - 1e-9);
            }
        }
        let again = plan_path(&robot, &room, &start, &goal, &opts).expect("plans");
        assert_eq!(again.path, p.path);
    }

    /// A long low block across the room (x in ±0.5 m, 1 m high, 6 m long in y) between two
    /// poses 1 m up: the platform and its fingers (0.5 m below its centre, ±0.3 m along x) go
    /// over it, so the platform centre's shortest path is up to (∓0.8, 1.55) (the block grown by
    /// the body and the 5 cm clearance), across and down: 2 √(1.2² + 0.55²) + 1.6 = 4.2400 m.
    /// The planned path is never shorter and, for three seeds, within 5 % of it.
    #[test]
    fn a_path_over_a_block_is_within_5_percent_of_the_shortest() {
        let robot = robot();
        let room = Room {
            obstacles: vec![
                Obstacle::new("block", [0.0, 0.0, 0.5], [1.0, 6.0, 1.0], [0.0; 3]).expect("box"),
            ],
            clearance: 0.05,
        };
        let start = Pose::from_position(Vector3::new(-2.0, 0.0, 1.0));
        let goal = Pose::from_position(Vector3::new(2.0, 0.0, 1.0));
        let shortest = 2.0 * (1.2f64.powi(2) + 0.55f64.powi(2)).sqrt() + 1.6;
        for seed in 1..=3 {
            let opts = PlanOptions {
                seed,
                ..PlanOptions::default()
            };
            let p = plan_path(&robot, &room, &start, &goal, &opts).expect("plans");
            assert!(p.found(), "{:?}", p.reason);
            eprintln!("seed {seed}: {:.4} m (shortest {shortest:.4} m)", p.length);
            assert!(
                p.length >= shortest * (1.0 - 1e-3),
                "{} < {shortest}",
                p.length
            );
            assert!(p.length <= shortest * 1.05, "{} vs {shortest}", p.length);
        }
    }

    /// Restarts: the first search is the seed's own, the shortest path of all is kept, the
    /// checks and the time add up, and the same options give the same path. In the warehouse
    /// bay seed 4's first search goes the long way (measured 5.016 m); three searches find a
    /// shorter one (4.642 m).
    #[test]
    fn restarts_keep_the_shortest_of_independent_searches() {
        let robot = robot();
        let room = Room::read(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/rooms/warehouse.toml"),
        )
        .expect("the bay");
        let start = Pose::from_position(Vector3::new(-1.5, -1.0, 0.7));
        let goal = Pose::from_position(Vector3::new(1.5, 1.0, 0.7));
        let opts = |restarts| PlanOptions {
            seed: 4,
            restarts,
            ..PlanOptions::default()
        };
        let one = plan_path(&robot, &room, &start, &goal, &opts(1)).expect("plans");
        let three = plan_path(&robot, &room, &start, &goal, &opts(3)).expect("plans");
        let again = plan_path(&robot, &room, &start, &goal, &opts(3)).expect("plans");
        assert!(one.found() && three.found());
        eprintln!(
            "seed 4: one search {:.4} m, three {:.4} m",
            one.length, three.length
        );
        assert!(
            three.length < 0.97 * one.length,
            "{} vs {}",
            three.length,
            one.length
        );
        assert!(three.validity_checks > 2 * one.validity_checks);
        assert_eq!(three.path, again.path);
        let mut v = Validity::new(&robot, &room, TensionMethod::ExactQp, 0.05);
        for w in three.path.windows(2) {
            assert!(v.pose(&w[0]) && v.motion(&w[0], &w[1]));
        }
    }

    #[test]
    fn a_search_cut_short_by_its_time_limit_says_so() {
        let (robot, room) = (robot(), machine_room());
        let start = Pose::from_position(Vector3::new(-1.2, -0.8, 1.5));
        let goal = Pose::from_position(Vector3::new(1.2, 0.8, 1.5));
        let opts = PlanOptions {
            time_limit: 0.0,
            ..PlanOptions::default()
        };
        let p = plan_path(&robot, &room, &start, &goal, &opts).expect("searches");
        assert!(!p.found() && p.path.is_empty() && p.length == 0.0);
        let why = p.reason.expect("a reason");
        assert!(why.contains("within the time limit of 0 s"), "{why}");
        assert!(p.validity_checks > 0);
    }
}

/// A box written as a mesh (an OBJ of its 8 corners and 12 triangles) is judged as the box: the
/// same least clearance (to 1e-9 m), the same collisions and the same fast verdict, at 60 random
/// poses among a rotated box; a mesh file's errors name the obstacle.
#[test]
fn a_box_as_a_mesh_is_judged_as_the_box() {
    let robot = seed8();
    let boxed = Obstacle::new(
        "crate",
        [0.4, -0.3, 0.8],
        [0.9, 0.6, 0.7],
        [5.0, -10.0, 30.0],
    )
    .expect("box");
    let corners = boxed.cuboid.corners();
    let mut obj = String::new();
    for c in &corners {
        obj.push_str(&format!("v {:.17e} {:.17e} {:.17e}\n", c.x, c.y, c.z));
    }
    // The six faces as quads (1-based OBJ indices).
    for f in super::common::BOX_FACES {
        obj.push_str(&format!(
            "f {} {} {} {}\n",
            f[0] + 1,
            f[1] + 1,
            f[2] + 1,
            f[3] + 1
        ));
    }
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("crate.obj"), obj).expect("write");
    let text = "clearance = 0.05\n[[obstacle]]\nname = \"crate\"\nmesh = \"crate.obj\"\n";
    std::fs::write(dir.path().join("room.toml"), text).expect("write");
    let meshed = Room::read(&dir.path().join("room.toml")).expect("a mesh room");
    let mesh = meshed.obstacles[0].mesh.as_ref().expect("a mesh");
    assert_eq!(mesh.triangles().len(), 12);
    assert!(mesh.is_closed());
    let boxes = Room {
        obstacles: vec![boxed],
        clearance: 0.05,
    };
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut r = |a: f64, b: f64| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        a + (b - a) * ((x >> 11) as f64 / (1u64 << 53) as f64)
    };
    let (mut hit, mut free) = (0, 0);
    for _ in 0..60 {
        let pose = Pose::from_rpy_deg(
            [r(-1.5, 1.5), r(-1.5, 1.5), r(0.9, 2.5)],
            [0.0, 0.0, r(-40.0, 40.0)],
        )
        .expect("pose");
        let state = ik(&robot, &pose).expect("ik");
        let (a, b) = (
            check(&robot, &pose, &state, &boxes),
            check(&robot, &pose, &state, &meshed),
        );
        let d = (a.min_clearance - b.min_clearance).abs();
        // Inside, the box's depth is exact and the mesh's is its corners' (both negative).
        if a.min_clearance >= 0.0 {
            assert!(d < 1e-9, "{} vs {}", a.min_clearance, b.min_clearance);
        } else {
            assert!(b.min_clearance < 0.0);
        }
        let parts = |r: &cdpr::core::room::CollisionReport| {
            r.collisions
                .iter()
                .map(|c| (c.part(), c.obstacle.clone()))
                .collect::<Vec<_>>()
        };
        assert_eq!(parts(&a), parts(&b));
        assert_eq!(is_free(&robot, &pose, &state, &meshed), b.is_free());
        // The sweep's capped slack walks the mesh's tree as the box's distance.
        let capped = |room: &Room| slack_up_to(&robot, &pose, &state, room, 0.3);
        match (capped(&boxes), capped(&meshed)) {
            (Some(x), Some(y)) => assert!((x - y).abs() < 1e-9, "{x} vs {y}"),
            (x, y) => assert_eq!(x.is_none(), y.is_none()),
        }
        if a.is_free() {
            free += 1;
        } else {
            hit += 1;
        }
    }
    assert!(hit > 5 && free > 5, "{hit} hit, {free} free");
    for (spec, says) in [
        (
            "mesh = \"missing.stl\"\n",
            "obstacle 'm': cannot read mesh file",
        ),
        ("mesh = \"crate.obj\"\ncenter = [0, 0, 0]\n", "not both"),
        (
            "mesh = \"crate.obj\"\nscale = 0.0\n",
            "scale must be a positive number",
        ),
        (
            "center = [0, 0, 0]\nsize = [1, 1, 1]\nscale = 2.0\n",
            "position and scale are for a mesh",
        ),
        ("rpy = [0, 0, 0]\n", "give center and size (a box) or mesh"),
    ] {
        let text = format!("[[obstacle]]\nname = \"m\"\n{spec}");
        std::fs::write(dir.path().join("bad.toml"), &text).expect("write");
        let e = Room::read(&dir.path().join("bad.toml"))
            .expect_err(spec)
            .to_string();
        assert!(e.contains(says), "{spec}: {e}");
    }
}
