//! The G-buffer pass (graphics, dynamic rendering): per pixel, the shading normal, the facet
//! normal, linear depth, the ambient factor `k_a`, the curvature weight `k_v`, the diffuse
//! colour `c_d` and the material id, packed into four 32-bit texels (16 bytes a pixel).
//!
//! Every target is 32 bits a texel: a CPU driver stores and gathers wider texels lane by lane,
//! two to four times over. The formats are ones lavapipe (and every desktop driver) can both
//! render to and read as a storage image with a declared format (lavapipe has no
//! `shaderStorageImageReadWithoutFormat`); `glsl/common.glsl` packs and unpacks them and
//! [`crate::frame::renderer::Renderer::read_gbuffer`] decodes them the same way.
//!
//! | image | format | contents |
//! |---|---|---|
//! | `shading` | `R32_UINT` | bits 0–23: the shading normal (smoothed by `shading.smoothing`), view space, octahedral, 12 + 12 bits; bits 24–31: `k_v` (from the smoothed curvature), 8 bits |
//! | `lines` | `R32_UINT` | bits 0–19: the facet normal, view space, facing the viewer, octahedral, 10 + 10 bits; bits 20–30: the material id (at most 2048); bit 31: the mesh's own (unsmoothed) normal faces away from the eye (n·v < 0: the silhouette test's input, made once here) |
//! | `view_depth` | `R32_SFLOAT` | linear view depth (0: background) |
//! | `paint` | `R8G8B8A8_UNORM` | rgb: `√c_d` (a gamma of 2: 8 bits where the eye needs them, and cheap both ways); a: `t(uv)`, the luminance of the material's `map_Ka` (1 without one): `k_a = clamp(m.k_a · t)` is made in the shading pass from the material table's `m.k_a` in full f32, so `k_s(k_a)` matches the CPU reference for every 8-bit texel |
//! | `depth` | `D24_UNORM_S8_UINT` (or `D32_SFLOAT_S8_UINT`) | the depth test; stencil `STENCIL_GEOMETRY` where a mesh covers the pixel (the later full-screen passes' stencil tests) |
//!
//! Back faces: a closed mesh's are culled where the view cannot see them
//! ([`crate::scene::closure`]); a holed mesh drawn once has its caps tested first (an occlusion
//! query against its fronts), and its back faces are drawn, in a second rendering over the
//! first, only where a cap showed ([`GBufferPass::record`]).

use ash::vk;

use crate::error::{Error, Result, VkContext};
use crate::gpu::scene::{BackFaces, Draw, GpuScene};
pub use crate::gpu::scene::{DrawFeatures, MATERIAL_BINDINGS};
use crate::gpu::types::{bytes_of, slice_bytes};
use crate::scene::Vertex;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Buffer, Image, ImageDesc};
use crate::vk::pipeline::{self, ComputeKernel};
use crate::vk::shaders::shared::STENCIL_GEOMETRY;
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};
use gpu_allocator::MemoryLocation;

/// The colour targets, in attachment order.
pub const COLOR_FORMATS: [vk::Format; 4] = [
    vk::Format::R32_UINT,
    vk::Format::R32_UINT,
    vk::Format::R32_SFLOAT,
    vk::Format::R8G8B8A8_UNORM,
];

/// The depth buffer's formats: depth for the test, and a stencil the pass sets to
/// `STENCIL_GEOMETRY` wherever a mesh covers the pixel, so that the full-screen passes after it
/// draw only the pixels they need (a CPU driver skips the shader for a block of pixels that all
/// fail the stencil test). The buffer takes the first of them the device can use: a 32-bit `D24_UNORM_S8_UINT` costs the full-screen
/// passes' stencil tests half the bytes of a 64-bit `D32_SFLOAT_S8_UINT` texel, and for depths
/// near 1 (where a perspective projection puts most) a float has no more precision than 24
/// bits. Vulkan guarantees one of the two.
pub const DEPTH_FORMATS: [vk::Format; 2] =
    [vk::Format::D24_UNORM_S8_UINT, vk::Format::D32_SFLOAT_S8_UINT];

/// The depth buffer's format on this device: the first of [`DEPTH_FORMATS`] it can use.
pub fn depth_format(ctx: &Context) -> Result<vk::Format> {
    let usage = vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT;
    DEPTH_FORMATS
        .into_iter()
        .find(|&format| ctx.require_format(format, usage, "the depth buffer").is_ok())
        .ok_or_else(|| {
            Error::unsupported(format!("{DEPTH_FORMATS:?} with {usage:?} (for the depth buffer)"))
        })
}

/// What each colour target is cleared to: zeros, "background" (a view depth of 0) for all.
const CLEAR: [vk::ClearColorValue; 4] = [
    vk::ClearColorValue { uint32: [0; 4] },
    vk::ClearColorValue { uint32: [0; 4] },
    vk::ClearColorValue { float32: [0.0; 4] },
    vk::ClearColorValue { float32: [0.0; 4] },
];

