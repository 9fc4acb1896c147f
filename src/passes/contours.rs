//! The contour pass (`lines.method = "object"` only): SPEC §5's object-space contours, in two
//! stages. A compute stage (`glsl/contour_cull.comp`) classifies every edge record of the scene
//! ([`crate::gpu::contours`]) against the eye — silhouette, convex or concave crease, or nothing —
//! and appends the lines to a buffer, counting them into an indirect draw; the draw stage makes
//! each line a quad (`glsl/contour.vert`, its width around the projected segment) and writes the
//! pixel's coverage by the line where it is visible against the G-buffer's depth
//! (`glsl/contour.frag`). Classifying in compute keeps the vertex work to the lines alone (a few
//! per cent of the edges); CPU drivers run compute on every core. The coverage image
//! (`R8G8B8A8_UNORM`: silhouette, convex crease, concave crease, material boundary) is blended
//! with `MAX`, so where lines meet or overlap a pixel keeps the larger coverage instead of
//! darkening. The composite inks the lines from it instead of the edge pass's flags. A second
//! attachment (`R8_UNORM`, also `MAX`) marks the pixels a line's centre crosses: the distance
//! field's seeds, so the wash and the water line follow the lines drawn, and the edge pass does
//! not run with this method.
//!
//! In the screen-space method the pass only moves its images to `GENERAL` (no data: the
//! composite and the distance field bind them but do not read them).

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::{Error, Result};
use crate::gpu::contours::EdgeSet;
use crate::gpu::types::{bytes_of, slice_bytes};
use crate::passes::gbuffer::GBuffer;
use crate::passes::strokes::{StrokeBuffers, Strokes};
use crate::passes::FrameBuffers;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Buffer, Image, ImageDesc};
use crate::vk::pipeline;
use crate::vk::shaders::shared::{CONTOUR_GROUPS_PER_ROW, CONTOUR_GROUP_SIZE, CONTOUR_INDEX_MASK};
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};

/// The format of the contour coverage.
pub const CONTOURS_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The format of the centre-line mask.
pub const CENTRES_FORMAT: vk::Format = vk::Format::R8_UNORM;

/// Set 0 of both object-space line passes: the frame uniforms, the G-buffer's view depth, the
/// material table (each line's width, profile and ink are its material's) and the G-buffer's
/// lines (an interior line's material is the surface's under it).
const BINDINGS: [descriptors::Binding; 4] = [
    (
        0,
        vk::DescriptorType::UNIFORM_BUFFER,
        vk::ShaderStageFlags::from_raw(
            vk::ShaderStageFlags::VERTEX.as_raw()
                | vk::ShaderStageFlags::FRAGMENT.as_raw()
                | vk::ShaderStageFlags::COMPUTE.as_raw(),
        ),
    ),
    (1, vk::DescriptorType::STORAGE_IMAGE, FRAGMENT_AND_COMPUTE),
    (2, vk::DescriptorType::STORAGE_TEXEL_BUFFER, CULL_AND_DRAW),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
];

/// The fragment and compute stages: the G-buffer's depth is read by the draw and by the cull
/// stage (each line's visibility for the strokes).
const FRAGMENT_AND_COMPUTE: vk::ShaderStageFlags = vk::ShaderStageFlags::from_raw(
    vk::ShaderStageFlags::FRAGMENT.as_raw() | vk::ShaderStageFlags::COMPUTE.as_raw(),
);

