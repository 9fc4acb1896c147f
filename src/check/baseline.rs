//! The benchmarks' baseline (issue 7, SPEC §8 `baseline_forward_ms`): the same scene drawn by a
//! plain Lambert forward pass — one draw per mesh, depth test, one light — into an
//! `R8G8B8A8_SRGB` image of the same size, timed with GPU timestamps. It shows what a frame
//! costs without gongbi's passes, on the same device in the same run.

use ash::vk;
use glam::{Mat4, Vec3};

use crate::error::{Error, Result, VkContext};
use crate::gpu::types::{bytes_of, slice_bytes};
use crate::scene::camera::Camera;
use crate::scene::{Scene, Vertex};
use crate::vk::context::Context;
use crate::vk::memory::{Buffer, Image, ImageDesc};
use crate::vk::pipeline;
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};

#[repr(C)]
#[derive(Clone, Copy)]
struct Push {
    view_proj: [[f32; 4]; 4],
    light: [f32; 4],
    color: [f32; 4],
}

/// A Lambert forward renderer of one scene at one size, for timing only.
pub struct ForwardBaseline {
    vertices: Buffer,
    indices: Buffer,
    /// (first index, index count, vertex offset, diffuse colour) per draw.
    draws: Vec<(u32, u32, i32, [f32; 3])>,
    color: Image,
    depth: Image,
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
    queries: vk::QueryPool,
    light: Vec3,
}

/// What `ForwardBaseline::new` has made so far, destroyed whole if a later step fails.
#[derive(Default)]
struct Parts {
    vertices: Option<Buffer>,
    indices: Option<Buffer>,
    color: Option<Image>,
    depth: Option<Image>,
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
    queries: vk::QueryPool,
}