/// The G-buffer images, read by the later passes as storage images in `GENERAL` layout (the
/// module docs give their layout).
pub struct GBuffer {
    /// Shading normal and `k_v`.
    pub shading: Image,
    /// Facet normal, material id and the sign of n·v.
    pub lines: Image,
    /// Linear view depth.
    pub view_depth: Image,
    /// `√c_d` and the ambient texture's factor.
    pub paint: Image,
    /// The depth buffer.
    pub depth: Image,
}

impl GBuffer {
    fn colors(&self) -> [&Image; 4] {
        [&self.shading, &self.lines, &self.view_depth, &self.paint]
    }
}

/// The G-buffer pass: pipelines, layouts, its frame descriptor set and its images.
pub struct GBufferPass {
    frame_set: Option<descriptors::OwnedSet>,
    /// The layout of each material's set (diffuse and ambient textures).
    pub material_layout: vk::DescriptorSetLayout,
    layout: vk::PipelineLayout,
    /// The pipelines built so far, each for what its draws read; the first reads everything.
    pipelines: Vec<(DrawFeatures, vk::Pipeline)>,
    /// The depth buffer's format ([`depth_format`]).
    depth_format: vk::Format,
    /// The test of holed meshes' caps ([`BackFaces::Tested`]).
    caps: CapTest,
    /// The images written, sized to the output.
    pub images: GBuffer,
}

/// The test of holed meshes' caps ([`GBufferPass::record`]).
#[derive(Default)]
struct CapTest {
    /// Draws the caps' front faces against the depth, writing nothing.
    pipeline: vk::Pipeline,
    /// A query a tested draw, counting its caps' samples in front.
    queries: vk::QueryPool,
    /// [`MAX_TESTED_DRAWS`] indirect draws of the tested draws' back faces, then (at
    /// [`COUNTS_OFFSET`]) their counts: the queries' results.
    draws: Option<Buffer>,
    /// Gives each indirect draw one instance where its count is not zero, none where it is
    /// (`glsl/cap_test.comp`).
    kernel: Option<ComputeKernel>,
}

/// The cap test kernel's set: the indirect draws and counts.
const CAP_TEST_BINDINGS: [descriptors::Binding; 1] =
    [(0, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE)];

/// The most draws a frame whose caps the G-buffer pass tests; the others draw their back faces.
pub const MAX_TESTED_DRAWS: usize = 64;

/// The bytes of an indirect indexed draw.
const INDIRECT_STRIDE: u32 = std::mem::size_of::<vk::DrawIndexedIndirectCommand>() as u32;

/// Where the indirect draws' counts start in [`CapTest::draws`].
const COUNTS_OFFSET: u64 = MAX_TESTED_DRAWS as u64 * INDIRECT_STRIDE as u64;

const FRAME_BINDINGS: [descriptors::Binding; 1] = [(
    0,
    vk::DescriptorType::UNIFORM_BUFFER,
    vk::ShaderStageFlags::from_raw(
        vk::ShaderStageFlags::VERTEX.as_raw() | vk::ShaderStageFlags::FRAGMENT.as_raw(),
    ),
)];