/// Set 1, one per [`EdgeRecords`]: the records, the lines the cull stage keeps, the draw, the
/// welded positions, the records' face materials, the stroke inputs and the strokes' params
/// ([`crate::passes::strokes`]).
const RECORD_BINDINGS: [descriptors::Binding; 7] = [
    (0, vk::DescriptorType::STORAGE_TEXEL_BUFFER, CULL_AND_DRAW),
    (1, vk::DescriptorType::STORAGE_BUFFER, CULL_AND_DRAW),
    (2, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (3, vk::DescriptorType::STORAGE_TEXEL_BUFFER, CULL_AND_DRAW),
    (4, vk::DescriptorType::STORAGE_TEXEL_BUFFER, CULL_AND_DRAW),
    (5, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (6, vk::DescriptorType::STORAGE_TEXEL_BUFFER, vk::ShaderStageFlags::VERTEX),
];

const CULL_AND_DRAW: vk::ShaderStageFlags = vk::ShaderStageFlags::from_raw(
    vk::ShaderStageFlags::VERTEX.as_raw() | vk::ShaderStageFlags::COMPUTE.as_raw(),
);

/// Storage buffers, one a binding in binding order, and their descriptor set: what an
/// object-space line pass (this one, [`crate::passes::interior`]) keeps of a scene.
pub struct BufferSet {
    /// By binding.
    pub buffers: Vec<Buffer>,
    /// Their set.
    pub set: descriptors::OwnedSet,
}

impl BufferSet {
    /// The buffers `make` pushes, in binding order, and a set of `bindings` pointing at them;
    /// on a failure, the buffers made so far are destroyed.
    pub fn new(
        ctx: &Context,
        bindings: &[descriptors::Binding],
        make: impl FnOnce(&mut Vec<Buffer>) -> Result<()>,
    ) -> Result<BufferSet> {
        let mut buffers = Vec::new();
        let made =
            make(&mut buffers).and_then(|()| descriptors::OwnedSet::new(ctx.device(), bindings));
        let set = match made {
            Ok(set) => set,
            Err(e) => {
                for buffer in buffers {
                    ctx.destroy_buffer(buffer);
                }
                return Err(e);
            }
        };
        // A binding of texels reads the buffer's texel view, the others the buffer.
        let texels = |binding: u32| {
            bindings
                .iter()
                .any(|&(b, ty, _)| b == binding && ty == vk::DescriptorType::STORAGE_TEXEL_BUFFER)
        };
        let resources: Vec<_> = buffers
            .iter()
            .enumerate()
            .map(|(binding, b)| match texels(binding as u32) {
                true => (binding as u32, Resource::TexelBuffer(b.texels)),
                false => (binding as u32, Resource::StorageBuffer(b.raw)),
            })
            .collect();
        descriptors::write(ctx.device(), set.set, &resources);
        Ok(BufferSet { buffers, set })
    }

    /// Destroys the buffers and the set. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        self.set.destroy(ctx.device());
        for buffer in self.buffers {
            ctx.destroy_buffer(buffer);
        }
    }
}

/// What reads a frame's segments and indirect draw: the draw (indirect, vertex shader) and the
/// next frame's cull stage.
pub const SEGMENT_READERS: Access = Access {
    stage: vk::PipelineStageFlags2::from_raw(
        vk::PipelineStageFlags2::DRAW_INDIRECT.as_raw()
            | vk::PipelineStageFlags2::VERTEX_SHADER.as_raw()
            | vk::PipelineStageFlags2::COMPUTE_SHADER.as_raw(),
    ),
    access: vk::AccessFlags2::from_raw(
        vk::AccessFlags2::INDIRECT_COMMAND_READ.as_raw()
            | vk::AccessFlags2::SHADER_STORAGE_READ.as_raw()
            | vk::AccessFlags2::SHADER_STORAGE_WRITE.as_raw(),
    ),
};

/// The cull stage's accesses.
pub const CULL: Access = Access {
    stage: vk::PipelineStageFlags2::COMPUTE_SHADER,
    access: vk::AccessFlags2::from_raw(
        vk::AccessFlags2::SHADER_STORAGE_READ.as_raw()
            | vk::AccessFlags2::SHADER_STORAGE_WRITE.as_raw(),
    ),
};

/// Records the reset of the indirect draw `draw` to `vertex_count` 6 and no instance, after the
/// previous frame's cull, draw and vertex reads; ready for the cull stage's writes.
pub fn reset_draw(device: &ash::Device, cmd: vk::CommandBuffer, draw: vk::Buffer) {
    let command = vk::DrawIndirectCommand {
        vertex_count: 6,
        instance_count: 0,
        first_vertex: 0,
        first_instance: 0,
    };
    sync::memory_barrier(device, cmd, SEGMENT_READERS, Access::TRANSFER_WRITE);
    // SAFETY: a command buffer in the recording state; the caller's live buffer of 16 bytes
    // or more with TRANSFER_DST usage.
    unsafe { device.cmd_update_buffer(cmd, draw, 0, bytes_of(&command)) };
    sync::memory_barrier(device, cmd, Access::TRANSFER_WRITE, CULL);
}

/// A colour attachment of `image` in `COLOR_ATTACHMENT_OPTIMAL`, loaded by `load` (cleared to 0)
/// and stored.
pub fn attachment(image: &Image, load: vk::AttachmentLoadOp) -> vk::RenderingAttachmentInfo<'_> {
    vk::RenderingAttachmentInfo::default()
        .image_view(image.view)
        .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
        .load_op(load)
        .store_op(vk::AttachmentStoreOp::STORE)
        .clear_value(vk::ClearValue::default())
}