impl Parts {
    fn build(
        &mut self,
        ctx: &Context,
        vertices: &[Vertex],
        indices: &[u32],
        extent: vk::Extent2D,
    ) -> Result<()> {
        let device = ctx.device();
        let vertex_usage = vk::BufferUsageFlags::VERTEX_BUFFER;
        self.vertices =
            Some(ctx.upload_buffer("baseline vertices", slice_bytes(vertices), vertex_usage)?);
        let index_usage = vk::BufferUsageFlags::INDEX_BUFFER;
        self.indices =
            Some(ctx.upload_buffer("baseline indices", slice_bytes(indices), index_usage)?);
        self.color = Some(
            ctx.create_image(
                "baseline colour",
                ImageDesc::new_2d(vk::Format::R8G8B8A8_SRGB, extent)
                    .usage(vk::ImageUsageFlags::COLOR_ATTACHMENT),
            )?,
        );
        self.depth = Some(
            ctx.create_image(
                "baseline depth",
                ImageDesc::new_2d(vk::Format::D32_SFLOAT, extent)
                    .usage(vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT)
                    .aspect(vk::ImageAspectFlags::DEPTH),
            )?,
        );
        let push = vk::PushConstantRange::default()
            .stage_flags(vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT)
            .size(std::mem::size_of::<Push>() as u32);
        self.layout = pipeline::pipeline_layout(device, &[], &[push])?;
        // The forward shader reads position and normal: the first two of the G-buffer's inputs.
        let (bindings, attributes) = crate::passes::gbuffer::vertex_input();
        self.pipeline = pipeline::graphics_pipeline(
            device,
            &pipeline::GraphicsDesc {
                vertex: spirv::FORWARD_VERT,
                fragment: spirv::FORWARD_FRAG,
                fragment_specialization: None,
                vertex_bindings: &bindings,
                vertex_attributes: &attributes[..2],
                color_formats: &[vk::Format::R8G8B8A8_SRGB],
                depth: Some(pipeline::DepthStencil::depth(vk::Format::D32_SFLOAT)),
                write_color: true,
                blend_max: false,
                blend_over: false,
                layout: self.layout,
                dynamic_front_face: false,
                dynamic_cull_mode: false,
            },
        )?;
        // SAFETY: plain object creation on a valid device; `destroy` frees what exists.
        unsafe {
            let pool_info = vk::CommandPoolCreateInfo::default()
                .queue_family_index(ctx.queue_family())
                .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
            self.pool = device.create_command_pool(&pool_info, None).vk("vkCreateCommandPool")?;
            let allocate = vk::CommandBufferAllocateInfo::default()
                .command_pool(self.pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            self.cmd =
                device.allocate_command_buffers(&allocate).vk("vkAllocateCommandBuffers")?[0];
            self.fence =
                device.create_fence(&vk::FenceCreateInfo::default(), None).vk("vkCreateFence")?;
            let query_info = vk::QueryPoolCreateInfo::default()
                .query_type(vk::QueryType::TIMESTAMP)
                .query_count(2);
            self.queries = device.create_query_pool(&query_info, None).vk("vkCreateQueryPool")?;
        }
        Ok(())
    }

    fn finish(self, draws: Vec<(u32, u32, i32, [f32; 3])>, light: Vec3) -> Option<ForwardBaseline> {
        Some(ForwardBaseline {
            vertices: self.vertices?,
            indices: self.indices?,
            draws,
            color: self.color?,
            depth: self.depth?,
            layout: self.layout,
            pipeline: self.pipeline,
            pool: self.pool,
            cmd: self.cmd,
            fence: self.fence,
            queries: self.queries,
            light,
        })
    }

    fn destroy(self, ctx: &Context) {
        let device = ctx.device();
        // SAFETY: ours, never submitted; null handles are ignored.
        unsafe {
            device.destroy_query_pool(self.queries, None);
            device.destroy_fence(self.fence, None);
            device.destroy_command_pool(self.pool, None);
            device.destroy_pipeline(self.pipeline, None);
            device.destroy_pipeline_layout(self.layout, None);
        }
        self.depth.into_iter().chain(self.color).for_each(|i| ctx.destroy_image(i));
        self.indices.into_iter().chain(self.vertices).for_each(|b| ctx.destroy_buffer(b));
    }
}

impl ForwardBaseline {
    /// Uploads `scene` and builds the pass for `extent`.
    pub fn new(ctx: &Context, scene: &Scene, extent: vk::Extent2D) -> Result<Self> {
        crate::gpu::scene::validate(scene)?;
        // Instances as copies: the baseline draws the same triangles in world coordinates.
        let scene = &*scene.flattened();
        let (mut vertices, mut indices, mut draws) = (Vec::<Vertex>::new(), Vec::new(), Vec::new());
        for mesh in scene.meshes.iter().filter(|m| !m.indices.is_empty()) {
            let color = scene.materials[mesh.material].diffuse;
            draws.push((
                indices.len() as u32,
                mesh.indices.len() as u32,
                vertices.len() as i32,
                color,
            ));
            vertices.extend_from_slice(&mesh.vertices);
            // The G-buffer's order: the two passes draw the same triangles the same way.
            indices.extend(crate::gpu::scene::draw_order(mesh));
        }
        if draws.is_empty() {
            return Err(Error::invalid("scene", "no triangles to draw"));
        }
        let light = scene
            .lights
            .directional
            .first()
            .map_or(Vec3::Y, |l| Vec3::from(l.direction).normalize_or_zero());
        let mut made = Parts::default();
        match made.build(ctx, &vertices, &indices, extent) {
            Ok(()) => {
                made.finish(draws, light).ok_or_else(|| Error::invalid("baseline", "incomplete"))
            }
            Err(e) => {
                made.destroy(ctx);
                Err(e)
            }
        }
    }

