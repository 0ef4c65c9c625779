//! `cdpr workspace`: the wrench-feasible workspace over a grid, streamed to CSV, PLY or JSON.
//!
//! The grid is evaluated by [`crate::core::workspace::explore`] in chunks (rayon inside a chunk),
//! and each chunk is written before the next is computed, so memory stays flat for any grid size.
//! PLY needs its point count in the header: the points go to a temporary file first, then the
//! header and the points are copied into the output. Every output is written to a temporary file
//! in the output's folder and renamed into place at the end (no half-written files). With
//! `--shard K/N` only that shard's points are evaluated, and the CSV starts with the line that
//! `cdpr workspace-merge` checks (`workspace_merge.rs`).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::atomic_file::{check_output, same_file, AtomicFile};

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Vector3;
use serde_json::{json, Value};

use crate::core::cable::CableModel;
#[cfg(feature = "gui")]
use crate::core::workspace::feasible_surface;
use crate::core::workspace::{
    explore_range, margin_scale, shard_range, tilt_orientations, FeasibilityMethod, PointResult,
    WorkspaceGrid, WorkspaceOptions, WorkspaceSummary, WorkspaceWrench,
};

use super::args::{check_count, parse_array, CableModelArg, LoadArg, RobotArg};
use super::output::num;
use super::workspace_merge::{parse_shard, robot_fingerprint, shard_line, CSV_HEADER};
use super::{CliError, CliResult};
use crate::core::limits::{MAX_RESOLUTION, MAX_THREADS, MAX_TILT_SAMPLES};
use crate::fixed_text::push_fixed;
use crate::workspace_export::{
    ply_header, push_ply_vertex, push_ply_vertex_colored, COLLISION_COLOR,
};

/// Arguments of `cdpr workspace`.
#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    #[command(flatten)]
    robot: RobotArg,
    /// Platform orientation roll,pitch,yaw in degrees (default 0,0,0).
    #[arg(long, value_name = "R,P,Y", allow_hyphen_values = true)]
    rpy: Option<String>,
    /// Total-orientation workspace: every roll and pitch offset in ±DEG must be feasible.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    tilt: Option<String>,
    /// Tilt samples per axis, 2 to 64 (with --tilt; 2 means ±DEG, 3 means −DEG, 0, +DEG).
    #[arg(
        long,
        default_value_t = 3,
        value_name = "K",
        allow_hyphen_values = true
    )]
    tilt_samples: usize,
    #[command(flatten)]
    load: LoadArg,
    #[command(flatten)]
    cable_model: CableModelArg,
    /// Points per axis over the frame's box, 1 to 1024.
    #[arg(
        long,
        value_name = "N",
        conflicts_with = "step",
        default_value_t = 32,
        allow_hyphen_values = true
    )]
    resolution: usize,
    /// Grid spacing in m (instead of --resolution; at most 1024 points per axis).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    step: Option<String>,
    /// Feasibility method: exact (fast exact solver) or clarabel (interior point, for comparison).
    #[arg(long, default_value = "exact", value_name = "exact|clarabel")]
    method: String,
    /// Worker threads, 1 to 256 (default: all cores).
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    threads: Option<usize>,
    /// Cable diameter for the interference test, m.
    #[arg(
        long,
        default_value = "0.01",
        value_name = "M",
        allow_hyphen_values = true
    )]
    cable_diameter: String,
    /// Feasibility only: skip the capacity margin, wrench closure and interference.
    #[arg(long)]
    feasibility_only: bool,
    #[command(flatten)]
    room: super::args::RoomArg,
    /// Output file: .csv (every point), .ply (feasible points, coloured by margin) or .json.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Also write a PNG picture of the feasible points drawn by the project's renderer.
    #[cfg(feature = "gui")]
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Draw the feasible region in the --png picture as a closed translucent surface around the
    /// feasible grid points (with the home position marked) instead of points; grids up to
    /// 256³ points.
    #[cfg(feature = "gui")]
    #[arg(long, requires = "png")]
    png_surface: bool,
    /// Evaluate only shard K of N (contiguous ranges of the grid, in grid order) for batch
    /// schedulers; CSV only; `cdpr workspace-merge` joins the N parts into the unsharded CSV.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