/// What an object-space line pass (this one, [`crate::passes::interior`]) is made of besides
/// its images and its scenes' records: set 0 (the frame uniforms, the G-buffer's view depth),
/// the layout of its records' set 1, the pipeline layout over both with a compute push-constant
/// block, a cull pipeline per kind of dispatch and the draw pipeline.
pub struct LineKernels {
    set: Option<descriptors::OwnedSet>,
    record_layout: vk::DescriptorSetLayout,
    /// The pipeline layout: set 0, then a records set.
    pub layout: vk::PipelineLayout,
    /// One cull pipeline per specialization constant given to [`LineKernels::new`].
    pub cull: Vec<vk::Pipeline>,
    /// The draw.
    pub pipeline: vk::Pipeline,
}

impl LineKernels {
    /// Set 0 pointing at `gbuffer`'s depth and the frame uniforms, the records' set layout of
    /// `record_bindings`, a push block of `push_bytes`, a pipeline of `cull` for each of
    /// `modes` and the draw `draw` makes; on a failure, nothing is left behind.
    pub fn new(
        ctx: &Context,
        gbuffer: &GBuffer,
        buffers: FrameBuffers,
        record_bindings: &[descriptors::Binding],
        push_bytes: u32,
        (cull, modes): (&[u8], &[u32]),
        draw: impl FnOnce(&ash::Device, vk::PipelineLayout) -> Result<vk::Pipeline>,
    ) -> Result<LineKernels> {
        let device = ctx.device();
        let mut kernels = LineKernels {
            set: None,
            record_layout: vk::DescriptorSetLayout::null(),
            layout: vk::PipelineLayout::null(),
            cull: Vec::new(),
            pipeline: vk::Pipeline::null(),
        };
        let built = (|| {
            let set_layout =
                kernels.set.insert(descriptors::OwnedSet::new(device, &BINDINGS)?).layout;
            kernels.record_layout = descriptors::set_layout(device, record_bindings)?;
            let push = vk::PushConstantRange::default()
                .stage_flags(vk::ShaderStageFlags::COMPUTE)
                .size(push_bytes);
            let layouts = [set_layout, kernels.record_layout];
            kernels.layout = pipeline::pipeline_layout(device, &layouts, &[push])?;
            for &mode in modes {
                kernels.cull.push(pipeline::compute_pipeline(device, cull, kernels.layout, mode)?);
            }
            kernels.pipeline = draw(device, kernels.layout)?;
            kernels.write_set(device, gbuffer, buffers);
            Ok(())
        })();
        match built {
            Ok(()) => Ok(kernels),
            Err(e) => {
                kernels.destroy(device);
                Err(e)
            }
        }
    }

    /// Points set 0 at `gbuffer`'s depth and lines, the frame uniforms and the material table.
    pub fn write_set(&self, device: &ash::Device, gbuffer: &GBuffer, buffers: FrameBuffers) {
        let Some(set) = &self.set else { return };
        descriptors::write(
            device,
            set.set,
            &[
                (0, Resource::UniformBuffer(buffers.frame_uniforms)),
                (1, Resource::StorageImage(gbuffer.view_depth.view)),
                (2, Resource::TexelBuffer(buffers.material_texels)),
                (3, Resource::StorageImage(gbuffer.lines.view)),
            ],
        );
    }

    /// The sets to bind: set 0, then `records`.
    pub fn sets(&self, records: vk::DescriptorSet) -> [vk::DescriptorSet; 2] {
        [self.set.as_ref().map(|s| s.set).unwrap_or_default(), records]
    }

    /// Destroys everything it made. The GPU must be done with it; null handles are ignored.
    pub fn destroy(&self, device: &ash::Device) {
        // SAFETY: created by `new` on this device.
        unsafe {
            for &pipeline in &self.cull {
                device.destroy_pipeline(pipeline, None);
            }
            device.destroy_pipeline(self.pipeline, None);
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_descriptor_set_layout(self.record_layout, None);
        }
        if let Some(set) = &self.set {
            set.destroy(device);
        }
    }
}