impl GBufferPass {
    /// Creates the pass for outputs of `extent`, reading frame uniforms from `frame_uniforms`.
    pub fn new(ctx: &Context, extent: vk::Extent2D, frame_uniforms: vk::Buffer) -> Result<Self> {
        let usage = vk::FormatFeatureFlags::COLOR_ATTACHMENT
            | vk::FormatFeatureFlags::STORAGE_IMAGE
            | vk::FormatFeatureFlags::TRANSFER_SRC;
        for format in COLOR_FORMATS {
            ctx.require_format(format, usage, "the G-buffer")?;
        }
        let depth_format = depth_format(ctx)?;
        let device = ctx.device();
        let mut pass = GBufferPass {
            frame_set: None,
            material_layout: vk::DescriptorSetLayout::null(),
            layout: vk::PipelineLayout::null(),
            pipelines: Vec::new(),
            depth_format,
            caps: CapTest::default(),
            images: create_images(ctx, extent)?,
        };
        // Every handle above is destroyed by `destroy` if a later step fails.
        let built = (|| {
            pass.material_layout = descriptors::set_layout(device, &MATERIAL_BINDINGS)?;
            let frame_set =
                pass.frame_set.insert(descriptors::OwnedSet::new(device, &FRAME_BINDINGS)?);
            descriptors::write(
                device,
                frame_set.set,
                &[(0, Resource::UniformBuffer(frame_uniforms))],
            );
            let frame_layout = frame_set.layout;
            let push = vk::PushConstantRange::default()
                .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT)
                .size(std::mem::size_of::<crate::gpu::types::MaterialUniforms>() as u32);
            pass.layout =
                pipeline::pipeline_layout(device, &[frame_layout, pass.material_layout], &[push])?;
            pass.prepare(device, DrawFeatures::ALL)?;
            pass.caps.pipeline = create_caps_pipeline(device, pass.layout, depth_format)?;
            let info = vk::QueryPoolCreateInfo::default()
                .query_type(vk::QueryType::OCCLUSION)
                .query_count(MAX_TESTED_DRAWS as u32);
            // SAFETY: a valid create info; destroyed by `destroy`.
            pass.caps.queries =
                unsafe { device.create_query_pool(&info, None) }.vk("vkCreateQueryPool")?;
            let usage = vk::BufferUsageFlags::INDIRECT_BUFFER
                | vk::BufferUsageFlags::STORAGE_BUFFER
                | vk::BufferUsageFlags::TRANSFER_DST;
            let size = COUNTS_OFFSET + 4 * MAX_TESTED_DRAWS as u64;
            let draws = ctx.create_buffer("cap test", size, usage, MemoryLocation::GpuOnly)?;
            let buffer = draws.raw;
            pass.caps.draws = Some(draws);
            let kernel = pass.caps.kernel.insert(ComputeKernel::new(
                device,
                &CAP_TEST_BINDINGS,
                1,
                8,
                spirv::CAP_TEST_COMP,
                &[0],
            )?);
            descriptors::write(device, kernel.sets[0], &[(0, Resource::StorageBuffer(buffer))]);
            Ok(())
        })();
        match built {
            Ok(()) => Ok(pass),
            Err(e) => {
                pass.destroy(ctx);
                Err(e)
            }
        }
    }

    /// Builds the pipeline for draws of `features` if it does not exist yet.
    pub fn prepare(&mut self, device: &ash::Device, features: DrawFeatures) -> Result<()> {
        if !self.pipelines.iter().any(|(f, _)| *f == features) {
            let pipeline = create_pipeline(device, self.layout, features, self.depth_format)?;
            self.pipelines.push((features, pipeline));
        }
        Ok(())
    }

    /// The pipeline for draws of `features`: its own if prepared, else one that reads more.
    fn pipeline_for(&self, features: DrawFeatures) -> vk::Pipeline {
        let own = self.pipelines.iter().find(|(f, _)| *f == features);
        own.or_else(|| self.pipelines.iter().find(|(f, _)| f.covers(features)))
            .map_or(vk::Pipeline::null(), |(_, p)| *p)
    }

    /// One barrier on every target: the colour images from access and layout to access and
    /// layout (`colors`), the depth buffer from layout to layout, its tests and writes before
    /// and after.
    fn barrier_targets(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        (src, dst, old, new): (Access, Access, vk::ImageLayout, vk::ImageLayout),
        (old_depth, new_depth): (vk::ImageLayout, vk::ImageLayout),
    ) {
        let colors = self
            .images
            .colors()
            .map(|image| sync::image_barrier_info(image.raw, image.range(), src, dst, old, new));
        let depth = &self.images.depth;
        let depth = sync::image_barrier_info(
            depth.raw,
            depth.range(),
            Access::DEPTH_ATTACHMENT,
            Access::DEPTH_ATTACHMENT,
            old_depth,
            new_depth,
        );
        let [a, b, c, d] = colors;
        sync::image_barriers(device, cmd, &[a, b, c, d, depth]);
    }

    /// Binds the frame's set (set 0 of the pass's layout).
    ///
    /// # Safety
    /// `cmd` is recording, inside the pass's rendering.
    unsafe fn bind_frame(&self, device: &ash::Device, cmd: vk::CommandBuffer) {
        let set = self.frame_set.as_ref().map(|s| s.set).unwrap_or_default();
        let point = vk::PipelineBindPoint::GRAPHICS;
        device.cmd_bind_descriptor_sets(cmd, point, self.layout, 0, &[set], &[]);
    }

    /// Binds what `draw` of `scene` draws with: its pipeline, its buffers (only what changed
    /// since `bound`: the scene's meshes share buffers, added meshes have their own), its
    /// material's set and push constants.
    ///
    /// # Safety
    /// `cmd` is recording, inside the pass's rendering, with the frame's set bound.
    unsafe fn bind(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        scene: &GpuScene,
        draw: &Draw,
        bound: &mut Bound,
    ) {
        let point = vk::PipelineBindPoint::GRAPHICS;
        let pipeline = self.pipeline_for(scene.features(draw));
        if pipeline != bound.pipeline {
            bound.pipeline = pipeline;
            device.cmd_bind_pipeline(cmd, point, pipeline);
        }
        let instances = draw.instances.map_or(vk::Buffer::null(), |i| i.buffer);
        let buffers = [draw.vertex_buffer, draw.shading_buffer, instances, draw.index_buffer];
        if bound.buffers != buffers {
            bound.buffers = buffers;
            let count = if draw.instances.is_some() { 3 } else { 2 };
            device.cmd_bind_vertex_buffers(cmd, 0, &buffers[..count], &[0, 0, 0][..count]);
            device.cmd_bind_index_buffer(cmd, draw.index_buffer, 0, vk::IndexType::UINT32);
        }
        let material = &scene.materials[draw.material];
        device.cmd_bind_descriptor_sets(cmd, point, self.layout, 1, &[material.set], &[]);
        let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        device.cmd_push_constants(cmd, self.layout, stages, 0, bytes_of(&material.uniforms));
    }

    /// Replaces the images with `images` (from [`create_images`], for a new output size) and
    /// destroys the old ones. The GPU must be done with them.
    pub fn replace_images(&mut self, ctx: &Context, images: GBuffer) {
        destroy_images(ctx, std::mem::replace(&mut self.images, images));
    }

    /// Records the pass: transitions the images to attachments, records `first` (the host's
    /// depth drawn in, [`crate::passes::host_depth::Import`], where the frame has one), draws
    /// every mesh with the back faces `faces` says it needs (one per draw of `scene`,
    /// [`GpuScene::back_faces`]; a missing one draws them all), and leaves the colour images in
    /// `GENERAL` for the compute and fragment reads that follow.
    ///
    /// A draw whose caps are tested ([`BackFaces::Tested`]) is drawn with its fronts; then its
    /// caps' front faces are drawn against their depth, writing nothing, in an occlusion query.
    /// A second rendering over the first draws its back faces by an indirect draw of one
    /// instance where that query counted a sample, of none where it counted none: then no ray
    /// enters the mesh through a hole before it meets a front face, so the back faces are
    /// hidden (the argument of [`crate::scene::closure`]). A kernel turns the counts into
    /// instance counts (`vkCmdDrawIndexedIndirectCount` would need no kernel, but lavapipe
    /// 22.3 keeps its count buffer for later indirect draws of the command buffer). At most
    /// [`MAX_TESTED_DRAWS`] draws a frame are tested.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        scene: Option<&GpuScene>,
        faces: &[BackFaces],
        first: Option<&dyn Fn()>,
    ) {
        let extent = self.images.shading.desc.extent;
        // The previous frame's readers (shading, composite, readback copies) must finish before
        // the images are overwritten; their old contents are discarded.
        let earlier_reads =
            Access::COMPUTE_READ.and(Access::FRAGMENT_READ).and(Access::TRANSFER_READ);
        let color = Access::COLOR_ATTACHMENT_WRITE;
        let undefined = vk::ImageLayout::UNDEFINED;
        let (attachment, depth) = (
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
        );
        let colors = (earlier_reads, color, undefined, attachment);
        self.barrier_targets(device, cmd, colors, (undefined, depth));

        let color_attachments: Vec<_> = self
            .images
            .colors()
            .iter()
            .zip(CLEAR)
            .map(|(image, clear)| {
                vk::RenderingAttachmentInfo::default()
                    .image_view(image.view)
                    .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                    .load_op(vk::AttachmentLoadOp::CLEAR)
                    .store_op(vk::AttachmentStoreOp::STORE)
                    .clear_value(vk::ClearValue { color: clear })
            })
            .collect();
        let depth_attachment = vk::RenderingAttachmentInfo::default()
            .image_view(self.images.depth.view)
            .image_layout(vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 },
            });
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .color_attachments(&color_attachments)
            .depth_attachment(&depth_attachment)
            .stencil_attachment(&depth_attachment);
        // The draws whose caps are tested, each with its slot: its query and the indirect draw
        // of its back faces, of no instance until the kernel gives it one (where the query
        // counted a cap sample in front of the fronts).
        let can_test = self.caps.draws.is_some() && self.caps.kernel.is_some();
        let tested: Vec<(usize, u32)> = scene
            .filter(|_| can_test)
            .map(|scene| {
                let tested =
                    scene.draws.iter().enumerate().filter(|(k, d)| {
                        faces.get(*k) == Some(&BackFaces::Tested) && d.caps.is_some()
                    });
                tested.take(MAX_TESTED_DRAWS).zip(0..).map(|((k, _), slot)| (k, slot)).collect()
            })
            .unwrap_or_default();
        let draws_buffer = self.caps.draws.as_ref().map(|b| b.raw);
        if let (Some(scene), Some(buffer), false) = (scene, draws_buffer, tested.is_empty()) {
            let commands: Vec<vk::DrawIndexedIndirectCommand> = tested
                .iter()
                .map(|&(k, _)| {
                    let draw = &scene.draws[k];
                    vk::DrawIndexedIndirectCommand {
                        index_count: draw.index_count - draw.open_indices(),
                        // Set by the kernel from the query.
                        instance_count: 0,
                        first_index: draw.first_index,
                        vertex_offset: draw.vertex_offset,
                        first_instance: 0,
                    }
                })
                .collect();
            // The previous frame's copy, kernel and indirect draws used the buffer.
            let earlier = Access::INDIRECT_READ
                .and(Access::COMPUTE_READ)
                .and(Access::COMPUTE_WRITE)
                .and(Access::TRANSFER_WRITE);
            sync::memory_barrier(device, cmd, earlier, Access::TRANSFER_WRITE);
            // SAFETY: a command buffer in the recording state, outside a render pass; the
            // buffer holds MAX_TESTED_DRAWS commands, the pool as many queries.
            unsafe {
                device.cmd_update_buffer(cmd, buffer, 0, slice_bytes(&commands));
                device.cmd_reset_query_pool(cmd, self.caps.queries, 0, tested.len() as u32);
            }
        }

        // SAFETY: a command buffer in the recording state; every handle belongs to this device
        // and lives until the frame completes (owners wait for the device before destroying).
        unsafe {
            device.cmd_begin_rendering(cmd, &rendering);
            if let Some(first) = first {
                pipeline::set_viewport(device, cmd, extent);
                first();
            }
            if let Some(scene) = scene {
                pipeline::set_viewport(device, cmd, extent);
                self.bind_frame(device, cmd);
                let mut bound = Bound::default();
                for (k, draw) in scene.draws.iter().enumerate() {
                    self.bind(device, cmd, scene, draw, &mut bound);
                    // Back faces where the view cannot see them (a CPU driver sets up and
                    // rasterises every triangle it is given, hidden or not), but both sides of
                    // the triangles the closure leaves out, which are the range's last.
                    let open = draw.open_indices();
                    let closed = draw.index_count - open;
                    // A draw past the tested ones keeps its back faces.
                    let culled = match faces.get(k) {
                        Some(BackFaces::Hidden) => true,
                        Some(BackFaces::Tested) => tested.binary_search_by_key(&k, |t| t.0).is_ok(),
                        _ => false,
                    };
                    if culled {
                        draw_range(device, cmd, draw, vk::CullModeFlags::BACK, 0, closed);
                        draw_range(device, cmd, draw, vk::CullModeFlags::NONE, closed, open);
                    } else {
                        let all = draw.index_count;
                        draw_range(device, cmd, draw, vk::CullModeFlags::NONE, 0, all);
                    }
                }
                // The caps of the tested draws, against the fronts' depth, each counted by its
                // occlusion query.
                if !tested.is_empty() {
                    let point = vk::PipelineBindPoint::GRAPHICS;
                    device.cmd_bind_pipeline(cmd, point, self.caps.pipeline);
                    device.cmd_set_cull_mode(cmd, vk::CullModeFlags::BACK);
                    for &(k, slot) in &tested {
                        let Some(caps) = scene.draws[k].caps else { continue };
                        let flags = vk::QueryControlFlags::empty();
                        device.cmd_begin_query(cmd, self.caps.queries, slot, flags);
                        device.cmd_bind_vertex_buffers(cmd, 0, &[caps.buffer], &[0]);
                        device.cmd_draw(cmd, caps.count, 1, caps.first, 0);
                        device.cmd_end_query(cmd, self.caps.queries, slot);
                    }
                }
            }
            device.cmd_end_rendering(cmd);
        }

        // The back faces of the tested draws, drawn where a cap showed (an indirect draw of
        // no indices elsewhere), in a second rendering over the first's results.
        if let (Some(scene), Some(buffer), false) = (scene, draws_buffer, tested.is_empty()) {
            // The second rendering loads what the first stored.
            let loads = (color, Access::COLOR_ATTACHMENT, attachment, attachment);
            self.barrier_targets(device, cmd, loads, (depth, depth));
            // Each query's count of cap samples in front, for the kernel.
            // SAFETY: outside a render pass; the queries were reset and ended above.
            unsafe {
                device.cmd_copy_query_pool_results(
                    cmd,
                    self.caps.queries,
                    0,
                    tested.len() as u32,
                    buffer,
                    COUNTS_OFFSET,
                    4,
                    vk::QueryResultFlags::WAIT,
                );
            }
            let kernel_access = Access::COMPUTE_READ.and(Access::COMPUTE_WRITE);
            sync::memory_barrier(device, cmd, Access::TRANSFER_WRITE, kernel_access);
            if let Some(kernel) = &self.caps.kernel {
                let push = [tested.len() as u32, (COUNTS_OFFSET / 4) as u32];
                let extent = vk::Extent2D { width: tested.len() as u32, height: 1 };
                kernel.dispatch(device, cmd, (0, 0), slice_bytes(&push), extent, 64);
            }
            sync::memory_barrier(device, cmd, Access::COMPUTE_WRITE, Access::INDIRECT_READ);
            let load = vk::AttachmentLoadOp::LOAD;
            let color_attachments: Vec<_> =
                color_attachments.iter().map(|a| a.load_op(load)).collect();
            let depth_attachment = depth_attachment.load_op(load);
            let rendering = vk::RenderingInfo::default()
                .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
                .layer_count(1)
                .color_attachments(&color_attachments)
                .depth_attachment(&depth_attachment)
                .stencil_attachment(&depth_attachment);
            // SAFETY: as above; the buffer holds a command per tested draw.
            unsafe {
                device.cmd_begin_rendering(cmd, &rendering);
                pipeline::set_viewport(device, cmd, extent);
                self.bind_frame(device, cmd);
                let mut bound = Bound::default();
                for &(k, slot) in &tested {
                    let draw = &scene.draws[k];
                    self.bind(device, cmd, scene, draw, &mut bound);
                    device.cmd_set_cull_mode(cmd, vk::CullModeFlags::FRONT);
                    let offset = u64::from(slot) * INDIRECT_STRIDE as u64;
                    device.cmd_draw_indexed_indirect(cmd, buffer, offset, 1, INDIRECT_STRIDE);
                }
                device.cmd_end_rendering(cmd);
            }
        }

        // The colour images are read by the passes that follow, the stencil by the full-screen
        // passes' tests.
        let reads = Access::COMPUTE_READ.and(Access::FRAGMENT_READ);
        let to_general = (color, reads, attachment, vk::ImageLayout::GENERAL);
        let read_only = vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL;
        self.barrier_targets(device, cmd, to_general, (depth, read_only));
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        let device = ctx.device();
        // SAFETY: created by this pass on this device; null handles are ignored by Vulkan.
        unsafe {
            for (_, pipeline) in &self.pipelines {
                device.destroy_pipeline(*pipeline, None);
            }
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_descriptor_set_layout(self.material_layout, None);
            device.destroy_pipeline(self.caps.pipeline, None);
            device.destroy_query_pool(self.caps.queries, None);
        }
        if let Some(buffer) = self.caps.draws {
            ctx.destroy_buffer(buffer);
        }
        if let Some(kernel) = &self.caps.kernel {
            kernel.destroy(device);
        }
        if let Some(set) = &self.frame_set {
            set.destroy(device);
        }
        destroy_images(ctx, self.images);
    }
}

