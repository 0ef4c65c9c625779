//! Rendering tests: shader validation (no GPU) and snapshot tests of whole pictures.
//!
//! Each snapshot test assesses one scenario with the core ([`cdpr::core::assess`]), renders it
//! offscreen at 640×400 with the egui legend, and compares it with `tests/snapshots/NAME.png` (`egui_kittest::image_snapshot_options`;
//! a small per-pixel threshold and a few differing pixels are allowed, for other GPUs and Mesa
//! versions). `UPDATE_SNAPSHOTS=1 cargo test --test render` rewrites the references; on a mismatch
//! `NAME.new.png` and `NAME.diff.png` appear beside them. Without any graphics adapter the snapshot
//! tests fail and say what to install: they never pass by skipping.

use std::path::Path;
use std::process::Command;

use cdpr::core::grasp::{GraspMethod, GraspRequest};
use cdpr::core::model_file::load_robot;
use cdpr::core::tension::TensionMethod;
use cdpr::core::{assess, Pose, Scenario, Wrench};
use cdpr::render::load::LoadLayer;
use cdpr::render::offscreen::SnapshotView;
use cdpr::render::scene::Layers;
use cdpr::render::{ColorMap, Offscreen, SceneStyle, SnapshotRequest, ViewPreset};
use egui_kittest::SnapshotOptions;

/// Every shader parses and validates with naga.
#[test]
fn shaders_validate() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).expect("shaders/ exists") {
        let path = entry.expect("dir entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("wgsl") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("readable shader");
        let module = naga::front::wgsl::parse_str(&text)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&text)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        count += 1;
    }
    assert!(count >= 3, "expected the shaders in {}", dir.display());
}

/// One state to picture.
struct Case {
    robot: &'static str,
    position: Option<[f64; 3]>,
    rpy: [f64; 3],
    wrench: [f64; 6],
    gravity: bool,
    method: TensionMethod,
    color_range: Option<(f32, f32)>,
    view: ViewPreset,
    /// Solve this grasp and draw its contact-force arrows.
    grasp: Option<GraspRequest>,
    /// A camera other than the preset `view`.
    camera: Option<SnapshotView>,
}

impl Default for Case {
    fn default() -> Self {
        Self {
            robot: "seed8",
            position: None,
            rpy: [0.0; 3],
            wrench: [0.0; 6],
            gravity: true,
            method: TensionMethod::Qp,
            color_range: None,
            view: ViewPreset::Iso,
            grasp: None,
            camera: None,
        }
    }
}

fn offscreen() -> Offscreen {
    match Offscreen::new() {
        Ok(o) => o,
        // A missing adapter must fail the test, with the packages to install.
        Err(e) => panic!("snapshot tests need a graphics adapter: {e}"),
    }
}

fn render(case: &Case) -> image::RgbaImage {
    render_on(&mut offscreen(), case)
}

fn render_on(off: &mut Offscreen, case: &Case) -> image::RgbaImage {
    let robot = load_robot(case.robot).expect("built-in robot");
    let h = robot.home_position;
    let pose =
        Pose::from_rpy_deg(case.position.unwrap_or([h.x, h.y, h.z]), case.rpy).expect("pose");
    let assessment = assess(&Scenario {
        wrench: Wrench::from_array(case.wrench).expect("wrench"),
        gravity: case.gravity,
        method: case.method,
        grasp: case.grasp,
        ..Scenario::new(robot, pose)
    });
    eprintln!("adapter: {}", off.gpu().adapter_name());
    off.snapshot(&SnapshotRequest {
        assessment: &assessment,
        layers: Layers {
            grasp_arrows: case.grasp.is_some(),
            // The load arrows, as `cdpr snapshot` and the viewer draw them.
            load: Some(LoadLayer {
                applied: Wrench::from_array(case.wrench).expect("wrench"),
                gravity: case.gravity,
            }),
            ..Layers::default()
        },
        style: SceneStyle {
            color_range: case.color_range.and_then(|(lo, hi)| ColorMap::new(lo, hi)),
            ..SceneStyle::default()
        },
        view: case.camera.unwrap_or(SnapshotView::Preset(case.view)),
        size: [640, 400],
        overlay: true,
    })
    .expect("render")
}

