//! `cdpr workspace` and `workspace-merge`: CSV, PLY and JSON outputs, shards, options, output files checked first, signals.

use super::*;

#[test]
fn workspace_streams_csv_ply_and_json() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("ws.csv");
    let out = cdpr(&[
        "workspace",
        "--resolution",
        "6",
        "--out",
        &csv.to_string_lossy(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert_eq!(text.lines().count(), 1 + 216);
    assert!(text.starts_with("x,y,z,inside_frame,feasible,margin_n"));
    let feasible = text
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(4) == Some("1"))
        .count();
    let ply = dir.path().join("ws.ply");
    assert!(cdpr(&[
        "workspace",
        "--resolution",
        "6",
        "--out",
        &ply.to_string_lossy()
    ])
    .status
    .success());
    let ply_text = std::fs::read_to_string(&ply).expect("ply");
    assert!(
        ply_text.contains(&format!("element vertex {feasible}\n")),
        "{}",
        &ply_text[..300]
    );
    assert_eq!(
        ply_text.lines().skip_while(|l| *l != "end_header").count() - 1,
        feasible
    );
    let json_path = dir.path().join("ws.json");
    let summary = json(&[
        "workspace",
        "--resolution",
        "6",
        "--json",
        "--out",
        &json_path.to_string_lossy(),
    ]);
    assert_eq!(summary["points"], 216);
    // The known count: the bottom and top layers (z = 0.29 and 3.21 m) put the 0.6 m platform
    // outside the frame; every other point holds the weight.
    assert_eq!(feasible, 144);
    assert_eq!(summary["feasible"].as_u64(), Some(feasible as u64));
    let full: Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).expect("json")).expect("valid");
    assert_eq!(full["points"].as_array().map(Vec::len), Some(216));
    // No temporary files are left behind.
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 3);
    bad_input(
        &["workspace", "--out", "ws.txt"],
        "must end in .csv, .ply or .json",
    );
    bad_input(
        &["workspace", "--resolution", "0", "--out", "x.csv"],
        "at least 1",
    );
}

/// Output files are checked before any work, never the same for two outputs, written through
/// links, and no temporary is left.
#[test]
fn workspace_output_files_are_checked_first() {
    let dir = tempfile::tempdir().expect("dir");
    let keep = dir.path().join("keep.csv");
    std::fs::write(&keep, "precious").expect("write");
    let k = keep.to_str().expect("utf-8");
    bad_input(
        &[
            "workspace",
            "--resolution",
            "4",
            "--out",
            k,
            "--png",
            "/nonexistent/x.png",
        ],
        "does not exist",
    );
    assert_eq!(std::fs::read_to_string(&keep).expect("read"), "precious");
    bad_input(
        &["workspace", "--resolution", "4", "--out", k, "--png", k],
        "must end in .png",
    );
    bad_input(
        &[
            "workspace",
            "--resolution",
            "4",
            "--out",
            "/nonexistent/dir/x.csv",
        ],
        "does not exist",
    );
    assert_eq!(std::fs::read_to_string(&keep).expect("read"), "precious");
    #[cfg(unix)]
    {
        let target = dir.path().join("target.csv");
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&target, &link).expect("symlink");
        let out = cdpr(&[
            "workspace",
            "--resolution",
            "4",
            "--feasibility-only",
            "--out",
            link.to_str().expect("utf-8"),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(std::fs::symlink_metadata(&link)
            .expect("link")
            .file_type()
            .is_symlink());
        let csv = std::fs::read_to_string(&target).expect("through the link");
        assert_eq!(csv.lines().count(), 1 + 64);
        // --out and --png naming one file (through a link) are refused.
        let png = dir.path().join("pic.png");
        let alias = dir.path().join("alias.csv");
        std::os::unix::fs::symlink(&png, &alias).expect("symlink");
        bad_input(
            &[
                "workspace",
                "--resolution",
                "4",
                "--out",
                alias.to_str().expect("utf-8"),
                "--png",
                png.to_str().expect("utf-8"),
            ],
            "name the same file",
        );
        assert!(!png.exists());
    }
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    assert!(
        names.iter().all(|n| !n.starts_with('.')),
        "temporaries left: {names:?}"
    );
}

/// SIGTERM or SIGINT during a workspace run removes the temporary output and exits 128 + signal.
#[cfg(unix)]
#[test]
fn a_signal_during_workspace_leaves_no_temporary() {
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        let dir = tempfile::tempdir().expect("dir");
        let out = dir.path().join("big.csv");
        let mut child = Command::new(env!("CARGO_BIN_EXE_cdpr"))
            .args([
                "workspace",
                "--resolution",
                "400",
                "--threads",
                "1",
                "--out",
                out.to_str().expect("utf-8"),
            ])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("spawn");
        // Wait until the temporary exists (the run takes minutes in all).
        let mut seen = false;
        for _ in 0..400 {
            let n = std::fs::read_dir(dir.path()).expect("dir").count();
            if n > 0 {
                seen = true;
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(25));
        }
        assert!(seen, "no temporary appeared");
        std::thread::sleep(std::time::Duration::from_millis(200));
        let killed = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .expect("kill");
        assert!(killed.success());
        let status = child.wait().expect("wait");
        assert_eq!(status.code(), Some(code), "SIG{signal}");
        let left: Vec<_> = std::fs::read_dir(dir.path())
            .expect("dir")
            .filter_map(|e| e.ok())
            .map(|e| e.file_name())
            .collect();
        assert!(left.is_empty(), "SIG{signal} left {left:?}");
    }
}