/// `oct_decode` of `glsl/common.glsl`, with the same operations in the same order (so the
/// same bits): a point of [−1, 1]² to a unit vector.
pub fn oct_decode(e: [f32; 2]) -> [f32; 3] {
    let mut n = [e[0], e[1], 1.0 - e[0].abs() - e[1].abs()];
    let t = (-n[2]).max(0.0);
    n[0] += if n[0] >= 0.0 { -t } else { t };
    n[1] += if n[1] >= 0.0 { -t } else { t };
    let length = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|c| c / length)
}

/// `dequantize_snorm` of `glsl/common.glsl`.
fn dequantize(q: u32, bits: u32) -> f32 {
    q as f32 / ((1u32 << bits) - 1) as f32 * 2.0 - 1.0
}

/// A `shading` texel: the unit shading normal and `k_v`.
pub fn decode_shading(texel: u32) -> ([f32; 3], f32) {
    use crate::vk::shaders::shared::{GBUFFER_KV_SHIFT, GBUFFER_NORMAL_BITS};
    let (bits, mask) = (GBUFFER_NORMAL_BITS, (1u32 << GBUFFER_NORMAL_BITS) - 1);
    let e = [dequantize(texel & mask, bits), dequantize((texel >> bits) & mask, bits)];
    (oct_decode(e), (texel >> GBUFFER_KV_SHIFT) as f32 / 255.0)
}

