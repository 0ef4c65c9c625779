//! The GPU context: instance, adapter, device and queue, found without a window or display.
//!
//! [`Gpu::headless`] asks wgpu for any adapter on any backend (`Backends::all()`, overridable with
//! `WGPU_BACKEND`), preferring a real GPU and falling back to a software one (Mesa's lavapipe on
//! Vulkan or llvmpipe on OpenGL/EGL). When none is found the error says which Debian packages
//! provide one. The device gets the adapter's own limits, so large offscreen pictures work where
//! the adapter allows them. [`color_pass`] begins the passes that draw into one colour target
//! without depth (egui's, the post pass); [`texture_2d`] makes the plain 2D targets and
//! [`Readback`] brings a texture's pixels back (the snapshots, the compositor's tests).

use super::RenderError;

/// What to install when wgpu finds no adapter.
pub const INSTALL_HINT: &str = "install a software renderer: `apt-get install mesa-vulkan-drivers` (Vulkan, lavapipe) or `apt-get install libegl1 libgl1-mesa-dri` (OpenGL, llvmpipe)";

/// A wgpu device and what it runs on.
pub struct Gpu {
    /// The wgpu instance.
    pub instance: wgpu::Instance,
    /// The adapter chosen.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl Gpu {
    /// A device on any adapter, without a window or display.
    pub fn headless() -> Result<Self, RenderError> {
        let instance = wgpu::Instance::new(
            wgpu::InstanceDescriptor {
                backends: wgpu::Backends::all(),
                ..wgpu::InstanceDescriptor::new_without_display_handle()
            }
            .with_env(),
        );
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            ..Default::default()
        }))
        .or_else(|_| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                force_fallback_adapter: true,
                ..Default::default()
            }))
        })
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        Self::from_adapter(instance, adapter)
    }

    /// A device on `adapter` (the viewer passes the adapter it chose for its surface).
    pub fn from_adapter(
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
    ) -> Result<Self, RenderError> {
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("cdpr"),
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(format!("{} ({e})", adapter_name(&adapter))))?;
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// The adapter in words, e.g. `llvmpipe (LLVM 19.1.7, 256 bits) (Vulkan, Cpu)`.
    pub fn adapter_name(&self) -> String {
        adapter_name(&self.adapter)
    }

    /// The largest width or height of a texture on this device, pixels.
    pub fn max_texture_size(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}

fn adapter_name(adapter: &wgpu::Adapter) -> String {
    let info = adapter.get_info();
    format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
}

/// A render pass into the single colour target `view`, loaded with `load`, stored, no depth.
pub fn color_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// A 2D texture of `size` pixels, one mip level, one sample; `view_formats` are the other
/// formats its views may have (empty for most).
pub fn texture_2d(
    device: &wgpu::Device,
    label: &str,
    size: [u32; 2],
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
    view_formats: &[wgpu::TextureFormat],
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats,
    })
}

/// Bytes of a row of `width` four-byte pixels in a texture-to-buffer copy: padded to wgpu's
/// alignment (256 bytes).
pub fn padded_row(width: u32) -> u32 {
    (4 * width).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
}

/// Maps `slice` for reading and waits until it is (and so until the submitted copies into it
/// have run).
pub fn map_for_reading(
    device: &wgpu::Device,
    slice: &wgpu::BufferSlice<'_>,
) -> Result<(), RenderError> {
    let failed = |e: String| RenderError::Readback(e);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        // The receiver waits below; it cannot be gone.
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| failed(e.to_string()))?;
    rx.recv()
        .map_err(|e| failed(e.to_string()))?
        .map_err(|e| failed(e.to_string()))
}

/// A texture's pixels on their way back: [`Readback::record`] records the copy (rows padded to
/// wgpu's 256-byte alignment) into an encoder; after that encoder is submitted,
/// [`Readback::read`] waits for it and returns the rows without their padding.
pub struct Readback {
    buffer: wgpu::Buffer,
    padded_row: u32,
    size: [u32; 2],
}

impl Readback {
    /// Records the copy of all of `texture` (4 bytes a pixel, `COPY_SRC`) into `encoder`.
    pub fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
    ) -> Self {
        let (w, h) = (texture.width(), texture.height());
        let padded_row = padded_row(w);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cdpr readback"),
            size: u64::from(padded_row) * u64::from(h),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        Self {
            buffer,
            padded_row,
            size: [w, h],
        }
    }

    /// The pixels, `4 w h` bytes, row after row, once the recorded copy has run (the encoder
    /// must be submitted first).
    pub fn read(self, device: &wgpu::Device) -> Result<Vec<u8>, RenderError> {
        let [w, h] = self.size;
        let failed = |e: String| RenderError::Readback(e);
        let slice = self.buffer.slice(..);
        map_for_reading(device, &slice)?;
        let mut pixels = Vec::with_capacity((w * h * 4) as usize);
        {
            let data = slice
                .get_mapped_range()
                .map_err(|e| failed(e.to_string()))?;
            for row in data.chunks(self.padded_row as usize).take(h as usize) {
                pixels.extend_from_slice(&row[..(w * 4) as usize]);
            }
        }
        self.buffer.unmap();
        Ok(pixels)
    }
}