/// The workspace options that had no test: --method clarabel, --tilt, --step, --cable-diameter.
#[test]
fn workspace_options_change_the_counts_as_they_should() {
    let base = workspace_summary(&["--resolution", "6"]);
    assert_eq!(
        (
            base["feasible"].as_u64(),
            base["feasible_without_interference"].as_u64()
        ),
        (Some(144), Some(144))
    );
    let clarabel = workspace_summary(&["--resolution", "6", "--method", "clarabel"]);
    assert_eq!(clarabel["feasible"], base["feasible"]);
    // Every roll and pitch of ±10° must hold too: fewer points.
    let tilt = workspace_summary(&["--resolution", "6", "--tilt", "10", "--tilt-samples", "2"]);
    assert_eq!(tilt["feasible"].as_u64(), Some(120));
    let step = workspace_summary(&["--step", "1.0"]);
    assert_eq!(step["counts"], serde_json::json!([7, 7, 4]));
    assert_eq!(step["points"], 196);
    // 0.5 m thick cables touch each other everywhere.
    let thick = workspace_summary(&["--resolution", "6", "--cable-diameter", "0.5"]);
    assert_eq!(thick["feasible"].as_u64(), Some(144));
    assert_eq!(thick["feasible_without_interference"].as_u64(), Some(0));
    bad_input(
        &["workspace", "--cable-diameter", "-1", "--out", "a.csv"],
        "must not be negative",
    );
}