/// The largest grid `--png-surface` takes (a byte a point for the feasibility field).
#[cfg(feature = "gui")]
const PNG_SURFACE_MAX_POINTS: usize = 256 * 256 * 256;

#[derive(Clone, Copy, PartialEq)]
enum Format {
    Csv,
    Ply,
    Json,
}

fn number(what: &str, text: &str) -> Result<f64, CliError> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| CliError::input(format!("{what}: '{text}' is not a finite number")))
}

fn create(path: &Path) -> Result<(AtomicFile, BufWriter<File>), CliError> {
    AtomicFile::create(path).map_err(CliError::internal)
}

/// One CSV row (with its newline) of a point: numbers with 6 decimals, an absent value empty.
fn csv_line(line: &mut Vec<u8>, r: &PointResult) {
    let flag = |b: bool| if b { b'1' } else { b'0' };
    for v in [r.position.x, r.position.y, r.position.z] {
        push_fixed(line, v, 6);
        line.push(b',');
    }
    line.extend_from_slice(&[flag(r.inside_frame), b',', flag(r.feasible), b',']);
    if let Some(m) = r.margin {
        push_fixed(line, m, 6);
    }
    line.extend_from_slice(&[b',', flag(r.wrench_closure), b',']);
    if let Some(d) = r.min_cable_distance {
        push_fixed(line, d, 6);
    }
    line.extend_from_slice(&[b',', flag(r.interference), b',', flag(r.collision), b'\n']);
}

