//! How a frame reaches the window on a CPU rasteriser: only the rectangles that changed.
//!
//! wgpu's surface presents the whole window every frame. On lavapipe under X11 that is an image
//! sent down the X socket (PutImage: 4 MB at 1280×800, copied by the kernel and again by the X
//! server) however little changed. The compositor ([`crate::ui::compose`]) already knows which
//! rectangles of its canvas it painted this frame, so [`SharedPresenter`] shows those alone:
//! [`SharedPresenter::record`] adds copies of them from the canvas into a staging buffer laid out
//! like the canvas (rows padded to wgpu's 256 bytes), to the frame's commands;
//! [`SharedPresenter::present`], once they ran, maps the buffer, writes the rectangles into the
//! window's shared-memory image (softbuffer: MIT-SHM on X11, `wl_shm` on Wayland) and asks the
//! display server to show those rectangles only. The staging buffer mirrors the whole canvas (all
//! of it copied when it is made, its damage every frame after), so whatever the image holds,
//! softbuffer's buffer age says what to write: this frame's rectangles when the image holds the
//! last frame (age 1), the last two frames' when it holds the one before (age 2), all of it when
//! its contents are unknown (age 0: the first frame, a resize). The canvas is BGRA8, which is the
//! byte order of softbuffer's `0RGB` pixels on a little-endian machine; the alpha byte is ignored
//! there.
//!
//! The window uses it on a CPU adapter when softbuffer opens on the window (`CDPR_VIEW_PRESENT=
//! surface` keeps wgpu's surface); otherwise, and on a GPU, frames go through wgpu's surface.

use std::num::NonZeroU32;
use std::sync::Arc;

use winit::window::Window;

use crate::render::egui_damage;

/// The window's shared image, the staging buffer and the last frame's rectangles.
pub struct SharedPresenter {
    surface: softbuffer::Surface<Arc<Window>, Arc<Window>>,
    /// The staging buffer, the canvas size it mirrors and its row pitch (bytes).
    staging: Option<(wgpu::Buffer, [u32; 2], u32)>,
    /// The staging buffer was made this frame: the whole canvas is copied into it.
    fresh: bool,
    /// This frame's and the last frame's rectangles (x, y, width, height).
    rects: Vec<[u32; 4]>,
    last_rects: Vec<[u32; 4]>,
    size: [u32; 2],
}

/// Why a frame could not be shown.
#[derive(Debug, thiserror::Error)]
pub enum PresentError {
    /// softbuffer refused (the display connection, the shared memory).
    #[error("cannot show the frame in the window: {0}")]
    Window(#[from] softbuffer::SoftBufferError),
    /// The staging buffer could not be read.
    #[error("cannot read the frame back: {0}")]
    Map(String),
}

/// Rows of `width` BGRA8 pixels padded to wgpu's copy alignment.
fn pitch(width: u32) -> u32 {
    (4 * width).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
}

/// What to write into an image of buffer `age` (softbuffer's: 1 holds the last frame, 2 the one
/// before, 0 unknown) for it to show this frame: `rects` (this frame's damage), with `last` (the
/// last frame's) for age 2, else all of `whole`; each cut to `whole` (the image).
fn to_write(age: u8, rects: &[[u32; 4]], last: &[[u32; 4]], whole: [u32; 4]) -> Vec<[u32; 4]> {
    let mut out = Vec::new();
    match age {
        1 | 2 => {
            let older = if age == 2 { last } else { &[] };
            for &r in rects.iter().chain(older) {
                if let Some(r) = crate::render::egui_paint::intersect(r, whole) {
                    egui_damage::add(&mut out, r);
                }
            }
        }
        _ => out.push(whole),
    }
    out
}

/// Copies the pixels (4 bytes each) of `rect` (x, y, width, height) from `src`, rows `src_pitch`
/// bytes apart, into the same place of `dst`, rows `dst_pitch` bytes apart.
fn copy_rect(src: &[u8], src_pitch: usize, dst: &mut [u8], dst_pitch: usize, rect: [u32; 4]) {
    let [x, y, w, h] = rect.map(|v| v as usize);
    for row in y..y + h {
        let from = row * src_pitch + 4 * x;
        let to = row * dst_pitch + 4 * x;
        dst[to..to + 4 * w].copy_from_slice(&src[from..from + 4 * w]);
    }
}

impl SharedPresenter {
    /// Opens softbuffer on `window`, sized `size` pixels.
    pub fn new(window: &Arc<Window>, size: [u32; 2]) -> Result<Self, PresentError> {
        let context = softbuffer::Context::new(window.clone())?;
        let surface = softbuffer::Surface::new(&context, window.clone())?;
        let mut p = Self {
            surface,
            staging: None,
            fresh: false,
            rects: Vec::new(),
            last_rects: Vec::new(),
            size: [0, 0],
        };
        p.resize(size)?;
        Ok(p)
    }

    /// The window's new size, pixels.
    pub fn resize(&mut self, size: [u32; 2]) -> Result<(), PresentError> {
        if let (Some(w), Some(h)) = (NonZeroU32::new(size[0]), NonZeroU32::new(size[1])) {
            self.surface.resize(w, h)?;
            self.size = size;
        }
        Ok(())
    }