/// A `lines` texel: the unit facet normal, the material id and whether the mesh's own normal
/// faces away from the eye.
pub fn decode_lines(texel: u32) -> ([f32; 3], u32, bool) {
    use crate::vk::shaders::shared::{
        GBUFFER_FACET_BITS, GBUFFER_FACING_AWAY, GBUFFER_MATERIAL_MASK, GBUFFER_MATERIAL_SHIFT,
    };
    let (bits, mask) = (GBUFFER_FACET_BITS, (1u32 << GBUFFER_FACET_BITS) - 1);
    let e = [dequantize(texel & mask, bits), dequantize((texel >> bits) & mask, bits)];
    let material = (texel >> GBUFFER_MATERIAL_SHIFT) & GBUFFER_MATERIAL_MASK;
    (oct_decode(e), material, texel & GBUFFER_FACING_AWAY != 0)
}

/// How a [`Vertex`] buffer feeds a vertex shader: one binding, and the attributes position
/// (location 0), normal (1), uv (2) and curvature (3), in that order, so a shader that reads
/// only the first few can take a prefix.
pub fn vertex_input(
) -> ([vk::VertexInputBindingDescription; 1], [vk::VertexInputAttributeDescription; 5]) {
    let bindings = [vk::VertexInputBindingDescription::default()
        .binding(0)
        .stride(std::mem::size_of::<Vertex>() as u32)
        .input_rate(vk::VertexInputRate::VERTEX)];
    let attribute = |location: u32, format: vk::Format, offset: usize| {
        vk::VertexInputAttributeDescription::default()
            .location(location)
            .binding(0)
            .format(format)
            .offset(offset as u32)
    };
    let attributes = [
        attribute(0, vk::Format::R32G32B32_SFLOAT, std::mem::offset_of!(Vertex, position)),
        attribute(1, vk::Format::R32G32B32_SFLOAT, std::mem::offset_of!(Vertex, normal)),
        attribute(2, vk::Format::R32G32_SFLOAT, std::mem::offset_of!(Vertex, uv)),
        attribute(3, vk::Format::R32_SFLOAT, std::mem::offset_of!(Vertex, curvature)),
        attribute(4, vk::Format::R8G8B8A8_UNORM, std::mem::offset_of!(Vertex, color)),
    ];
    (bindings, attributes)
}