/// Runs `cdpr workspace`.
pub fn run(a: &WorkspaceArgs) -> CliResult {
    // Every output path is checked before any work (and before anything is overwritten).
    let out_path =
        check_output("--out", &a.out, &["csv", "ply", "json"]).map_err(CliError::input)?;
    let format = match out_path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("ply") => Format::Ply,
        Some("json") => Format::Json,
        _ => Format::Csv,
    };
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    if shard.is_some() && format != Format::Csv {
        return Err(CliError::input(
            "--shard writes CSV parts (--out part-K.csv); a .ply or .json output needs the whole grid in one run",
        ));
    }
    #[cfg(feature = "gui")]
    let png_path =
        match &a.png {
            Some(_) if shard.is_some() => return Err(CliError::input(
                "--png draws the whole workspace: give it to an unsharded run, not with --shard",
            )),
            Some(png) => {
                let p = check_output("--png", png, &["png"]).map_err(CliError::input)?;
                if same_file(&out_path, &p) {
                    return Err(CliError::input(format!(
                        "--out and --png name the same file '{}'; give two files",
                        png.display()
                    )));
                }
                Some(p)
            }
            None => None,
        };
    #[cfg(not(feature = "gui"))]
    let _ = same_file;
    let robot = a.robot.load()?;
    let rpy = match &a.rpy {
        Some(t) => parse_array::<3>("--rpy", t)?.map(f64::to_radians),
        None => [0.0; 3],
    };
    let tilt = a
        .tilt
        .as_deref()
        .map(|t| number("--tilt", t))
        .transpose()?
        .unwrap_or(0.0);
    if !(0.0..=90.0).contains(&tilt) {
        return Err(CliError::input(format!(
            "--tilt must be between 0 and 90 degrees, got {tilt}"
        )));
    }
    let wrench = a.load.load()?;
    let model = a.cable_model.model()?;
    let method = match a.method.as_str() {
        "exact" => FeasibilityMethod::Exact,
        "clarabel" => FeasibilityMethod::Clarabel,
        other => {
            return Err(CliError::input(format!(
                "unknown workspace method '{other}'; choose exact or clarabel"
            )))
        }
    };
    let cable_diameter = number("--cable-diameter", &a.cable_diameter)?;
    if cable_diameter < 0.0 {
        return Err(CliError::input("--cable-diameter must not be negative"));
    }
    let grid = match &a.step {
        Some(s) => {
            let step = number("--step", s)?;
            let (lo, hi) = robot.frame_bounds();
            let widest = (hi - lo).max();
            if step > 0.0 && widest / step > MAX_RESOLUTION as f64 + 0.5 {
                return Err(CliError::input(format!(
                    "--step {} m gives {:.0} points along the widest side ({widest:.3} m); at most {MAX_RESOLUTION} per axis",
                    crate::core::error::Short(step),
                    (widest / step).round()
                )));
            }
            WorkspaceGrid::with_step(&robot, step)?
        }
        None => WorkspaceGrid::with_resolution(
            &robot,
            check_count("--resolution", a.resolution, 1, MAX_RESOLUTION, 0)?,
        )?,
    };
    if tilt > 0.0 {
        // K² orientations of 32 bytes each, all checked at every point.
        check_count(
            "--tilt-samples",
            a.tilt_samples,
            2,
            MAX_TILT_SAMPLES,
            32 * a.tilt_samples as u128,
        )?;
    }
    if grid.counts.iter().any(|&c| c > MAX_RESOLUTION) {
        return Err(CliError::input(format!(
            "the grid would have {} x {} x {} points; at most {MAX_RESOLUTION} per axis (use a larger --step or a smaller --resolution)",
            grid.counts[0], grid.counts[1], grid.counts[2]
        )));
    }
    let options = WorkspaceOptions {
        orientations: tilt_orientations(rpy, tilt.to_radians(), a.tilt_samples),
        wrench,
        method,
        margin: !a.feasibility_only,
        closure: !a.feasibility_only,
        interference: !a.feasibility_only,
        cable_diameter,
        room: a.room.room()?,
    };
    let range = match shard {
        Some((k, n)) => {
            shard_range(grid.len(), k, n).map_err(|e| CliError::input(format!("--shard: {e}")))?
        }
        None => 0..grid.len(),
    };
    let threads = match a.threads {
        // Each worker reserves a 2 MiB stack.
        Some(k) => check_count("--threads", k, 1, MAX_THREADS, 2 << 20)?,
        None => std::thread::available_parallelism()
            .map_or(1, usize::from)
            .min(MAX_THREADS),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::internal(format!("cannot start {threads} threads: {e}")))?;

    let bar = ProgressBar::new(range.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} workspace [{bar:40}] {pos}/{len} points ({eta} left)",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let (out_file, mut out) = create(&out_path)?;
    // PLY body first goes to a side file (its header needs the count).
    let ply_body = if format == Format::Ply {
        Some(create(&out_path.with_extension("ply.body"))?)
    } else {
        None
    };
    let (mut body_file, mut body) = match ply_body {
        Some((f, w)) => (Some(f), Some(w)),
        None => (None, None),
    };
    // A write that fails once the work runs (a full disk) is a failure, not bad input.
    let io_err =
        |e: std::io::Error| CliError::internal(format!("cannot write '{}': {e}", a.out.display()));
    let margin_scale = margin_scale(&robot);
    #[cfg(feature = "gui")]
    let mut picture: Vec<(Vector3<f64>, f64, bool)> = Vec::new();
    #[cfg(feature = "gui")]
    let picture_stride = (grid.len() / 40_000).max(1);
    // The feasibility of every grid point, for the picture's surface.
    #[cfg(feature = "gui")]
    let mut mask: Vec<bool> = if a.png_surface {
        if grid.len() > PNG_SURFACE_MAX_POINTS {
            return Err(CliError::input(format!(
                "--png-surface draws grids of up to 256³ points; this one has {}: lower --resolution or leave --png-surface out",
                grid.len()
            )));
        }
        vec![false; grid.len()]
    } else {
        Vec::new()
    };
    #[cfg(not(feature = "gui"))]
    let _ = Vector3::<f64>::zeros;

    match format {
        Format::Csv => {
            if let Some((k, n)) = shard {
                let settings = json!({
                    "robot": robot.name,
                    "model": robot_fingerprint(&robot),
                    "grid": { "lo": [grid.lo.x, grid.lo.y, grid.lo.z], "hi": [grid.hi.x, grid.hi.y, grid.hi.z], "counts": grid.counts },
                    "rpy_deg": rpy.map(f64::to_degrees),
                    "tilt_deg": tilt,
                    "tilt_samples": if tilt > 0.0 { json!(a.tilt_samples) } else { Value::Null },
                    "load": load_json(&wrench),
                    "method": a.method,
                    "cable_model": model.name(),
                    "feasibility_only": a.feasibility_only,
                    "cable_diameter": cable_diameter,
                    // Shards of different rooms must not merge.
                    "obstacles": options.room.obstacles.iter().map(|o| {
                        let c = &o.cuboid;
                        let mesh = o.mesh.as_ref().map(|m| json!([m.triangles().len(), m.fingerprint()]));
                        json!([o.name, c.center.as_slice(), c.half.as_slice(), [c.rotation.w, c.rotation.i, c.rotation.j, c.rotation.k], mesh])
                    }).collect::<Vec<_>>(),
                    "clearance": options.room.clearance,
                });
                writeln!(out, "{}", shard_line(k, n, &range, grid.len(), &settings))
                    .map_err(io_err)?;
            }
            writeln!(out, "{CSV_HEADER}").map_err(io_err)?;
        }
        Format::Json => {
            let head = json!({
                "robot": robot.name,
                "grid": { "lo": [grid.lo.x, grid.lo.y, grid.lo.z], "hi": [grid.hi.x, grid.hi.y, grid.hi.z], "counts": grid.counts },
                "orientations": options.orientations.len(),
            });
            let head = head.to_string();
            write!(out, "{}, \"points\": [", &head[..head.len() - 1]).map_err(io_err)?;
        }
        Format::Ply => {}
    }
    let mut first = true;
    let mut line: Vec<u8> = Vec::with_capacity(128);
    let mut feasible_written = 0usize;
    let mut index = 0usize;
    let sink = |chunk: &[PointResult]| -> Result<(), CliError> {
        for r in chunk {
            let p = r.position;
            match format {
                Format::Csv => {
                    line.clear();
                    csv_line(&mut line, r);
                    out.write_all(&line).map_err(io_err)?;
                }
                Format::Json => {
                    let v = json!({
                        "position": [p.x, p.y, p.z], "inside_frame": r.inside_frame, "feasible": r.feasible,
                        "margin": r.margin.map(num), "wrench_closure": r.wrench_closure,
                        "min_cable_distance": r.min_cable_distance.map(num), "interference": r.interference, "collision": r.collision,
                    });
                    write!(out, "{}{}", if first { "" } else { "," }, v).map_err(io_err)?;
                    first = false;
                }
                Format::Ply => {
                    if let (true, Some(b)) = (r.feasible, body.as_mut()) {
                        line.clear();
                        let m = r.margin.unwrap_or(0.0);
                        if r.collision {
                            push_ply_vertex_colored(&mut line, [p.x, p.y, p.z], m, COLLISION_COLOR);
                        } else {
                            push_ply_vertex(&mut line, [p.x, p.y, p.z], m, margin_scale);
                        }
                        b.write_all(&line).map_err(io_err)?;
                        feasible_written += 1;
                    }
                }
            }
            #[cfg(feature = "gui")]
            if r.feasible && index.is_multiple_of(picture_stride) {
                picture.push((p, r.margin.unwrap_or(0.0), r.collision));
            }
            #[cfg(feature = "gui")]
            if let Some(m) = mask.get_mut(index) {
                *m = r.feasible;
            }
            index += 1;
        }
        Ok(())
    };
    let progress = |done: usize| bar.set_position(done as u64);
    let summary: WorkspaceSummary = pool.install(|| {
        explore_range(
            &robot,
            &grid,
            range.clone(),
            &options,
            model,
            16_384,
            &progress,
            sink,
        )
    })?;
    bar.finish_and_clear();

    match format {
        Format::Csv => {}
        Format::Json => {
            let s = summary_json(&robot.name, &grid, &summary, model);
            write!(out, "], \"summary\": {s}}}").map_err(io_err)?;
        }
        Format::Ply => {
            out.write_all(ply_header(&robot.name, feasible_written).as_bytes())
                .map_err(io_err)?;
            if let (Some(f), Some(b)) = (body_file.take(), body.take()) {
                let tmp = f.temporary().to_path_buf();
                drop(b.into_inner().map_err(|e| io_err(e.into_error()))?);
                let mut reader = File::open(&tmp).map_err(io_err)?;
                std::io::copy(&mut reader, &mut out).map_err(io_err)?;
                drop(f);
            }
        }
    }
    out_file.commit(out).map_err(CliError::internal)?;

    #[cfg(feature = "gui")]
    if let Some(png) = &png_path {
        let surface = if a.png_surface {
            Some(feasible_surface(&grid, &mask).map_err(|e| CliError::internal(e.to_string()))?)
        } else {
            None
        };
        super::workspace_png::write(
            &robot,
            &options,
            &picture,
            surface.as_ref(),
            margin_scale,
            png,
        )?;
    }

    let shard_text = shard.map(|(k, n)| format!("{k}/{n}"));
    if a.json {
        let mut s = summary_json(&robot.name, &grid, &summary, model);
        if let (Some(t), Value::Object(m)) = (&shard_text, &mut s) {
            m.insert("shard".into(), json!(t));
            m.insert("range".into(), json!([range.start, range.end]));
        }
        crate::outln!("{s}");
    } else {
        if let Some(t) = &shard_text {
            crate::outln!(
                "shard {t}: points {}..{} of the {}-point grid",
                range.start,
                range.end,
                grid.len()
            );
        }
        crate::outln!(
            "{} points checked ({} x {} x {}, {} orientation{}), {} feasible ({:.1} %), volume {:.3} m³, {} with wrench closure, {} feasible without interference; {:.3} s on {threads} thread{} ({})",
            summary.points, grid.counts[0], grid.counts[1], grid.counts[2], options.orientations.len(),
            if options.orientations.len() == 1 { "" } else { "s" },
            summary.feasible, 100.0 * summary.feasible_fraction(), summary.volume, summary.closure,
            summary.feasible_clear, summary.seconds, if threads == 1 { "" } else { "s" },
            if method == FeasibilityMethod::Exact { "exact" } else { "clarabel" }
        );
        if model != CableModel::Ideal {
            crate::outln!("cable model {model}");
        }
        if !options.room.is_empty() {
            crate::outln!(
                "{} points collide with the room ({} obstacles, clearance {} m): column collision",
                summary.colliding,
                options.room.obstacles.len(),
                options.room.clearance
            );
        }
        crate::outln!("wrote {}", a.out.display());
    }
    Ok(())
}

/// The load of a workspace run, for a shard's settings line.
fn load_json(w: &WorkspaceWrench) -> Value {
    match w {
        WorkspaceWrench::Weight => json!({ "weight": true }),
        WorkspaceWrench::Fixed(f) => json!({ "weight": false, "wrench": f.to_array() }),
        WorkspaceWrench::FixedPlusWeight(f) => json!({ "weight": true, "wrench": f.to_array() }),
    }
}

fn summary_json(
    robot: &str,
    grid: &WorkspaceGrid,
    s: &WorkspaceSummary,
    model: CableModel,
) -> serde_json::Value {
    json!({
        "robot": robot,
        "cable_model": model.name(),
        "points": s.points,
        "counts": grid.counts,
        "feasible": s.feasible,
        "feasible_fraction": num(s.feasible_fraction()),
        "volume_m3": num(s.volume),
        "wrench_closure": s.closure,
        "feasible_without_interference": s.feasible_clear,
        "colliding": s.colliding,
        "seconds": num(s.seconds),
    })
}
