//! Frame timing: what the F3 overlay shows and what `cdpr view --frame-stats FILE.json` writes.
//!
//! The host (the window, a bench) records one [`FrameSample`] per frame: the whole frame, the
//! egui pass (the UI, with the assessment inside it), the 3D pass (drawn and waited for, 0 when
//! the picture was reused), egui's painting, the present, and the assessment alone when one ran.
//! [`FrameStats::summary`] gives the medians and tails over every recorded frame
//! ([`FrameSummary`], the keys of the JSON file). Samples are kept up to [`MAX_SAMPLES`] (about
//! 45 minutes at 60 frames a second), then the oldest half is dropped.

use serde::Serialize;

/// Most frame samples kept.
pub const MAX_SAMPLES: usize = 1 << 17;

/// The times of one frame, ms.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrameSample {
    /// The whole frame: input to present.
    pub frame_ms: f64,
    /// The egui pass (panels, 3D view input, the assessment).
    pub ui_ms: f64,
    /// The 3D pass, submitted and finished (0 when the picture was reused).
    pub render_ms: f64,
    /// egui's tessellation and painting, submitted.
    pub egui_ms: f64,
    /// Getting the surface texture and presenting it.
    pub present_ms: f64,
    /// The assessment, when this frame ran one.
    pub solve_ms: Option<f64>,
    /// Whether the frame painted and showed anything (a frame whose picture did not change,
    /// such as egui's settle frames after an input event, shows nothing new).
    pub painted: bool,
}

/// Frame timing, filled in by the host (the window or a bench).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameStats {
    /// The last frame.
    pub last: FrameSample,
    /// Smoothed frame time, ms.
    pub frame_ms_avg: f64,
    /// Time between the last two frames, ms.
    pub interval_ms: f64,
    /// Smoothed time between frames, ms (the same smoothing as `frame_ms_avg`, so the frames a
    /// second shown beside it describe the same frames).
    pub interval_ms_avg: f64,
    /// The adapter in words.
    pub adapter: String,
    /// How the 3D view is anti-aliased (`4x MSAA`, `FXAA`).
    pub antialiasing: String,
    /// Scale of the 3D picture during a drag in the view (1: full resolution).
    pub drag_scale: f32,
    /// How frames reach the window (`surface`, or on a CPU rasteriser `shared memory, changed
    /// rectangles only`).
    pub present: String,
    /// Frames drawn so far.
    pub frames: u64,
    /// Frames whose 3D picture was drawn (the others reused the last one).
    pub frames_3d: u64,
    samples: Vec<FrameSample>,
}

/// Medians and tails of the recorded frames, as `--frame-stats` writes them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameSummary {
    /// Frames recorded.
    pub frames: u64,
    /// Of them, frames that drew the 3D picture.
    pub frames_3d: u64,
    /// Of them, frames that painted and showed anything.
    pub frames_painted: u64,
    /// Median frame time, ms.
    pub p50_ms: f64,
    /// 95th percentile of the frame time, ms.
    pub p95_ms: f64,
    /// Longest frame, ms.
    pub max_ms: f64,
    /// Median frame time over the frames that drew the 3D picture, ms (the others, where the
    /// picture was shown again, cost less).
    pub p50_3d_ms: f64,
    /// 95th percentile of the frame time over the frames that drew the 3D picture, ms.
    pub p95_3d_ms: f64,
    /// Median 3D pass over the frames that drew it, ms.
    pub render_ms: f64,
    /// Median egui pass, ms.
    pub ui_ms: f64,
    /// Median egui painting, ms.
    pub egui_ms: f64,
    /// Median present, ms.
    pub present_ms: f64,
    /// Median assessment over the frames that ran one, ms.
    pub solve_ms: f64,
    /// The adapter in words.
    pub adapter: String,
    /// The 3D view's anti-aliasing.
    pub antialiasing: String,
    /// Scale of the 3D picture during a drag in the view.
    pub drag_scale: f32,
    /// How frames reach the window.
    pub present: String,
    /// Where the slowest twentieth of the frames that drew the 3D picture spent their time.
    pub tail_3d: TailSummary,
}