/// The G-buffer's vertex input: [`vertex_input`]'s binding 0, and binding 1, the shading field
/// (`[f32; 4]` per vertex: the smoothed shading normal and curvature, location 5); `instanced`:
/// binding 2, per instance, an [`crate::gpu::types::InstanceData`] (the model matrix's rows at
/// locations 6–8, the normal matrix's at 9–11).
fn gbuffer_vertex_input(
    instanced: bool,
) -> (Vec<vk::VertexInputBindingDescription>, Vec<vk::VertexInputAttributeDescription>) {
    let ([vertices], [a0, a1, a2, a3, a4]) = vertex_input();
    let shading = vk::VertexInputBindingDescription::default()
        .binding(1)
        .stride(std::mem::size_of::<[f32; 4]>() as u32)
        .input_rate(vk::VertexInputRate::VERTEX);
    let field = vk::VertexInputAttributeDescription::default()
        .location(5)
        .binding(1)
        .format(vk::Format::R32G32B32A32_SFLOAT)
        .offset(0);
    let mut bindings = vec![vertices, shading];
    let mut attributes = vec![a0, a1, a2, a3, a4, field];
    if instanced {
        bindings.push(
            vk::VertexInputBindingDescription::default()
                .binding(2)
                .stride(std::mem::size_of::<crate::gpu::types::InstanceData>() as u32)
                .input_rate(vk::VertexInputRate::INSTANCE),
        );
        attributes.extend((0..6).map(|row| {
            vk::VertexInputAttributeDescription::default()
                .location(6 + row)
                .binding(2)
                .format(vk::Format::R32G32B32A32_SFLOAT)
                .offset(row * 16)
        }));
    }
    (bindings, attributes)
}