    /// Renders one frame seen by `camera`, waits for it, and returns its GPU milliseconds.
    pub fn frame_ms(&self, ctx: &Context, camera: &Camera) -> Result<f64> {
        let device = ctx.device();
        let extent = self.color.desc.extent;
        let aspect = extent.width as f32 / extent.height as f32;
        let view_proj: Mat4 = camera.proj(aspect) * camera.view();
        // SAFETY: our own command buffer, images and pool; the fence wait below makes the
        // command buffer idle before the next frame resets it.
        unsafe {
            device
                .reset_command_buffer(self.cmd, vk::CommandBufferResetFlags::empty())
                .vk("vkResetCommandBuffer")?;
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            device.begin_command_buffer(self.cmd, &begin).vk("vkBeginCommandBuffer")?;
            let cmd = self.cmd;
            device.cmd_reset_query_pool(cmd, self.queries, 0, 2);
            sync::image_barriers(
                device,
                cmd,
                &[
                    sync::image_barrier_info(
                        self.color.raw,
                        self.color.range(),
                        Access::COLOR_ATTACHMENT_WRITE,
                        Access::COLOR_ATTACHMENT_WRITE,
                        vk::ImageLayout::UNDEFINED,
                        vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                    ),
                    sync::image_barrier_info(
                        self.depth.raw,
                        self.depth.range(),
                        Access::DEPTH_ATTACHMENT,
                        Access::DEPTH_ATTACHMENT,
                        vk::ImageLayout::UNDEFINED,
                        vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
                    ),
                ],
            );
            device.cmd_write_timestamp2(
                cmd,
                vk::PipelineStageFlags2::ALL_COMMANDS,
                self.queries,
                0,
            );
            let color = vk::RenderingAttachmentInfo::default()
                .image_view(self.color.view)
                .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::STORE)
                .clear_value(vk::ClearValue { color: vk::ClearColorValue { float32: [1.0; 4] } });
            let depth = vk::RenderingAttachmentInfo::default()
                .image_view(self.depth.view)
                .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::DONT_CARE)
                .clear_value(vk::ClearValue {
                    depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 },
                });
            let rendering = vk::RenderingInfo::default()
                .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
                .layer_count(1)
                .color_attachments(std::slice::from_ref(&color))
                .depth_attachment(&depth);
            device.cmd_begin_rendering(cmd, &rendering);
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, self.pipeline);
            pipeline::set_viewport(device, cmd, extent);
            device.cmd_bind_vertex_buffers(cmd, 0, &[self.vertices.raw], &[0]);
            device.cmd_bind_index_buffer(cmd, self.indices.raw, 0, vk::IndexType::UINT32);
            for &(first, count, offset, [r, g, b]) in &self.draws {
                let push = Push {
                    view_proj: view_proj.to_cols_array_2d(),
                    light: self.light.extend(0.0).to_array(),
                    color: [r, g, b, 1.0],
                };
                device.cmd_push_constants(
                    cmd,
                    self.layout,
                    vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
                    0,
                    bytes_of(&push),
                );
                device.cmd_draw_indexed(cmd, count, 1, first, offset, 0);
            }
            device.cmd_end_rendering(cmd);
            device.cmd_write_timestamp2(
                cmd,
                vk::PipelineStageFlags2::ALL_COMMANDS,
                self.queries,
                1,
            );
            device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
            device.reset_fences(&[self.fence]).vk("vkResetFences")?;
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            let submit = vk::SubmitInfo2::default().command_buffer_infos(&buffers);
            device.queue_submit2(ctx.queue(), &[submit], self.fence).vk("vkQueueSubmit2")?;
            device.wait_for_fences(&[self.fence], true, u64::MAX).vk("vkWaitForFences")?;
            let mut ticks = [0u64; 2];
            device
                .get_query_pool_results(
                    self.queries,
                    0,
                    &mut ticks,
                    vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
                )
                .vk("vkGetQueryPoolResults")?;
            Ok(ticks[1].saturating_sub(ticks[0]) as f64
                * ctx.info().timestamp_period_ns as f64
                * 1e-6)
        }
    }

    /// Destroys everything. The GPU must be done with it (`frame_ms` waits for its frame).
    pub fn destroy(self, ctx: &Context) {
        let device = ctx.device();
        // SAFETY: ours, idle.
        unsafe {
            device.destroy_query_pool(self.queries, None);
            device.destroy_fence(self.fence, None);
            device.destroy_command_pool(self.pool, None);
            device.destroy_pipeline(self.pipeline, None);
            device.destroy_pipeline_layout(self.layout, None);
        }
        ctx.destroy_image(self.depth);
        ctx.destroy_image(self.color);
        ctx.destroy_buffer(self.indices);
        ctx.destroy_buffer(self.vertices);
    }
}
