//! How a frame reaches the window on a CPU rasteriser: only the rectangles that changed.
//!
//! wgpu's surface presents the whole window every frame. On lavapipe under X11 that is an image
//! sent down the X socket (PutImage: 4 MB at 1280×800, copied by the kernel and again by the X
//! server) however little changed. The compositor ([`crate::ui::compose`]) knows which rectangles
//! of its canvas it painted this frame, so [`SharedPresenter`] shows those alone:
//! [`SharedPresenter::record`] adds copies of them into a staging buffer to the frame's commands
//! ([`DamageReadback`]); [`SharedPresenter::present`], once they ran, writes them into the
//! window's shared-memory image (softbuffer: MIT-SHM on X11, `wl_shm` on Wayland) and asks the
//! display server to show those rectangles only. softbuffer's buffer age (1: the image holds the
//! last frame; 0 after a resize) says what the image lacks. The canvas is BGRA8, the byte order
//! of softbuffer's `0RGB` pixels on a little-endian machine (the alpha byte is ignored there).
//!
//! The window uses it on a CPU adapter when softbuffer opens on the window (`CDPR_VIEW_PRESENT=
//! surface` keeps wgpu's surface); otherwise, and on a GPU, frames go through wgpu's surface.

use std::num::NonZeroU32;
use std::sync::Arc;

use winit::window::Window;

use crate::render::readback::DamageReadback;
use crate::render::RenderError;

/// The window's shared image and the canvas's readback.
pub struct SharedPresenter {
    surface: softbuffer::Surface<Arc<Window>, Arc<Window>>,
    readback: DamageReadback,
    size: [u32; 2],
}

/// Why a frame could not be shown.
#[derive(Debug, thiserror::Error)]
pub enum PresentError {
    /// softbuffer refused (the display connection, the shared memory).
    #[error("cannot show the frame in the window: {0}")]
    Window(#[from] softbuffer::SoftBufferError),
    /// The canvas could not be read back.
    #[error(transparent)]
    Readback(#[from] RenderError),
}

impl SharedPresenter {
    /// Opens softbuffer on `window`, sized `size` pixels.
    pub fn new(window: &Arc<Window>, size: [u32; 2]) -> Result<Self, PresentError> {
        let context = softbuffer::Context::new(window.clone())?;
        let surface = softbuffer::Surface::new(&context, window.clone())?;
        let mut p = Self {
            surface,
            readback: DamageReadback::default(),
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

    /// Records into `encoder` the readback of `damage` (pixel rectangles) of `canvas` (BGRA8,
    /// with `COPY_SRC`).
    pub fn record(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        canvas: &wgpu::Texture,
        damage: &[[u32; 4]],
    ) {
        self.readback.record(device, encoder, canvas, damage);
    }

    /// After the commands of [`SharedPresenter::record`] were submitted: writes what the
    /// window's image lacks into it and shows those rectangles.
    pub fn present(&mut self, device: &wgpu::Device) -> Result<(), PresentError> {
        let mut image = self.surface.buffer_mut()?;
        let size = [image.width().get(), image.height().get()];
        let age = image.age();
        let written =
            self.readback
                .read(device, age, bytemuck::cast_slice_mut(&mut image[..]), size)?;
        let shown: Vec<softbuffer::Rect> = written
            .iter()
            .filter_map(|&[x, y, w, h]| {
                Some(softbuffer::Rect {
                    x,
                    y,
                    width: NonZeroU32::new(w)?,
                    height: NonZeroU32::new(h)?,
                })
            })
            .collect();
        if shown.is_empty() {
            return Ok(());
        }
        Ok(image.present_with_damage(&shown)?)
    }
}