fn create_pipeline(
    device: &ash::Device,
    layout: vk::PipelineLayout,
    features: DrawFeatures,
    depth_format: vk::Format,
) -> Result<vk::Pipeline> {
    let (bindings, attributes) = gbuffer_vertex_input(features.instanced);
    // A variant of the shader for what the draws read, not specialisation constants: with the
    // texture and colour reads dead behind a constant, lavapipe's G-buffer pass took 1.6 times as
    // long on the bunny (docs/PERF.md's tried table).
    let fragment = match (features.textured, features.coloured) {
        (false, false) => spirv::GBUFFER_FRAG,
        (true, false) => spirv::GBUFFER_TEXTURED_FRAG,
        (false, true) => spirv::GBUFFER_COLOURED_FRAG,
        (true, true) => spirv::GBUFFER_TEXTURED_COLOURED_FRAG,
    };
    pipeline::graphics_pipeline(
        device,
        &pipeline::GraphicsDesc {
            vertex: if features.instanced {
                spirv::GBUFFER_INSTANCED_VERT
            } else {
                spirv::GBUFFER_VERT
            },
            fragment,
            fragment_specialization: None,
            vertex_bindings: &bindings,
            vertex_attributes: &attributes,
            color_formats: &COLOR_FORMATS,
            depth: Some(pipeline::DepthStencil {
                format: depth_format,
                depth_test: pipeline::DepthTest::Less,
                depth_only: false,
                stencil: Some(pipeline::StencilTest {
                    compare_mask: 0,
                    write_mask: STENCIL_GEOMETRY,
                    reference: STENCIL_GEOMETRY,
                }),
            }),
            write_color: true,
            blend_max: false,
            blend_over: false,
            layout,
            dynamic_front_face: features.instanced,
            dynamic_cull_mode: true,
        },
    )
}