/// Shards 1..3 of an uneven grid (1000 points with four orientations: 334 + 333 + 333), merged in
/// any order, are byte for byte the unsharded CSV; every way of getting the parts wrong is one
/// line and exit 2.
#[test]
fn workspace_shards_merge_into_the_unsharded_csv() {
    let dir = tempfile::tempdir().expect("dir");
    let d = dir.path();
    let grid = ["--resolution", "10", "--tilt", "5", "--tilt-samples", "2"];
    let whole = workspace_csv(d, "all.csv", &grid);
    let part = |k: &str| {
        d.join(format!("part-{k}.csv"))
            .to_string_lossy()
            .to_string()
    };
    for k in ["1", "2", "3"] {
        let shard = format!("{k}/3");
        let mut args = grid.to_vec();
        args.extend(["--shard", shard.as_str(), "--threads", k]);
        let bytes = workspace_csv(d, &format!("part-{k}.csv"), &args);
        let text = String::from_utf8_lossy(&bytes);
        let first = text.lines().next().expect("a line");
        let want = ["0..334", "334..667", "667..1000"][k.parse::<usize>().expect("k") - 1];
        assert!(
            first.starts_with(&format!(
                "# cdpr workspace shard {k}/3 points {want} of 1000 settings {{"
            )),
            "{first}"
        );
    }
    let merged = d.join("merged.csv").to_string_lossy().to_string();
    let out = cdpr(&[
        "workspace-merge",
        &part("3"),
        &part("1"),
        &part("2"),
        "--out",
        &merged,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("merged 3 shards: 1000 points"));
    assert!(
        std::fs::read(&merged).expect("merged") == whole,
        "merged CSV differs from the unsharded one"
    );

    // The summary of a shard counts its own points and says which they are.
    let v = json(&[
        "workspace",
        "--resolution",
        "10",
        "--tilt",
        "5",
        "--tilt-samples",
        "2",
        "--shard",
        "2/3",
        "--json",
        "--out",
        &part("2"),
    ]);
    assert_eq!(v["shard"], "2/3");
    assert_eq!(v["range"], serde_json::json!([334, 667]));
    assert_eq!(v["points"], 333);
    let feasible_rows = String::from_utf8_lossy(&std::fs::read(part("2")).expect("part"))
        .lines()
        .skip(2)
        .filter(|l| l.split(',').nth(4) == Some("1"))
        .count();
    assert_eq!(v["feasible"].as_u64(), Some(feasible_rows as u64));

    // Bad shards on the command line.
    let bad_out = d.join("x.csv").to_string_lossy().to_string();
    for (shard, needle) in [
        ("0/3", "1 ≤ K ≤ N"),
        ("4/3", "1 ≤ K ≤ N"),
        ("two", "write K/N"),
        ("1/0", "write K/N"),
        ("1 /4", "write K/N"),
        ("+1/4", "write K/N"),
        ("1/ 4", "write K/N"),
    ] {
        bad_input(
            &[
                "workspace",
                "--resolution",
                "4",
                "--shard",
                shard,
                "--out",
                &bad_out,
            ],
            needle,
        );
    }
    bad_input(
        &[
            "workspace",
            "--resolution",
            "1",
            "--shard",
            "1/2",
            "--out",
            &bad_out,
        ],
        "at most 1 shards",
    );
    let ply = d.join("x.ply").to_string_lossy().to_string();
    bad_input(
        &[
            "workspace",
            "--resolution",
            "4",
            "--shard",
            "1/2",
            "--out",
            &ply,
        ],
        "--shard writes CSV parts",
    );
    // Bad parts for the merge.
    let merge = |parts: &[&str], needle: &str| {
        let mut args = vec!["workspace-merge"];
        args.extend_from_slice(parts);
        args.extend(["--out", bad_out.as_str()]);
        bad_input(&args, needle);
    };
    merge(&[&part("1"), &part("3")], "shard 2 of 3 is missing");
    merge(&[&part("1")], "shards 2, 3 of 3 are missing");
    merge(
        &[&part("1"), &part("1"), &part("2"), &part("3")],
        "shard 1/3 is given twice",
    );
    let all = d.join("all.csv").to_string_lossy().to_string();
    merge(&[&all], "is not a workspace shard");
    let mut other = grid.to_vec();
    other[3] = "10";
    other.extend(["--shard", "2/3"]);
    workspace_csv(d, "other-2.csv", &other);
    let other = d.join("other-2.csv").to_string_lossy().to_string();
    merge(&[&part("1"), &other, &part("3")], "other settings than");
    merge(&[&part("1"), &other, &part("3")], "tilt_deg (5.0 vs 10.0)");
    let four = d.join("four.csv").to_string_lossy().to_string();
    let mut args = grid.to_vec();
    args.extend(["--shard", "2/4"]);
    workspace_csv(d, "four.csv", &args);
    merge(&[&part("1"), &four, &part("3")], "different runs");
    // A part cut short (a job killed while writing would leave no file; an edited one might).
    let text = std::fs::read_to_string(part("2")).expect("part");
    let cut: Vec<&str> = text.lines().collect();
    let short = d.join("short-2.csv");
    std::fs::write(&short, cut[..cut.len() - 1].join("\n") + "\n").expect("write");
    let short = short.to_string_lossy().to_string();
    merge(
        &[&part("1"), &short, &part("3")],
        "has 332 rows, shard 2/3 has 333 points",
    );
    bad_input(
        &[
            "workspace-merge",
            &part("1"),
            &part("2"),
            &part("3"),
            "--out",
            &part("2"),
        ],
        "is also one of the parts",
    );
    assert!(!d.join("x.csv").exists(), "no output from a failed merge");
}

/// `workspace-merge` parses every field of every row (#23 item 5): a changed coordinate, swapped
/// rows, a NaN margin, a 5000-digit number or a flag that is not 0/1 is one line and exit 2, and
/// nothing is written; the untouched parts still merge into the unsharded CSV.
#[test]
fn workspace_merge_refuses_edited_rows() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = |name: &str| dir.path().join(name).display().to_string();
    for k in 1..=2 {
        let shard = format!("{k}/2");
        let out = path(&format!("part-{k}.csv"));
        let o = cdpr(&[
            "workspace",
            "--resolution",
            "6",
            "--shard",
            &shard,
            "--out",
            &out,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let original = std::fs::read_to_string(path("part-1.csv")).expect("part 1");
    let lines: Vec<&str> = original.lines().collect();
    // Lines 0 and 1 are the shard line and the header; rows from line 2 on.
    let edit = |f: &dyn Fn(&mut Vec<String>)| {
        let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        f(&mut l);
        std::fs::write(path("part-1.csv"), l.join("\n") + "\n").expect("write");
    };
    let field = |l: &mut Vec<String>, row: usize, k: usize, v: &str| {
        let mut f: Vec<String> = l[row + 2].split(',').map(String::from).collect();
        f[k] = v.to_string();
        l[row + 2] = f.join(",");
    };
    let merged = path("all.csv");
    let merge = [&path("part-1.csv"), &path("part-2.csv"), "--out", &merged];
    let run = |says: &str| {
        let mut args = vec!["workspace-merge"];
        args.extend_from_slice(&merge);
        bad_input(&args, says);
        assert!(!std::path::Path::new(&merged).exists(), "nothing written");
    };
    edit(&|l| field(l, 0, 0, "-2.915000"));
    run("row 1: x = -2.915 is not grid point 0's x");
    edit(&|l| l.swap(2, 3));
    run("row 1: x = ");
    edit(&|l| field(l, 4, 5, "nan"));
    run("row 5: margin_n 'nan' is not a finite number");
    edit(&|l| field(l, 4, 7, &"9".repeat(5000)));
    run("row 5: min_cable_distance_m has 5000 characters");
    edit(&|l| field(l, 3, 4, "2"));
    run("row 4: feasible '2' is not 0 or 1");
    std::fs::write(path("part-1.csv"), &original).expect("restore");
    let mut args = vec!["workspace-merge"];
    args.extend_from_slice(&merge);
    let o = cdpr(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