/// A scene's edge records on the GPU with what the pass needs to draw them: the welded
/// positions, the lines buffer the cull stage fills, the indirect draw it counts into, and
/// their descriptor set. Made when the scene or the line method changes, never per frame.
pub struct EdgeRecords {
    /// By binding: the records, the lines, the draw, the positions.
    buffers: BufferSet,
    /// The frame's strokes.
    strokes: StrokeBuffers,
    count: u32,
}

/// The binding (and index in [`EdgeRecords::buffers`]) of the indirect draw.
const DRAW: usize = 2;

impl EdgeRecords {
    /// Uploads `edges` and makes the buffers and set to draw them; `None` for no records.
    ///
    /// Errors: more records than `CONTOUR_INDEX_MASK + 1`, or out of memory.
    pub fn new(ctx: &Context, edges: &EdgeSet) -> Result<Option<EdgeRecords>> {
        if edges.records.is_empty() {
            return Ok(None);
        }
        let too_many = || {
            Error::invalid(
                "scene",
                format!(
                    "{} edges (the contour pass takes at most {})",
                    edges.records.len(),
                    CONTOUR_INDEX_MASK as u64 + 1
                ),
            )
        };
        let count = u32::try_from(edges.records.len())
            .ok()
            .filter(|&n| n - 1 <= CONTOUR_INDEX_MASK)
            .ok_or_else(too_many)?;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let indirect =
            storage | vk::BufferUsageFlags::INDIRECT_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
        let buffers = BufferSet::new(ctx, &RECORD_BINDINGS, |buffers| {
            let none = vk::BufferUsageFlags::empty();
            let upload =
                |name: &str, data: &[u8], format| ctx.upload_texels(name, data, none, format);
            let records = slice_bytes(&edges.records);
            buffers.push(upload("contour records", records, vk::Format::R32G32B32A32_UINT)?);
            let lines = u64::from(count) * 4;
            buffers.push(ctx.create_buffer(
                "contour lines",
                lines,
                storage,
                MemoryLocation::GpuOnly,
            )?);
            buffers.push(ctx.create_buffer(
                "contour draw",
                16,
                indirect,
                MemoryLocation::GpuOnly,
            )?);
            let positions = slice_bytes(&edges.positions);
            buffers.push(upload("contour positions", positions, vk::Format::R32G32B32A32_SFLOAT)?);
            let materials = slice_bytes(&edges.materials);
            buffers.push(upload("contour materials", materials, vk::Format::R32_UINT)?);
            Ok(())
        })?;
        let (buffers, strokes) = StrokeBuffers::attach(ctx, count, buffers, DRAW, [5, 6])?;
        Ok(Some(EdgeRecords { buffers, strokes, count }))
    }

    /// The frame's strokes (read back for the vector ink).
    pub fn strokes(&self) -> &StrokeBuffers {
        &self.strokes
    }

    /// The indirect draw the cull stage counts into.
    fn draw(&self) -> vk::Buffer {
        self.buffers.buffers[DRAW].raw
    }

    /// Destroys the buffers and the set. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        self.strokes.destroy(ctx);
        self.buffers.destroy(ctx);
    }
}

/// What a frame's contour pass does.
#[derive(Clone, Copy)]
pub enum Lines<'a> {
    /// Nothing (the screen-space line method).
    Off,
    /// Clear the coverage and draw the lines of these records (none: an empty coverage),
    /// chained into strokes; with `true`, their inks too (the materials' inks differ).
    Draw(Option<&'a EdgeRecords>, Strokes<'a>, bool),
}

/// The contour pass.
pub struct ContourPass {
    kernels: LineKernels,
    /// The per-pixel coverage by each line type, sized to the output.
    pub contours: Image,
    /// 1 where a line's centre crosses the pixel: the distance field's seeds.
    pub centres: Image,
    /// The lines' inks where they differ by material: rgb the sRGB-encoded ink times the
    /// coverage, a the coverage (written only by frames that ask for it).
    pub inks: Image,
}