/// What [`GBufferPass::bind`] bound last.
#[derive(Default)]
struct Bound {
    pipeline: vk::Pipeline,
    /// Vertices, shading field, instances, indices.
    buffers: [vk::Buffer; 4],
}

/// Draws `count` indices of `draw` from its `offset`th (nothing for none), culling `cull`, at
/// each of its instances or once.
///
/// # Safety
/// `cmd` is recording, inside the pass's rendering, with `draw` bound ([`GBufferPass::bind`]).
unsafe fn draw_range(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    draw: &Draw,
    cull: vk::CullModeFlags,
    offset: u32,
    count: u32,
) {
    if count == 0 {
        return;
    }
    device.cmd_set_cull_mode(cmd, cull);
    let first_index = draw.first_index + offset;
    let draw_indexed = |instances: u32, first_instance: u32| {
        let vertex_offset = draw.vertex_offset;
        device.cmd_draw_indexed(cmd, count, instances, first_index, vertex_offset, first_instance)
    };
    match draw.instances {
        None => draw_indexed(1, 0),
        Some(i) => {
            // A mirroring instance turns the winding over on screen: its fronts are clockwise
            // (gl_FrontFacing lights the back of an open surface).
            let sides = [
                (vk::FrontFace::COUNTER_CLOCKWISE, i.direct, i.first),
                (vk::FrontFace::CLOCKWISE, i.mirrored, i.first + i.direct),
            ];
            for (front, count, first) in sides {
                if count > 0 {
                    device.cmd_set_front_face(cmd, front);
                    draw_indexed(count, first);
                }
            }
        }
    }
}

/// The pipeline of the cap test: the caps' triangles (positions only) with the G-buffer's
/// frame set (its `layout`), their front faces (the cull mode is dynamic) tested against the
/// depth and written nowhere.
fn create_caps_pipeline(
    device: &ash::Device,
    layout: vk::PipelineLayout,
    depth_format: vk::Format,
) -> Result<vk::Pipeline> {
    let bindings = [vk::VertexInputBindingDescription::default()
        .binding(0)
        .stride(12)
        .input_rate(vk::VertexInputRate::VERTEX)];
    let attributes = [vk::VertexInputAttributeDescription::default()
        .location(0)
        .binding(0)
        .format(vk::Format::R32G32B32_SFLOAT)
        .offset(0)];
    pipeline::graphics_pipeline(
        device,
        &pipeline::GraphicsDesc {
            vertex: spirv::CAPS_VERT,
            fragment: spirv::STENCIL_FRAG,
            fragment_specialization: None,
            vertex_bindings: &bindings,
            vertex_attributes: &attributes,
            color_formats: &COLOR_FORMATS,
            depth: Some(pipeline::DepthStencil {
                format: depth_format,
                depth_test: pipeline::DepthTest::LessNoWrite,
                depth_only: false,
                stencil: None,
            }),
            write_color: false,
            blend_max: false,
            blend_over: false,
            layout,
            dynamic_front_face: false,
            dynamic_cull_mode: true,
        },
    )
}

/// Creates the G-buffer images for outputs of `extent`; on failure, none is left behind.
pub fn create_images(ctx: &Context, extent: vk::Extent2D) -> Result<GBuffer> {
    let depth = depth_format(ctx)?;
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
        | vk::ImageUsageFlags::STORAGE
        | vk::ImageUsageFlags::TRANSFER_SRC;
    let names = ["gbuffer shading", "gbuffer lines", "gbuffer view depth", "gbuffer paint"];
    let mut made = Vec::new();
    for (name, format) in names.iter().zip(COLOR_FORMATS) {
        match ctx.create_image(name, ImageDesc::new_2d(format, extent).usage(usage)) {
            Ok(image) => made.push(image),
            Err(e) => {
                made.into_iter().for_each(|image| ctx.destroy_image(image));
                return Err(e);
            }
        }
    }
    let depth = ctx.create_image(
        "gbuffer depth",
        ImageDesc::new_2d(depth, extent)
            .usage(vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT)
            .aspect(vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL),
    );
    let depth = match depth {
        Ok(depth) => depth,
        Err(e) => {
            made.into_iter().for_each(|image| ctx.destroy_image(image));
            return Err(e);
        }
    };
    let mut made = made.into_iter();
    let mut next = || made.next().ok_or_else(|| Error::invalid("gbuffer", "missing image"));
    Ok(GBuffer { shading: next()?, lines: next()?, view_depth: next()?, paint: next()?, depth })
}

/// Destroys images of [`create_images`]. The GPU must be done with them.
pub fn destroy_images(ctx: &Context, images: GBuffer) {
    let GBuffer { shading, lines, view_depth, paint, depth } = images;
    for image in [shading, lines, view_depth, paint, depth] {
        ctx.destroy_image(image);
    }
}