fn check(case: &Case, name: &str) {
    let image = render(case);
    let options = SnapshotOptions::new().threshold(0.6).max_failed_pixels(40);
    egui_kittest::image_snapshot_options(&image, name, &options);
}

#[test]
fn snapshot_seed8_home() {
    check(&Case::default(), "seed8_home");
}

#[test]
fn snapshot_seed8_tilted() {
    let case = Case {
        position: Some([1.0, -0.8, 1.5]),
        rpy: [10.0, -5.0, 20.0],
        ..Case::default()
    };
    check(&case, "seed8_tilted");
}

#[test]
fn snapshot_seed8_outside_limits() {
    // A large sideways force: the pseudo-inverse pushes some cables below 0 N.
    let case = Case {
        wrench: [1500.0, 600.0, 0.0, 0.0, 0.0, 0.0],
        method: TensionMethod::Pinv,
        ..Case::default()
    };
    check(&case, "seed8_pinv_outside_limits");
}

/// An applied moment about z, seen from near: the arc turns counter-clockwise seen from above
/// and ends in a cone twice as long as it is wide (it read as a round blob when the head took the
/// renderer's share of that short last piece).
#[test]
fn snapshot_seed8_moment_arc() {
    let case = Case {
        wrench: [0.0, 0.0, 0.0, 0.0, 0.0, 50.0],
        camera: Some(SnapshotView::Orbit {
            azimuth_deg: -60.0,
            elevation_deg: 35.0,
            distance: 3.0,
        }),
        ..Case::default()
    };
    check(&case, "seed8_moment_arc");
}

#[test]
fn snapshot_seed8_qp_infeasible() {
    let case = Case {
        wrench: [6000.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ..Case::default()
    };
    check(&case, "seed8_qp_infeasible");
}

#[test]
fn snapshot_seed6() {
    check(
        &Case {
            robot: "seed6",
            ..Case::default()
        },
        "seed6_home",
    );
}

#[test]
fn snapshot_ipanema2_front() {
    check(
        &Case {
            robot: "ipanema2",
            view: ViewPreset::Front,
            ..Case::default()
        },
        "ipanema2_front",
    );
}

#[test]
fn snapshot_color_range_by_hand() {
    let case = Case {
        position: Some([1.0, -0.8, 1.5]),
        rpy: [10.0, -5.0, 20.0],
        color_range: Some((150.0, 450.0)),
        ..Case::default()
    };
    check(&case, "seed8_color_range");
}

#[test]
fn snapshot_seed8_grasp_arrows() {
    // The gripper holds 5 kg with a squeeze of 60 N per finger: one arrow per contact, drawn in 3D
    // over the fingers (green: the grasp holds), seen from close by.
    let case = Case {
        position: Some([0.0, 0.0, 2.2]),
        camera: Some(SnapshotView::Orbit {
            azimuth_deg: -35.0,
            elevation_deg: 15.0,
            distance: 4.5,
        }),
        grasp: Some(GraspRequest {
            object_mass: 5.0,
            com_offset: nalgebra::Vector3::zeros(),
            mu: 0.5,
            gamma: 0.01,
            squeeze: Some(60.0),
            method: GraspMethod::Socp,
        }),
        ..Case::default()
    };
    check(&case, "seed8_grasp_arrows");
}

/// Mean absolute difference per channel of two pictures of one size (0..255).
fn mean_difference(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    let sum: u64 = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| u64::from(x.abs_diff(*y)))
        .sum();
    sum as f64 / a.as_raw().len() as f64
}

