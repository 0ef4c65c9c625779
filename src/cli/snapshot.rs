//! `cdpr snapshot`: solve at a pose and write the 3D picture of the robot to a PNG, without a window.
//!
//! The same flags and the same core step as `cdpr solve` ([`super::args::StateArg::assess`]: robot,
//! limit overrides, pose inside the frame, load and method into a [`crate::core::Scenario`], then
//! [`crate::core::assess`]); [`crate::render::Offscreen`] builds the scene from the assessment and
//! renders it on whatever adapter wgpu finds (a software one such as lavapipe or llvmpipe is fine)
//! and the PNG is written atomically. An infeasible distribution is still pictured (that is the
//! point) and exits 0.

use std::path::PathBuf;

use clap::Args;

use crate::render::offscreen::SnapshotView;
use crate::render::scene::Layers;
use crate::render::{
    write_png_atomic, ColorMap, Offscreen, RenderError, SceneStyle, SnapshotRequest, ViewPreset,
};

use super::args::{parse_array, StateArg};
use super::{CliError, CliResult};

/// Arguments of `cdpr snapshot`.
#[derive(Debug, Args)]
pub struct SnapshotArgs {
    #[command(flatten)]
    state: StateArg,
    /// Tension range of the colour map LO,HI in N (default: the limits, or the tensions where unbounded).
    #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
    color_range: Option<String>,
    /// Picture size WIDTHxHEIGHT in pixels.
    #[arg(long, default_value = "1280x720", value_name = "WxH")]
    size: String,
    /// Camera azimuth, elevation (degrees) and distance (m) around the robot's centre.
    #[arg(
        long,
        value_name = "AZ,EL,DIST",
        allow_hyphen_values = true,
        conflicts_with = "view"
    )]
    camera: Option<String>,
    /// Preset view, fitted to the frame: iso, front, top, side.
    #[arg(long, default_value = "iso", value_name = "VIEW")]
    view: String,
    /// Leave out the legend (colour bar, cable numbers, status line).
    #[arg(long)]
    no_ui: bool,
    /// The PNG file to write.
    #[arg(long, value_name = "FILE.png")]
    out: PathBuf,
}

/// Parses `WIDTHxHEIGHT`.
pub fn parse_size(text: &str) -> Result<[u32; 2], CliError> {
    let bad = || {
        CliError::input(format!(
            "--size: '{text}' is not WIDTHxHEIGHT in pixels, e.g. 1280x720"
        ))
    };
    let (w, h) = text.trim().split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 {
        return Err(CliError::input(format!("--size: {w}x{h} has a zero side")));
    }
    Ok([w, h])
}

pub(super) fn render_error(e: RenderError) -> CliError {
    match e {
        // The output path was checked before the work: a failed write now (a full disk) is an
        // internal failure, like a device error.
        RenderError::NoAdapter(_)
        | RenderError::Device(_)
        | RenderError::Readback(_)
        | RenderError::Io(_) => CliError::internal(e.to_string()),
        _ => CliError::input(e.to_string()),
    }
}

/// Runs `cdpr snapshot`.
pub fn run(a: &SnapshotArgs) -> CliResult {
    let size = parse_size(&a.size)?;
    let color_range = a
        .color_range
        .as_deref()
        .map(|t| {
            let [lo, hi] = parse_array::<2>("--color-range", t)?;
            ColorMap::new(lo as f32, hi as f32)
                .ok_or_else(|| CliError::input(format!("--color-range: {lo},{hi} needs LO < HI")))
        })
        .transpose()?;
    let view = match a.camera.as_deref() {
        Some(t) => {
            let [az, el, d] = parse_array::<3>("--camera", t)?;
            if d <= 0.0 {
                return Err(CliError::input(format!(
                    "--camera: the distance must be positive, got {d}"
                )));
            }
            SnapshotView::Orbit {
                azimuth_deg: az as f32,
                elevation_deg: el as f32,
                distance: d as f32,
            }
        }
        None => SnapshotView::Preset(
            a.view
                .parse::<ViewPreset>()
                .map_err(|e| CliError::input(format!("--view: {e}")))?,
        ),
    };
    let out =
        crate::atomic_file::check_output("--out", &a.out, &["png"]).map_err(CliError::input)?;
    let assessment = a.state.assess(None)?;
    let mut offscreen = Offscreen::new().map_err(render_error)?;
    offscreen.check_size(size).map_err(render_error)?;
    let image = offscreen
        .snapshot(&SnapshotRequest {
            assessment: &assessment,
            layers: Layers::default(),
            style: SceneStyle {
                color_range,
                ..SceneStyle::default()
            },
            view,
            size,
            overlay: !a.no_ui,
        })
        .map_err(render_error)?;
    write_png_atomic(&out, &image).map_err(render_error)?;
    let status = assessment
        .solution
        .as_ref()
        .map_or_else(|| assessment.verdict.text(), |s| s.status.to_string());
    crate::outln!(
        "wrote {} ({}x{}, status {}) on {}",
        a.out.display(),
        size[0],
        size[1],
        status,
        offscreen.gpu().adapter_name()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::parse_size;

    #[test]
    fn sizes_parse_or_fail_cleanly() {
        assert_eq!(parse_size("1280x720").ok(), Some([1280, 720]));
        assert_eq!(parse_size(" 64X48 ").ok(), Some([64, 48]));
        for bad in ["0x720", "1280", "axb", "1280x-1", "", "1280x720x3"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }
}
