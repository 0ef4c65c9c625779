//! The GPU context: instance, adapter, device and queue, found without a window or display.
//!
//! [`Gpu::headless`] asks wgpu for any adapter on any backend (`Backends::all()`, overridable with
//! `WGPU_BACKEND`), preferring a real GPU and falling back to a software one (Mesa's lavapipe on
//! Vulkan or llvmpipe on OpenGL/EGL). When none is found the error says which Debian packages
//! provide one. The device gets the adapter's own limits, so large offscreen pictures work where
//! the adapter allows them. [`color_pass`] begins the passes that draw into one colour target
//! without depth (egui's, the post pass).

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