#[test]
fn the_fxaa_path_of_cpu_adapters_stays_close_to_the_msaa_picture() {
    use cdpr::render::renderer::Antialiasing;
    let gpu = || cdpr::render::Gpu::headless().expect("a graphics adapter");
    let case = Case {
        position: Some([1.0, -0.8, 1.5]),
        rpy: [10.0, -5.0, 20.0],
        ..Case::default()
    };
    let msaa = render(&case);
    let fxaa = render_on(
        &mut Offscreen::with_antialiasing(gpu(), Antialiasing::Fxaa),
        &case,
    );
    let out = Path::new(env!("CARGO_TARGET_TMPDIR"));
    fxaa.save(out.join("seed8_tilted_fxaa.png")).expect("write");
    // Same picture: background, frame, cables and legend where they were...
    let d = mean_difference(&msaa, &fxaa);
    assert!(
        d < 1.5,
        "FXAA differs from MSAA by {d:.2} per channel on average"
    );
    // ...but smoothed: edges are not left as hard as with one plain sample per pixel. Count the
    // pixels that differ strongly from the MSAA picture: FXAA has far fewer than no AA would.
    let strong = |img: &image::RgbaImage| {
        img.pixels()
            .zip(msaa.pixels())
            .filter(|(p, q)| p.0.iter().zip(q.0).any(|(a, b)| a.abs_diff(b) > 60))
            .count()
    };
    let fxaa_strong = strong(&fxaa);
    assert!(
        fxaa_strong < 2500,
        "{fxaa_strong} pixels far from the MSAA picture"
    );
    assert!(
        fxaa != msaa,
        "the FXAA path must be a different picture (one sample per pixel)"
    );
}

#[test]
fn pictures_are_deterministic() {
    // The same scene twice, on a fresh device and on one that drew another picture in between.
    let home = Case::default();
    let other = Case {
        wrench: [6000.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ..Case::default()
    };
    let a = render(&home);
    let mut off = offscreen();
    let _ = render_on(&mut off, &other);
    let b = render_on(&mut off, &home);
    assert!(a == b, "two renders of the same scene differ");
}

fn cdpr(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args(args)
        .output()
        .expect("cdpr runs")
}

#[test]
fn snapshot_command_writes_a_png() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("home.png");
    let o = cdpr(&[
        "snapshot",
        "--gravity",
        "--size",
        "320x200",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&out).expect("a PNG").to_rgba8();
    assert_eq!(img.dimensions(), (320, 200));
    // Only the PNG is left: the temporary file was renamed.
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 1);
}

#[test]
fn snapshot_command_errors_are_one_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("x.png");
    let out = out.to_str().expect("utf-8 path");
    let bad_dir = dir.path().join("missing/dir/x.png");
    let cases: [(&[&str], &str); 5] = [
        (&["snapshot", "--size", "0x100", "--out", out], "zero side"),
        (&["snapshot", "--size", "12x", "--out", out], "WIDTHxHEIGHT"),
        (
            &["snapshot", "--size", "100000x100", "--out", out],
            "largest texture",
        ),
        (
            &["snapshot", "--color-range", "5,1", "--out", out],
            "LO < HI",
        ),
        (
            &[
                "snapshot",
                "--size",
                "64x64",
                "--out",
                bad_dir.to_str().expect("utf-8"),
            ],
            "cannot write",
        ),
    ];
    one_line_errors(&cases);
}

