//! The scene pass's pipelines: the instanced meshes (lit, their outline hulls, the translucent
//! ghosts, the arrows drawn on top), the background and the floor grid, made once for a target
//! format and an [`Antialiasing`] choice (which decides the sample count, per-pixel or per-vertex
//! lighting and how the background is shaded).

use super::{
    Antialiasing, Instance, BACKGROUND_BANDS, DEPTH_FORMAT, INSTANCE_ATTRIBUTES, VERTEX_ATTRIBUTES,
};
use crate::render::mesh::Vertex;

/// The pipelines of the scene pass.
pub(super) struct ScenePipelines {
    pub(super) background: wgpu::RenderPipeline,
    /// Vertices of the background draw (one triangle, or the FXAA path's bands).
    pub(super) background_vertices: u32,
    pub(super) lit: wgpu::RenderPipeline,
    pub(super) outline: wgpu::RenderPipeline,
    pub(super) on_top: wgpu::RenderPipeline,
    pub(super) ghost: wgpu::RenderPipeline,
    pub(super) grid: wgpu::RenderPipeline,
}

impl ScenePipelines {
    /// The pipelines for targets of `format` (`pipeline_layout`: the globals' bind group).
    pub(super) fn new(
        device: &wgpu::Device,
        pipeline_layout: &wgpu::PipelineLayout,
        format: wgpu::TextureFormat,
        antialiasing: Antialiasing,
    ) -> Self {
        let sample_count = antialiasing.sample_count();
        let mesh_shader =
            device.create_shader_module(wgpu::include_wgsl!("../../../shaders/mesh.wgsl"));
        let bg_shader =
            device.create_shader_module(wgpu::include_wgsl!("../../../shaders/background.wgsl"));
        let grid_shader =
            device.create_shader_module(wgpu::include_wgsl!("../../../shaders/grid.wgsl"));

        let multisample = wgpu::MultisampleState {
            count: sample_count,
            ..Default::default()
        };
        let depth = |write: bool, compare: wgpu::CompareFunction| {
            Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(write),
                depth_compare: Some(compare),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            })
        };
        // FXAA: the scene is drawn into a picture holding sRGB-encoded bytes in a plain (non-sRGB)
        // format, so that the post pass reads them without decoding each texel.
        let scene_format = match antialiasing {
            Antialiasing::Msaa4 => format,
            Antialiasing::Fxaa => format.remove_srgb_suffix(),
        };
        let target = |blend: Option<wgpu::BlendState>| {
            [Some(wgpu::ColorTargetState {
                format: scene_format,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })]
        };
        let opaque_target = target(None);
        let blend_target = target(Some(wgpu::BlendState::ALPHA_BLENDING));
        let buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &VERTEX_ATTRIBUTES,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Instance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &INSTANCE_ATTRIBUTES,
            }),
        ];
        // MSAA lights each pixel; the one-sample path lights each vertex (shaders/mesh.wgsl).
        let gouraud = antialiasing == Antialiasing::Fxaa;
        let vs = if gouraud { "vs_gouraud" } else { "vs_main" };
        let (fs_lit, fs_flat, fs_ghost) = if gouraud {
            ("fs_gouraud", "fs_gouraud", "fs_gouraud_ghost")
        } else {
            ("fs_lit", "fs_flat", "fs_ghost")
        };
        let mesh_pipeline =
            |label: &str,
             fs: &str,
             cull: wgpu::Face,
             depth_stencil: Option<wgpu::DepthStencilState>,
             targets: &[Option<wgpu::ColorTargetState>]| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(pipeline_layout),
                    vertex: wgpu::VertexState {
                        module: &mesh_shader,
                        entry_point: Some(vs),
                        compilation_options: Default::default(),
                        buffers: &buffers,
                    },
                    primitive: wgpu::PrimitiveState {
                        cull_mode: Some(cull),
                        ..Default::default()
                    },
                    depth_stencil,
                    multisample,
                    fragment: Some(wgpu::FragmentState {
                        module: &mesh_shader,
                        entry_point: Some(fs),
                        compilation_options: Default::default(),
                        targets,
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            };
        let solid = depth(true, wgpu::CompareFunction::Less);
        let lit = mesh_pipeline(
            "cdpr lit meshes",
            fs_lit,
            wgpu::Face::Back,
            solid.clone(),
            &opaque_target,
        );
        let outline = mesh_pipeline(
            "cdpr outlines",
            fs_flat,
            wgpu::Face::Front,
            solid,
            &opaque_target,
        );
        let on_top = mesh_pipeline(
            "cdpr arrows on top",
            fs_lit,
            wgpu::Face::Back,
            depth(false, wgpu::CompareFunction::Always),
            &opaque_target,
        );
        let ghost = mesh_pipeline(
            "cdpr ghosts",
            fs_ghost,
            wgpu::Face::Back,
            depth(false, wgpu::CompareFunction::Less),
            &blend_target,
        );
        let fullscreen = |label: &str,
                          module: &wgpu::ShaderModule,
                          (vs, fs): (&str, &str),
                          targets: &[Option<wgpu::ColorTargetState>],
                          depth_stencil: Option<wgpu::DepthStencilState>| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(pipeline_layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil,
                multisample,
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets,
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        // MSAA (the snapshots): the gradient per pixel; FXAA: from bands shaded per vertex.
        let (background_entries, background_vertices) = match antialiasing {
            Antialiasing::Msaa4 => (("vs_main", "fs_main"), 3),
            Antialiasing::Fxaa => (("vs_bands", "fs_bands"), 6 * BACKGROUND_BANDS),
        };
        // The one-sample path draws the background in a pass of its own, without the depth
        // buffer: bound, it costs a CPU rasteriser a depth test on every pixel even when the test
        // always passes (3 ms of a 0.65 Mpixel view here, against 1 ms without).
        let background = fullscreen(
            "cdpr background",
            &bg_shader,
            background_entries,
            &opaque_target,
            match antialiasing {
                Antialiasing::Msaa4 => depth(false, wgpu::CompareFunction::Always),
                Antialiasing::Fxaa => None,
            },
        );
        let grid = fullscreen(
            "cdpr floor",
            &grid_shader,
            match antialiasing {
                Antialiasing::Msaa4 => ("vs_main", "fs_main"),
                Antialiasing::Fxaa => ("vs_main", "fs_encoded"),
            },
            &blend_target,
            depth(false, wgpu::CompareFunction::LessEqual),
        );
        Self {
            background,
            background_vertices,
            lit,
            outline,
            on_top,
            ghost,
            grid,
        }
    }
}