impl ContourPass {
    /// Creates the pass reading `gbuffer`'s depth and the frame uniforms.
    pub fn new(ctx: &Context, gbuffer: &GBuffer, buffers: FrameBuffers) -> Result<Self> {
        ctx.require_format(
            CONTOURS_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE
                | vk::FormatFeatureFlags::COLOR_ATTACHMENT
                | vk::FormatFeatureFlags::COLOR_ATTACHMENT_BLEND
                | vk::FormatFeatureFlags::TRANSFER_SRC,
            "the contour coverage",
        )?;
        ctx.require_format(
            CENTRES_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE
                | vk::FormatFeatureFlags::COLOR_ATTACHMENT
                | vk::FormatFeatureFlags::COLOR_ATTACHMENT_BLEND,
            "the contour centre lines",
        )?;
        let images = create_images(ctx, gbuffer.view_depth.desc.extent)?;
        let cull = (spirv::CONTOUR_CULL_COMP, &[0][..]);
        let kernels =
            LineKernels::new(ctx, gbuffer, buffers, &RECORD_BINDINGS, 4, cull, create_pipeline);
        match kernels {
            Ok(kernels) => {
                let ContourImages { contours, centres, inks } = images;
                Ok(ContourPass { kernels, contours, centres, inks })
            }
            Err(e) => {
                images.destroy(ctx);
                Err(e)
            }
        }
    }

    /// Replaces the images with `images` (from [`create_images`], of the new G-buffer's size),
    /// destroys the old ones and reads `gbuffer` from now on. The GPU must be done with the
    /// old images.
    pub fn replace_images(
        &mut self,
        ctx: &Context,
        images: ContourImages,
        gbuffer: &GBuffer,
        buffers: FrameBuffers,
    ) {
        ctx.destroy_image(std::mem::replace(&mut self.contours, images.contours));
        ctx.destroy_image(std::mem::replace(&mut self.centres, images.centres));
        ctx.destroy_image(std::mem::replace(&mut self.inks, images.inks));
        self.kernels.write_set(ctx.device(), gbuffer, buffers);
    }

    /// Records the pass. [`Lines::Off`] only moves the images to `GENERAL` (no data: the
    /// screen-space method does not read them); [`Lines::Draw`] clears them and, with records,
    /// culls and draws them. The frame uniforms' update and the G-buffer's writes must be
    /// visible to shader reads (the renderer and the G-buffer pass do that); leaves the
    /// coverage in `GENERAL` for fragment reads and the centre lines for compute reads (the
    /// distance field's first flood).
    pub fn record(&self, device: &ash::Device, cmd: vk::CommandBuffer, lines: Lines<'_>) {
        let extent = self.contours.desc.extent;
        // The coverage is read by the composite, its classes' mask (and readbacks), the centres
        // by the distance field's first flood.
        let coverage_readers =
            Access::FRAGMENT_READ.and(Access::COMPUTE_READ).and(Access::TRANSFER_READ);
        let centre_readers = Access::COMPUTE_READ.and(Access::TRANSFER_READ);
        let barriers = |before: [Access; 2], after: [Access; 2], layouts: [vk::ImageLayout; 2]| {
            // The inks are read and written as the coverage is.
            let [from, to] = layouts;
            let info = |image: &Image, before: Access, after: Access| {
                sync::image_barrier_info(image.raw, image.range(), before, after, from, to)
            };
            sync::image_barriers(
                device,
                cmd,
                &[
                    info(&self.contours, before[0], after[0]),
                    info(&self.centres, before[1], after[1]),
                    info(&self.inks, before[0], after[0]),
                ],
            );
        };
        let (records, strokes, inked) = match lines {
            Lines::Off => {
                barriers(
                    [coverage_readers, centre_readers],
                    [coverage_readers, centre_readers],
                    [vk::ImageLayout::UNDEFINED, vk::ImageLayout::GENERAL],
                );
                return;
            }
            Lines::Draw(records, strokes, inked) => (records, strokes, inked),
        };
        let sets = records.map(|r| self.kernels.sets(r.buffers.set.set));
        if let (Some(records), Some(sets)) = (records, &sets) {
            self.cull(device, cmd, records, sets);
            strokes.record(device, cmd, &records.strokes, SEGMENT_READERS);
        }
        let write = Access::COLOR_ATTACHMENT_WRITE;
        barriers(
            [coverage_readers, centre_readers],
            [write, write],
            [vk::ImageLayout::UNDEFINED, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL],
        );
        let clear = vk::AttachmentLoadOp::CLEAR;
        let mut inks = attachment(&self.inks, clear);
        if !inked {
            // No view: the draw's writes to it are discarded.
            inks = inks.image_view(vk::ImageView::null());
        }
        let attachments =
            [attachment(&self.contours, clear), attachment(&self.centres, clear), inks];
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .color_attachments(&attachments);
        // SAFETY: a command buffer in the recording state; the handles are this pass's and the
        // records', which outlive the frame.
        unsafe {
            device.cmd_begin_rendering(cmd, &rendering);
            if let (Some(records), Some(sets)) = (records, sets) {
                let draw = self.kernels.pipeline;
                device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, draw);
                pipeline::set_viewport(device, cmd, extent);
                device.cmd_bind_descriptor_sets(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    self.kernels.layout,
                    0,
                    &sets,
                    &[],
                );
                device.cmd_draw_indirect(cmd, records.draw(), 0, 1, 0);
            }
            device.cmd_end_rendering(cmd);
        }
        barriers(
            [write, write],
            [coverage_readers, centre_readers],
            [vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::GENERAL],
        );
    }

    /// Records the cull stage: resets the indirect draw and appends this frame's lines.
    fn cull(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        records: &EdgeRecords,
        sets: &[vk::DescriptorSet; 2],
    ) {
        let groups = records.count.div_ceil(CONTOUR_GROUP_SIZE);
        let (x, y) = (groups.min(CONTOUR_GROUPS_PER_ROW), groups.div_ceil(CONTOUR_GROUPS_PER_ROW));
        // The previous frame's cull, draw and vertex reads are done before this frame's reset
        // and cull overwrite the draw and the lines.
        reset_draw(device, cmd, records.draw());
        // SAFETY: a command buffer in the recording state; the handles are this pass's and the
        // records', which outlive the frame (the renderer retires them, never destroys them
        // under a pending frame).
        unsafe {
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, self.kernels.cull[0]);
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::COMPUTE,
                self.kernels.layout,
                0,
                sets,
                &[],
            );
            let push = records.count;
            device.cmd_push_constants(
                cmd,
                self.kernels.layout,
                vk::ShaderStageFlags::COMPUTE,
                0,
                bytes_of(&push),
            );
            device.cmd_dispatch(cmd, x, y, 1);
            sync::memory_barrier(device, cmd, CULL, SEGMENT_READERS);
        }
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        self.kernels.destroy(ctx.device());
        ctx.destroy_image(self.contours);
        ctx.destroy_image(self.centres);
        ctx.destroy_image(self.inks);
    }
}