/// The mean parts of the frames at or above a quantile: what a slow frame spends its time on.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct TailSummary {
    /// Frames at or above the quantile.
    pub frames: u64,
    /// Mean frame time, ms.
    pub frame_ms: f64,
    /// Mean egui pass, ms.
    pub ui_ms: f64,
    /// Mean 3D pass, ms.
    pub render_ms: f64,
    /// Mean egui painting, ms.
    pub egui_ms: f64,
    /// Mean present, ms.
    pub present_ms: f64,
}

impl TailSummary {
    /// The mean parts of `samples` whose frame time is at or above `threshold_ms`.
    fn of<'a>(samples: impl Iterator<Item = &'a FrameSample>, threshold_ms: f64) -> Self {
        let mut t = Self::default();
        for s in samples.filter(|s| s.frame_ms >= threshold_ms) {
            t.frames += 1;
            t.frame_ms += s.frame_ms;
            t.ui_ms += s.ui_ms;
            t.render_ms += s.render_ms;
            t.egui_ms += s.egui_ms;
            t.present_ms += s.present_ms;
        }
        if t.frames > 0 {
            let n = t.frames as f64;
            for v in [
                &mut t.frame_ms,
                &mut t.ui_ms,
                &mut t.render_ms,
                &mut t.egui_ms,
                &mut t.present_ms,
            ] {
                *v /= n;
            }
        }
        t
    }
}

/// The `q` quantile (0..1) of `values` by the nearest rank; 0 for none.
pub fn quantile(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    let rank = (q.clamp(0.0, 1.0) * values.len() as f64).ceil() as usize;
    values[rank.clamp(1, values.len()) - 1]
}

impl FrameStats {
    /// Records one frame that ended `interval_ms` after the previous one (0 for the first).
    pub fn record(&mut self, sample: FrameSample, interval_ms: f64) {
        self.frame_ms_avg = if self.frames == 0 {
            sample.frame_ms
        } else {
            0.9 * self.frame_ms_avg + 0.1 * sample.frame_ms
        };
        self.interval_ms = interval_ms;
        if interval_ms > 0.0 {
            self.interval_ms_avg = if self.interval_ms_avg > 0.0 {
                0.9 * self.interval_ms_avg + 0.1 * interval_ms
            } else {
                interval_ms
            };
        }
        self.frames += 1;
        if sample.render_ms > 0.0 {
            self.frames_3d += 1;
        }
        self.last = sample;
        if self.samples.len() >= MAX_SAMPLES {
            self.samples.drain(..MAX_SAMPLES / 2);
        }
        self.samples.push(sample);
    }

    /// Forgets the recorded samples (the first frames, while pipelines and fonts are made).
    pub fn clear_samples(&mut self) {
        self.samples.clear();
    }