    /// The window's size, pixels (the size the canvas must have).
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Records into `encoder` copies of `damage` (pixel rectangles) of `canvas` (BGRA8, with
    /// `COPY_SRC`) into the staging buffer: all of the canvas when the buffer is new.
    pub fn record(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        canvas: &wgpu::Texture,
        damage: &[[u32; 4]],
    ) {
        let size = [canvas.width(), canvas.height()];
        if self.staging.as_ref().is_none_or(|(_, s, _)| *s != size) {
            let p = pitch(size[0]);
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cdpr window readback"),
                size: u64::from(p) * u64::from(size[1]),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            self.staging = Some((buffer, size, p));
            self.fresh = true;
        }
        let Some((buffer, _, p)) = &self.staging else {
            return;
        };
        std::mem::swap(&mut self.rects, &mut self.last_rects);
        self.rects.clear();
        if self.fresh {
            self.rects.push([0, 0, size[0], size[1]]);
        } else {
            self.rects.extend_from_slice(damage);
        }
        for &[x, y, w, h] in &self.rects {
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture: canvas,
                    mip_level: 0,
                    origin: wgpu::Origin3d { x, y, z: 0 },
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: u64::from(y) * u64::from(*p) + 4 * u64::from(x),
                        bytes_per_row: Some(*p),
                        rows_per_image: None,
                    },
                },
                wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
            );
        }
    }

    /// After the commands of [`SharedPresenter::record`] were submitted: waits for them, writes
    /// what the window's image lacks into it and shows those rectangles.
    pub fn present(&mut self, device: &wgpu::Device) -> Result<(), PresentError> {
        let Some((staging, size, p)) = &self.staging else {
            return Ok(());
        };
        let (size, p) = (*size, *p as usize);
        let slice = staging.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            // The receiver waits below; it cannot be gone.
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| PresentError::Map(e.to_string()))?;
        rx.recv()
            .map_err(|e| PresentError::Map(e.to_string()))?
            .map_err(|e| PresentError::Map(e.to_string()))?;
        let result = (|| -> Result<(), PresentError> {
            let mut image = self.surface.buffer_mut()?;
            let (iw, ih) = (image.width().get(), image.height().get());
            let whole = [0, 0, size[0].min(iw), size[1].min(ih)];
            let regions = to_write(image.age(), &self.rects, &self.last_rects, whole);
            let src = slice
                .get_mapped_range()
                .map_err(|e| PresentError::Map(e.to_string()))?;
            let dst: &mut [u8] = bytemuck::cast_slice_mut(&mut image[..]);
            let mut shown = Vec::with_capacity(regions.len());
            for r in regions {
                copy_rect(&src, p, dst, 4 * iw as usize, r);
                let [x, y, w, h] = r;
                if let (Some(w), Some(h)) = (NonZeroU32::new(w), NonZeroU32::new(h)) {
                    shown.push(softbuffer::Rect {
                        x,
                        y,
                        width: w,
                        height: h,
                    });
                }
            }
            drop(src);
            if shown.is_empty() {
                return Ok(());
            }
            Ok(image.present_with_damage(&shown)?)
        })();
        staging.unmap();
        self.fresh = false;
        result
    }
}

#[cfg(test)]
mod tests {
    use super::{copy_rect, pitch, to_write};

    #[test]
    fn the_buffer_age_says_what_to_write() {
        let whole = [0, 0, 100, 50];
        let this = [[10, 10, 5, 5]];
        let last = [[60, 30, 10, 10]];
        assert_eq!(to_write(1, &this, &last, whole), vec![[10, 10, 5, 5]]);
        let two = to_write(2, &this, &last, whole);
        assert_eq!(two.len(), 2);
        assert!(two.contains(&[10, 10, 5, 5]) && two.contains(&[60, 30, 10, 10]));
        for age in [0, 3, 9] {
            assert_eq!(to_write(age, &this, &last, whole), vec![whole]);
        }
        // Cut to the image (a resize shrank it); nothing changed: nothing written.
        assert_eq!(
            to_write(1, &[[90, 40, 30, 30]], &[], whole),
            vec![[90, 40, 10, 10]]
        );
        assert!(to_write(1, &[], &last, whole).is_empty());
    }

    #[test]
    fn a_rectangle_is_copied_between_pitches() {
        // A 7 x 5 canvas in rows of 40 bytes (padded), into a 7 x 5 image in rows of 28 bytes.
        let (w, h) = (7usize, 5usize);
        let src: Vec<u8> = (0..40 * h).map(|i| (i % 251) as u8).collect();
        let mut dst = vec![0u8; 28 * h];
        copy_rect(&src, 40, &mut dst, 28, [2, 1, 3, 3]);
        for y in 0..h {
            for x in 0..w {
                let inside = (2..5).contains(&x) && (1..4).contains(&y);
                for c in 0..4 {
                    let want = if inside { src[y * 40 + 4 * x + c] } else { 0 };
                    assert_eq!(dst[y * 28 + 4 * x + c], want, "pixel ({x}, {y})");
                }
            }
        }
    }

    #[test]
    fn rows_are_padded_to_the_copy_alignment() {
        assert_eq!(pitch(1280), 5120);
        assert_eq!(pitch(900), 3840);
        assert_eq!(pitch(1), 256);
    }
}