/// Each command exits 2 with one error line that contains its words, and no panic.
fn one_line_errors(cases: &[(&[&str], &str)]) {
    for (args, needle) in cases {
        let o = cdpr(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(
            err.trim()
                .lines()
                .filter(|l| l.starts_with("error"))
                .count(),
            1,
            "{err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn view_flag_errors_are_one_line_before_any_window() {
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_cdpr"))
            .args(args)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .expect("cdpr runs")
    };
    let cases: [(&[&str], &str); 5] = [
        (&["view", "--size", "12x"], "WIDTHxHEIGHT"),
        (&["view", "--size", "100x100"], "outside 320..16384"),
        (
            &["view", "--frame-stats", "/no/such/dir/stats.json"],
            "does not exist",
        ),
        (&["view", "--frame-stats", "/tmp"], "not a file name"),
        (&["view", "--size", "1280x720"], "no display"),
    ];
    for (args, needle) in cases {
        let o = run(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

/// `cdpr snapshot` from the command line gives the reference pictures (the same pixels as the
/// library path above): the default load is the weight, `--view` (an orthographic top view),
/// `--color-range` and `--camera` reach the picture.
#[test]
fn snapshot_command_matches_the_references() {
    let dir = tempfile::tempdir().expect("temp dir");
    let options = SnapshotOptions::new().threshold(0.6).max_failed_pixels(40);
    let cases: [(&[&str], &str); 4] = [
        (&["--method", "qp"], "seed8_home"),
        // The orthographic top view (front, top, side… are orthographic, as in the viewer).
        (&["--method", "qp", "--view", "top"], "seed8_top"),
        (
            &["--method", "qp", "--robot", "ipanema2", "--view", "front"],
            "ipanema2_front",
        ),
        (
            &[
                "--method",
                "qp",
                "--position",
                "1,-0.8,1.5",
                "--rpy",
                "10,-5,20",
                "--color-range",
                "150,450",
            ],
            "seed8_color_range",
        ),
    ];
    for (flags, name) in cases {
        let out = dir.path().join(format!("{name}.png"));
        let mut args = vec![
            "snapshot",
            "--size",
            "640x400",
            "--out",
            out.to_str().expect("utf-8"),
        ];
        args.extend_from_slice(flags);
        let o = cdpr(&args);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let img = image::open(&out).expect("a PNG").to_rgba8();
        egui_kittest::image_snapshot_options(&img, name, &options);
    }
    // --camera: an orbit from straight above differs from the iso preset.
    let iso = dir.path().join("iso.png");
    let top = dir.path().join("top.png");
    for (path, extra) in [(&iso, None), (&top, Some("0,89,25"))] {
        let mut args = vec![
            "snapshot",
            "--size",
            "160x100",
            "--no-ui",
            "--out",
            path.to_str().expect("utf-8"),
        ];
        if let Some(c) = extra {
            args.extend_from_slice(&["--camera", c]);
        }
        let o = cdpr(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let a = image::open(&iso).expect("png").to_rgba8();
    let b = image::open(&top).expect("png").to_rgba8();
    let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    assert!(differing > 1000, "--camera changed only {differing} pixels");
}

/// `cdpr snapshot --obstacles`: the warehouse bay's shelves translucent, the machine the fingers
/// hit in red with the fingers red, and the collision on the status line and stdout.
#[test]
fn snapshot_draws_the_obstacles_and_what_hits_them() {
    let dir = tempfile::tempdir().expect("temp dir");
    let options = SnapshotOptions::new().threshold(0.6).max_failed_pixels(40);
    let (with, without) = (dir.path().join("with.png"), dir.path().join("without.png"));
    let run = |out: &std::path::Path, room: bool| {
        let mut args = vec![
            "snapshot",
            "--size",
            "640x400",
            "--method",
            "qp",
            "--position",
            "0,0,1.6",
            "--out",
            out.to_str().expect("utf-8"),
        ];
        if room {
            args.extend_from_slice(&["--obstacles", "assets/rooms/warehouse.toml"]);
        }
        let o = cdpr(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let said = run(&with, true);
    assert!(
        said.contains("status collision: finger 1 hits 'machine' (-0.100 m)"),
        "{said}"
    );
    run(&without, false);
    let a = image::open(&with).expect("png").to_rgba8();
    let b = image::open(&without).expect("png").to_rgba8();
    // Reddish pixels (the machine and the fingers) appear only with the room.
    let red = |img: &image::RgbaImage| {
        img.pixels()
            .filter(|p| p[0] > 150 && u32::from(p[1]) + u32::from(p[2]) < 2 * u32::from(p[0]) - 100)
            .count()
    };
    assert!(red(&a) > red(&b) + 500, "{} vs {}", red(&a), red(&b));
    egui_kittest::image_snapshot_options(&a, "seed8_warehouse", &options);
}

/// A mesh obstacle (assets/rooms/tank.toml, a 192-triangle OBJ) is drawn translucent where it
/// stands, red when something hits it: the tank under the platform's fingers, and the same tank
/// free (drawn in grey) with the platform high above it. Compared with a reference.
#[test]
fn snapshot_draws_a_mesh_obstacle_red_when_hit() {
    let dir = tempfile::tempdir().expect("temp dir");
    let options = SnapshotOptions::new().threshold(0.6).max_failed_pixels(40);
    let shot = |name: &str, position: &str| {
        let out = dir.path().join(name);
        let o = cdpr(&[
            "snapshot",
            "--size",
            "640x400",
            "--method",
            "qp",
            "--position",
            position,
            "--obstacles",
            "assets/rooms/tank.toml",
            "--out",
            out.to_str().expect("utf-8"),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (
            image::open(&out).expect("png").to_rgba8(),
            String::from_utf8_lossy(&o.stdout).to_string(),
        )
    };
    let (hit, said) = shot("hit.png", "1.5,-1.5,1.0");
    assert!(
        said.contains("status collision") && said.contains("'tank'"),
        "{said}"
    );
    let (free, said) = shot("free.png", "1.5,-1.5,2.2");
    assert!(said.contains("status feasible"), "{said}");
    let reddish = |img: &image::RgbaImage| {
        img.pixels()
            .filter(|p| p[0] > 150 && u32::from(p[1]) + u32::from(p[2]) < 2 * u32::from(p[0]) - 100)
            .count()
    };
    assert!(
        reddish(&hit) > reddish(&free) + 500,
        "{} vs {}",
        reddish(&hit),
        reddish(&free)
    );
    egui_kittest::image_snapshot_options(&hit, "seed8_tank_mesh", &options);
}

/// `cdpr snapshot` draws the load arrows (the references above show the weight, and the applied
/// force where there is one); `--no-load-arrows` leaves them out and changes nothing else.
#[test]
fn snapshot_draws_the_load_arrows_unless_told_not_to() {
    let dir = tempfile::tempdir().expect("temp dir");
    let shot = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let mut args = vec![
            "snapshot",
            "--size",
            "320x200",
            "--wrench",
            "300,0,0,0,0,40",
            "--gravity",
            "--out",
            out.to_str().expect("utf-8"),
        ];
        args.extend_from_slice(extra);
        let o = cdpr(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        image::open(&out).expect("a PNG").to_rgba8()
    };
    let with = shot("with.png", &[]);
    let without = shot("without.png", &["--no-load-arrows"]);
    let differing = with
        .pixels()
        .zip(without.pixels())
        .filter(|(p, q)| p != q)
        .count();
    assert!(
        differing > 150,
        "the arrows changed only {differing} pixels"
    );
    // The arrows' own colours (force yellow, weight violet) are only in the picture with them.
    let has = |img: &image::RgbaImage, c: [u8; 4]| {
        img.pixels().any(|p| {
            p.0.iter()
                .zip(c)
                .take(3)
                .all(|(a, b)| (i32::from(*a) - i32::from(b)).abs() <= 12)
        })
    };
    use cdpr::render::load::palette::{FORCE, WEIGHT};
    assert!(has(&with, FORCE) && has(&with, WEIGHT));
    assert!(!has(&without, WEIGHT), "no violet without the weight arrow");
}

/// Output files: a wrong extension is refused before any work, a symbolic link is written
/// through, and stdout on a full device is exit status 1 with one line.
#[test]
fn snapshot_output_files_and_stdout() {
    let dir = tempfile::tempdir().expect("temp dir");
    let txt = dir.path().join("x.txt");
    let o = cdpr(&[
        "snapshot",
        "--size",
        "64x64",
        "--out",
        txt.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("must end in .png"));
    assert!(!txt.exists());
    #[cfg(unix)]
    {
        let target = dir.path().join("real.png");
        let link = dir.path().join("link.png");
        std::os::unix::fs::symlink(&target, &link).expect("symlink");
        let o = cdpr(&[
            "snapshot",
            "--size",
            "64x48",
            "--out",
            link.to_str().expect("utf-8"),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(std::fs::symlink_metadata(&link)
            .expect("link")
            .file_type()
            .is_symlink());
        assert_eq!(
            image::open(&target).expect("png").to_rgba8().dimensions(),
            (64, 48)
        );
        if std::path::Path::new("/dev/full").exists() {
            let full = std::fs::File::create("/dev/full").expect("/dev/full");
            let o = Command::new(env!("CARGO_BIN_EXE_cdpr"))
                .args([
                    "snapshot",
                    "--size",
                    "32x32",
                    "--out",
                    target.to_str().expect("utf-8"),
                ])
                .stdout(full)
                .output()
                .expect("runs");
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(1), "{err}");
            assert!(
                err.contains("cannot write to stdout") && err.trim().lines().count() == 1,
                "{err}"
            );
        }
        // Nothing but the picture and the link is left.
        assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 2);
    }
}

/// `snapshot --task --at`: the pick-and-place's path (coloured by margin, white via markers) and
/// the pose at 1.2 s, matching the reference; the pose drawn is the trajectory's sample there;
/// bad uses are one-line errors.
#[test]
fn snapshot_of_a_task_draws_its_path_and_the_pose_at_a_time() {
    let dir = tempfile::tempdir().expect("temp dir");
    let task = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/tasks/pick_place.toml");
    let out = dir.path().join("pick_place.png");
    let out = out.to_str().expect("utf-8");
    let o = cdpr(&[
        "snapshot",
        "--task",
        task,
        "--at",
        "1.2",
        "--camera=-60,30,17",
        "--size",
        "640x400",
        "--out",
        out,
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The sample at 1.2 s, computed here the way the viewer and `cdpr trajectory` do.
    let t = cdpr::core::trajectory::Task::read(Path::new(task)).expect("task");
    let robot = t.load_robot(None).expect("robot");
    let cdpr::core::trajectory::TaskRun::Timed {
        samples,
        trajectory,
        ..
    } = t.run(&robot).expect("planned")
    else {
        panic!("the example task has a timing")
    };
    use cdpr::core::PlannedMotion;
    let k = samples.index_at(1.2);
    let p = samples.states[k].pose.position;
    assert!(
        stdout.contains(&format!(
            "t = 1.200 s of {:.3} s, sample feasible",
            trajectory.duration()
        )),
        "{stdout}"
    );
    let img = image::open(out).expect("a PNG").to_rgba8();
    egui_kittest::image_snapshot_options(
        &img,
        "seed8_pick_place",
        &SnapshotOptions::new().threshold(0.6).max_failed_pixels(40),
    );
    // The state pictured is that sample's (its pose and the dynamic wrench's tensions).
    let a = assess(
        &samples
            .scenario_at(k, &robot, TensionMethod::ExactQp)
            .expect("k"),
    );
    assert_eq!(a.pose.position, p);
    let shown = &a.solution.as_ref().expect("solution").tensions;
    for (x, y) in shown.iter().zip(samples.tensions_at(k)) {
        assert!((x - y).abs() < 1e-6 * (1.0 + y.abs()), "{x} vs {y}");
    }
    let cases: [(&[&str], &str); 4] = [
        (
            &["snapshot", "--task", task, "--at", "99", "--out", out],
            "runs from 0 to",
        ),
        (
            &["snapshot", "--at", "1", "--out", out],
            "give it with --task",
        ),
        (
            &[
                "snapshot",
                "--task",
                task,
                "--position",
                "1,1,1",
                "--out",
                out,
            ],
            "cannot be used with",
        ),
        (
            &["snapshot", "--task", "/nonexistent/t.toml", "--out", out],
            "cannot read task file",
        ),
    ];
    one_line_errors(&cases);
}

/// CoGiRo with the 0.1 m swivelling pulleys of its WireX file: the built-in model with
/// `pulley_radius = 0.1` added to its `[cable_properties]`, written into `dir`.
fn cogiro_with_pulleys(dir: &Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/robots/cogiro.toml"
    ))
    .expect("cogiro.toml");
    let text = text.replacen(
        "[cable_properties]",
        "[cable_properties]\npulley_radius = 0.1",
        1,
    );
    assert!(text.contains("pulley_radius = 0.1"));
    let file = dir.join("cogiro_pulleys.toml");
    std::fs::write(&file, text).expect("written");
    file
}

/// `snapshot --cable-model catenary`: CoGiRo's cables drawn as their catenaries (sag ×30 so that
/// the 17 mm sags show), its pulleys as wheels, the model in the status line; to scale the sag is
/// about a pixel; bad uses are one-line errors.
#[test]
fn snapshot_with_catenary_cables_and_pulleys() {
    let dir = tempfile::tempdir().expect("temp dir");
    let robot = cogiro_with_pulleys(dir.path());
    let robot = robot.to_str().expect("utf-8");
    let shot = |name: &str, flags: &[&str]| {
        let out = dir.path().join(format!("{name}.png"));
        let mut args = vec![
            "snapshot",
            "--robot",
            robot,
            "--size",
            "640x400",
            "--out",
            out.to_str().expect("utf-8"),
        ];
        args.extend_from_slice(flags);
        let o = cdpr(&args);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        (
            image::open(&out).expect("a PNG").to_rgba8(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
        )
    };
    let (sagging, stdout) = shot(
        "catenary",
        &["--cable-model", "catenary", "--sag-exaggeration", "30"],
    );
    assert!(
        stdout.contains("cable model catenary, status feasible"),
        "{stdout}"
    );
    egui_kittest::image_snapshot_options(
        &sagging,
        "cogiro_catenary_pulleys",
        &SnapshotOptions::new().threshold(0.6).max_failed_pixels(40),
    );
    let (to_scale, _) = shot("to_scale", &["--cable-model", "catenary", "--no-ui"]);
    let (ideal, stdout) = shot("ideal", &["--no-ui"]);
    assert!(stdout.contains("cable model ideal"), "{stdout}");
    let (big, _) = shot(
        "big",
        &[
            "--cable-model",
            "catenary",
            "--sag-exaggeration",
            "30",
            "--no-ui",
        ],
    );
    let differing = |a: &image::RgbaImage, b: &image::RgbaImage| {
        a.pixels()
            .zip(b.pixels())
            .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 40))
            .count()
    };
    // To scale a 17 mm sag on a 15 m robot is about a pixel (the curves differ from the straight
    // cables by their rim); ×30 moves whole cables.
    let (near, far) = (differing(&ideal, &to_scale), differing(&to_scale, &big));
    assert!(near > 0 && far > 1000 && far > 2 * near, "{near} {far}");
    let out = dir.path().join("bad.png");
    let out = out.to_str().expect("utf-8");
    one_line_errors(&[
        (
            &["snapshot", "--sag-exaggeration", "10", "--out", out],
            "give it with --cable-model catenary",
        ),
        (
            &[
                "snapshot",
                "--cable-model",
                "catenary",
                "--sag-exaggeration",
                "0",
                "--out",
                out,
            ],
            "outside 0 < F <= 1000",
        ),
        (
            &["snapshot", "--cable-model", "rubber", "--out", out],
            "unknown cable model",
        ),
    ]);
}

/// `cdpr workspace --png --png-surface`: IPAnema 2's feasible region as the viewer's translucent
/// surface around the feasible grid points, with the home position marked (checked against a
/// reference picture); asking for it on a grid above 256³ points is refused in one line.
#[test]
fn snapshot_of_the_workspace_surface_from_the_command_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("surface.png");
    let ply = dir.path().join("w.ply");
    let o = cdpr(&[
        "workspace",
        "--robot",
        "ipanema2",
        "--resolution",
        "16",
        "--out",
        ply.to_str().expect("utf-8"),
        "--png",
        png.to_str().expect("utf-8"),
        "--png-surface",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&png).expect("a PNG").to_rgba8();
    let options = SnapshotOptions::new().threshold(0.6).max_failed_pixels(40);
    egui_kittest::image_snapshot_options(&img, "ipanema2_workspace_surface", &options);
    one_line_errors(&[(
        &[
            "workspace",
            "--resolution",
            "300",
            "--out",
            ply.to_str().expect("utf-8"),
            "--png",
            png.to_str().expect("utf-8"),
            "--png-surface",
        ],
        "--png-surface draws grids of up to 256³ points",
    )]);
}

/// Without `XDG_RUNTIME_DIR` (headless servers, cron) `snapshot` prints only its own line: Mesa's
/// warning about the variable, twice, is gone (#23 item 9), and no runtime folder is left behind.
#[test]
fn snapshot_without_a_runtime_dir_prints_only_its_own_words() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("a.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args([
            "snapshot",
            "--size",
            "64x48",
            "--out",
            out.to_str().expect("utf-8"),
        ])
        .env_remove("XDG_RUNTIME_DIR")
        .env("TMPDIR", dir.path())
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(String::from_utf8_lossy(&o.stderr), "");
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .expect("dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with("cdpr-runtime-"))
        .collect();
    assert!(left.is_empty(), "a runtime folder was left: {left:?}");
}