    /// The summary of the recorded frames.
    pub fn summary(&self) -> FrameSummary {
        let pick = |f: &dyn Fn(&FrameSample) -> Option<f64>| -> Vec<f64> {
            self.samples.iter().filter_map(f).collect()
        };
        let mut frame = pick(&|s| Some(s.frame_ms));
        let max_ms = frame.iter().copied().fold(0.0, f64::max);
        let mut frame_3d = pick(&|s| (s.render_ms > 0.0).then_some(s.frame_ms));
        let p95_3d_ms = quantile(&mut frame_3d, 0.95);
        let drew_3d = || self.samples.iter().filter(|s| s.render_ms > 0.0);
        FrameSummary {
            frames: self.samples.len() as u64,
            frames_3d: self.samples.iter().filter(|s| s.render_ms > 0.0).count() as u64,
            frames_painted: self.samples.iter().filter(|s| s.painted).count() as u64,
            p50_ms: quantile(&mut frame, 0.5),
            p95_ms: quantile(&mut frame, 0.95),
            max_ms,
            p50_3d_ms: quantile(&mut frame_3d, 0.5),
            p95_3d_ms,
            render_ms: quantile(
                &mut pick(&|s| (s.render_ms > 0.0).then_some(s.render_ms)),
                0.5,
            ),
            ui_ms: quantile(&mut pick(&|s| Some(s.ui_ms)), 0.5),
            egui_ms: quantile(&mut pick(&|s| Some(s.egui_ms)), 0.5),
            present_ms: quantile(&mut pick(&|s| Some(s.present_ms)), 0.5),
            solve_ms: quantile(&mut pick(&|s| s.solve_ms), 0.5),
            adapter: self.adapter.clone(),
            antialiasing: self.antialiasing.clone(),
            drag_scale: self.drag_scale,
            present: self.present.clone(),
            tail_3d: if frame_3d.is_empty() {
                TailSummary::default()
            } else {
                TailSummary::of(drew_3d(), p95_3d_ms)
            },
        }
    }
}

#[cfg(test)]
mod tests {
    /// The frames a second are the smoothed interval's, as the frame time is smoothed: a fast
    /// last frame after slow ones does not read "112 fps" beside "avg 29.8 ms".
    #[test]
    fn frames_a_second_are_smoothed_like_the_frame_time() {
        let mut st = FrameStats::default();
        let sample = |ms: f64| FrameSample {
            frame_ms: ms,
            ..FrameSample::default()
        };
        st.record(sample(30.0), 0.0);
        for _ in 0..50 {
            st.record(sample(30.0), 30.0);
        }
        st.record(sample(8.0), 8.9);
        assert_eq!(st.interval_ms, 8.9);
        assert!(
            (st.interval_ms_avg - 27.89).abs() < 1e-9,
            "{}",
            st.interval_ms_avg
        );
        assert!((st.frame_ms_avg - 27.8).abs() < 1e-6, "{}", st.frame_ms_avg);
    }

    use super::*;

    #[test]
    fn quantiles_by_nearest_rank() {
        let mut v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(quantile(&mut v, 0.5), 50.0);
        assert_eq!(quantile(&mut v, 0.95), 95.0);
        assert_eq!(quantile(&mut v, 1.0), 100.0);
        assert_eq!(quantile(&mut [], 0.5), 0.0);
        assert_eq!(quantile(&mut [7.0], 0.95), 7.0);
    }

    #[test]
    fn the_summary_counts_3d_frames_and_solves_apart() {
        let mut st = FrameStats::default();
        for k in 0..10 {
            st.record(
                FrameSample {
                    frame_ms: f64::from(k),
                    ui_ms: 1.0,
                    render_ms: if k % 2 == 0 { 4.0 } else { 0.0 },
                    egui_ms: 2.0,
                    present_ms: 0.5,
                    solve_ms: (k < 3).then_some(0.25),
                    painted: k % 3 != 1,
                },
                16.0,
            );
        }
        let s = st.summary();
        assert_eq!((s.frames, s.frames_3d, s.frames_painted), (10, 5, 7));
        assert_eq!((s.p50_ms, s.p95_ms, s.max_ms), (4.0, 9.0, 9.0));
        // Frames 0, 2, 4, 6, 8 drew the 3D view.
        assert_eq!((s.p50_3d_ms, s.p95_3d_ms), (4.0, 8.0));
        assert_eq!((s.render_ms, s.ui_ms, s.solve_ms), (4.0, 1.0, 0.25));
        // The slowest twentieth of those five: frame 8 alone.
        let tail = s.tail_3d;
        assert_eq!((tail.frames, tail.frame_ms, tail.render_ms), (1, 8.0, 4.0));
        assert_eq!((tail.ui_ms, tail.egui_ms, tail.present_ms), (1.0, 2.0, 0.5));
        st.clear_samples();
        assert_eq!(st.summary().frames, 0);
        assert_eq!(st.frames, 10);
    }
}