/// The pass's images: the coverage, the centre-line mask and the inks.
pub struct ContourImages {
    /// The coverage.
    pub contours: Image,
    /// The centre-line mask.
    pub centres: Image,
    /// The inks.
    pub inks: Image,
}

impl ContourImages {
    /// Destroys all three.
    pub fn destroy(self, ctx: &Context) {
        ctx.destroy_image(self.contours);
        ctx.destroy_image(self.centres);
        ctx.destroy_image(self.inks);
    }
}

/// Creates the coverage, centre-line and ink images for outputs of `extent`; on failure, none
/// is left behind.
pub fn create_images(ctx: &Context, extent: vk::Extent2D) -> Result<ContourImages> {
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
        | vk::ImageUsageFlags::STORAGE
        | vk::ImageUsageFlags::TRANSFER_SRC;
    let contours =
        ctx.create_image("contours", ImageDesc::new_2d(CONTOURS_FORMAT, extent).usage(usage))?;
    let centres =
        ctx.create_image("contour centres", ImageDesc::new_2d(CENTRES_FORMAT, extent).usage(usage));
    let centres = match centres {
        Ok(centres) => centres,
        Err(e) => {
            ctx.destroy_image(contours);
            return Err(e);
        }
    };
    match ctx.create_image("contour inks", ImageDesc::new_2d(CONTOURS_FORMAT, extent).usage(usage))
    {
        Ok(inks) => Ok(ContourImages { contours, centres, inks }),
        Err(e) => {
            ctx.destroy_image(contours);
            ctx.destroy_image(centres);
            Err(e)
        }
    }
}

fn create_pipeline(device: &ash::Device, layout: vk::PipelineLayout) -> Result<vk::Pipeline> {
    pipeline::graphics_pipeline(
        device,
        &pipeline::GraphicsDesc {
            vertex: spirv::CONTOUR_VERT,
            fragment: spirv::CONTOUR_FRAG,
            fragment_specialization: None,
            vertex_bindings: &[],
            vertex_attributes: &[],
            color_formats: &[CONTOURS_FORMAT, CENTRES_FORMAT, CONTOURS_FORMAT],
            depth: None,
            write_color: true,
            blend_max: true,
            blend_over: false,
            layout,
            dynamic_front_face: false,
            dynamic_cull_mode: false,
        },
    )
}
