//! The interior-line pass (SPEC §5, "Interior lines"): the lines a painter draws inside the
//! form — suggestive contours, ridges and valleys — whatever `lines.method`, after the contour
//! pass. The ridges and valleys are found at upload ([`crate::gpu::interior`]) and written at
//! the start of the segments buffer; every frame a compute stage (`glsl/interior_cull.comp`)
//! finds the suggestive contours of every triangle against the eye and appends them, counting
//! them into an indirect draw, and the draw stage (`glsl/interior.vert`, `glsl/interior.frag`)
//! makes each segment a quad of its type's width, visible against the G-buffer's depth (as the
//! contour pass's lines are: `glsl/line_fragment.glsl`), faded in with its strength.
//!
//! It writes its own coverage image (`R8G8B8A8_UNORM`: suggestive contour, ridge, valley; `MAX`
//! blend), which the composite inks and the composite's classes count as lines, and adds the
//! centres of its suggestive contours and valleys to the contour pass's centre-line mask (the
//! distance field's seeds: the wash and the water line follow them; ridges carry ink only).
//! With the object-space method it draws over the contour pass's centres; with the screen-space
//! method it clears them first, and the distance field reads both the edge flags and them.
//!
//! Without interior lines (the `paper` preset) the pass only moves its image to `GENERAL`.

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::{Error, Result};
use crate::gpu::interior::{InteriorSet, SegmentRecord};
use crate::gpu::types::{bytes_of, slice_bytes};
use crate::passes::contours::{self, reset_draw, BufferSet, LineKernels, CULL, SEGMENT_READERS};
use crate::passes::gbuffer::GBuffer;
use crate::passes::strokes::{StrokeBuffers, Strokes};
use crate::passes::FrameBuffers;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Image, ImageDesc};
use crate::vk::pipeline;
use crate::vk::shaders::shared::{
    CONTOUR_GROUPS_PER_ROW, INTERIOR_GROUP_SIZE, INTERIOR_RADIAL, INTERIOR_SEGMENTS,
};
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};

/// The format of the interior lines' coverage.
pub const INTERIOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

const CULL_AND_DRAW: vk::ShaderStageFlags = vk::ShaderStageFlags::from_raw(
    vk::ShaderStageFlags::VERTEX.as_raw() | vk::ShaderStageFlags::COMPUTE.as_raw(),
);

/// Set 1, one per [`InteriorRecords`]: the vertices, the triangles, the frame's segments, the
/// draw, the upload's ridges and valleys, each vertex's view-dependent values, the candidate
/// triangles and their vertices, the stroke inputs and the strokes' params
/// ([`crate::passes::strokes`]).
const RECORD_BINDINGS: [descriptors::Binding; 11] = [
    (0, vk::DescriptorType::STORAGE_TEXEL_BUFFER, CULL_AND_DRAW),
    (1, vk::DescriptorType::STORAGE_TEXEL_BUFFER, CULL_AND_DRAW),
    (2, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (3, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (4, vk::DescriptorType::STORAGE_TEXEL_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (5, vk::DescriptorType::STORAGE_TEXEL_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (6, vk::DescriptorType::STORAGE_TEXEL_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (7, vk::DescriptorType::STORAGE_TEXEL_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (8, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (9, vk::DescriptorType::STORAGE_TEXEL_BUFFER, vk::ShaderStageFlags::VERTEX),
    // The frame's segments again, as texels, for the draw.
    (SEGMENT_TEXELS, vk::DescriptorType::STORAGE_TEXEL_BUFFER, vk::ShaderStageFlags::VERTEX),
];

/// The binding of the segments' texel view.
const SEGMENT_TEXELS: u32 = 10;

/// The index in [`InteriorRecords::buffers`] of the frame's segments.
const SEGMENTS: usize = 2;

/// The binding (and index in [`InteriorRecords::buffers`]) of the indirect draw.
const DRAW: usize = 3;

/// A scene's interior-line data on the GPU: the placed vertices and triangles, the ridges and
/// valleys, the segments buffer the frame fills (room for every ridge and valley and a
/// suggestive contour a triangle), the indirect draw and their set. Made when the scene or the
/// smoothing changes, never per frame.
pub struct InteriorRecords {
    /// By binding: the vertices, the triangles, the segments, the draw, the ridges and
    /// valleys, each vertex's view-dependent values, the candidate triangles and their
    /// vertices.
    buffers: BufferSet,
    /// The frame's strokes.
    strokes: StrokeBuffers,
    /// The candidates' vertices and the candidate triangles (InteriorSet::candidates).
    vertices: u32,
    triangles: u32,
    crests: u32,
    /// The shading smoothing the curvature was found on.
    pub smoothing: f32,
}

impl InteriorRecords {
    /// Uploads `set` (its curvature found on the shading field smoothed by `smoothing`) and
    /// makes the buffers to draw it; `None` without triangles.
    ///
    /// Errors: more segments than a `u32` counts, or out of memory.
    pub fn new(
        ctx: &Context,
        set: &InteriorSet,
        smoothing: f32,
    ) -> Result<Option<InteriorRecords>> {
        if set.is_empty() {
            return Ok(None);
        }
        let too_many = || {
            Error::invalid(
                "scene",
                format!("{} triangles for the interior lines", set.triangles.len()),
            )
        };
        u32::try_from(set.triangles.len()).map_err(|_| too_many())?;
        let crests = u32::try_from(set.crests.len()).map_err(|_| too_many())?;
        // Room for a suggestive contour a candidate triangle.
        let room = u32::try_from(set.candidates.len()).map_err(|_| too_many())?;
        crests.checked_add(room).ok_or_else(too_many)?;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let indirect =
            storage | vk::BufferUsageFlags::INDIRECT_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
        let segments = (set.crests.len() + room as usize) * std::mem::size_of::<SegmentRecord>();
        // A buffer may not be empty.
        let none = [SegmentRecord::default()];
        let crest_records = if set.crests.is_empty() { &none[..] } else { &set.crests[..] };
        let (uint4, float4) = (vk::Format::R32G32B32A32_UINT, vk::Format::R32G32B32A32_SFLOAT);
        let none = vk::BufferUsageFlags::empty();
        let buffers = BufferSet::new(ctx, &RECORD_BINDINGS, |buffers| {
            let vertices = slice_bytes(&set.vertices);
            buffers.push(ctx.upload_texels("interior vertices", vertices, none, float4)?);
            let triangles = slice_bytes(&set.triangles);
            buffers.push(ctx.upload_texels("interior triangles", triangles, none, uint4)?);
            buffers.push(ctx.create_texels(
                "interior segments",
                segments as u64,
                storage,
                uint4,
            )?);
            buffers.push(ctx.create_buffer(
                "interior draw",
                16,
                indirect,
                MemoryLocation::GpuOnly,
            )?);
            let crests = slice_bytes(crest_records);
            buffers.push(ctx.upload_texels("interior crests", crests, none, uint4)?);
            let view = set.vertices.len().max(1) as u64 * 16;
            buffers.push(ctx.create_texels("interior view", view, none, float4)?);
            let list = |l: &[u32]| if l.is_empty() { vec![0u32] } else { l.to_vec() };
            let candidates = list(&set.candidates);
            let uint = vk::Format::R32_UINT;
            let candidates = slice_bytes(&candidates);
            buffers.push(ctx.upload_texels("interior candidates", candidates, none, uint)?);
            let vertices = list(&set.candidate_vertices);
            let vertices = slice_bytes(&vertices);
            buffers.push(ctx.upload_texels("interior candidate vertices", vertices, none, uint)?);
            Ok(())
        })?;
        let segment_texels = buffers.buffers[SEGMENTS].texels;
        descriptors::write(
            ctx.device(),
            buffers.set.set,
            &[(SEGMENT_TEXELS, Resource::TexelBuffer(segment_texels))],
        );
        let vertices = u32::try_from(set.candidate_vertices.len()).map_err(|_| too_many())?;
        let triangles = room;
        let (buffers, strokes) = StrokeBuffers::attach(ctx, crests + room, buffers, DRAW, [8, 9])?;
        Ok(Some(InteriorRecords { buffers, strokes, vertices, triangles, crests, smoothing }))
    }

    /// The frame's strokes (read back for the vector ink).
    pub fn strokes(&self) -> &StrokeBuffers {
        &self.strokes
    }

    /// The indirect draw.
    fn draw(&self) -> vk::Buffer {
        self.buffers.buffers[DRAW].raw
    }

    /// Destroys the buffers and the set. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        self.strokes.destroy(ctx);
        self.buffers.destroy(ctx);
    }
}

/// What a frame's interior-line pass does.
#[derive(Clone, Copy)]
pub enum Lines<'a> {
    /// Nothing: the style draws no interior lines.
    Off,
    /// Clear the coverage and draw these records' lines (none: an empty coverage); `over` the
    /// contour pass's centre lines when it drew them (the object-space method), else clearing
    /// them first.
    Draw {
        /// The scene's records.
        records: Option<&'a InteriorRecords>,
        /// The contour pass drew its centre lines this frame.
        over: bool,
        /// Look for suggestive contours (the style draws them).
        suggestive: bool,
        /// How the segments are chained into strokes.
        strokes: Strokes<'a>,
    },
}

/// The interior-line pass.
pub struct InteriorPass {
    /// Set 0 and the pipelines: the cull's per-vertex and per-triangle kernels, the draw.
    kernels: LineKernels,
    /// The per-pixel coverage by each interior line type, sized to the output.
    pub coverage: Image,
    /// Where the last frame drew, which this one clears with its own area (None: the whole
    /// image; a new image's contents are undefined). Outside it the images are 0.
    drawn: std::cell::Cell<Option<vk::Rect2D>>,
}

impl InteriorPass {
    /// Creates the pass reading `gbuffer`'s depth and the frame uniforms.
    pub fn new(ctx: &Context, gbuffer: &GBuffer, buffers: FrameBuffers) -> Result<Self> {
        ctx.require_format(
            INTERIOR_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE
                | vk::FormatFeatureFlags::COLOR_ATTACHMENT
                | vk::FormatFeatureFlags::COLOR_ATTACHMENT_BLEND
                | vk::FormatFeatureFlags::TRANSFER_SRC,
            "the interior lines' coverage",
        )?;
        let coverage = create_image(ctx, gbuffer.view_depth.desc.extent)?;
        let cull = (spirv::INTERIOR_CULL_COMP, &[INTERIOR_RADIAL, INTERIOR_SEGMENTS][..]);
        let kernels =
            LineKernels::new(ctx, gbuffer, buffers, &RECORD_BINDINGS, 16, cull, create_pipeline);
        match kernels {
            Ok(kernels) => {
                Ok(InteriorPass { kernels, coverage, drawn: std::cell::Cell::new(None) })
            }
            Err(e) => {
                ctx.destroy_image(coverage);
                Err(e)
            }
        }
    }

    /// Replaces the coverage with `coverage` (from [`create_image`], of the new G-buffer's
    /// size), destroys the old one and reads `gbuffer` from now on. The GPU must be done with
    /// the old image.
    pub fn replace_image(
        &mut self,
        ctx: &Context,
        coverage: Image,
        gbuffer: &GBuffer,
        buffers: FrameBuffers,
    ) {
        ctx.destroy_image(std::mem::replace(&mut self.coverage, coverage));
        self.drawn.set(None);
        self.kernels.write_set(ctx.device(), gbuffer, buffers);
    }

    /// Records the pass. [`Lines::Off`] only moves the coverage to `GENERAL` (no data: nothing
    /// reads it); [`Lines::Draw`] clears it and, with records, finds and draws the lines,
    /// adding their centres to `centres` (the contour pass's centre-line mask, which the contour
    /// pass left in `GENERAL` for compute reads). `area`: the model's projected bounds (none:
    /// the whole output), which every line lies in: the pass clears and draws only there and
    /// where the last frame drew, and the rest stays 0. The frame uniforms' update and the
    /// G-buffer's writes must be visible to shader reads. Leaves the coverage in `GENERAL` for
    /// fragment and compute reads (the composite and its classes), and the centres for compute
    /// reads.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        lines: Lines<'_>,
        centres: &Image,
        area: Option<vk::Rect2D>,
    ) {
        let extent = self.coverage.desc.extent;
        let coverage_readers =
            Access::FRAGMENT_READ.and(Access::COMPUTE_READ).and(Access::TRANSFER_READ);
        let centre_readers = Access::COMPUTE_READ.and(Access::TRANSFER_READ);
        let info = |image: &Image, before: Access, after: Access, from, to| {
            sync::image_barrier_info(image.raw, image.range(), before, after, from, to)
        };
        let (records, over, suggestive, strokes) = match lines {
            Lines::Off => {
                self.drawn.set(None);
                let general = vk::ImageLayout::GENERAL;
                let undefined = vk::ImageLayout::UNDEFINED;
                let barrier =
                    info(&self.coverage, coverage_readers, coverage_readers, undefined, general);
                sync::image_barriers(device, cmd, &[barrier]);
                return;
            }
            Lines::Draw { records, over, suggestive, strokes } => {
                (records, over, suggestive, strokes)
            }
        };
        let sets = records.map(|r| self.kernels.sets(r.buffers.set.set));
        if let (Some(records), Some(sets)) = (records, &sets) {
            self.cull(device, cmd, records, sets, suggestive);
            strokes.record(device, cmd, &records.strokes, SEGMENT_READERS);
        }
        let write = Access::COLOR_ATTACHMENT_WRITE;
        let attachment = vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL;
        let general = vk::ImageLayout::GENERAL;
        // This frame's area (a few pixels wider: a line's anti-aliased edge at the bounds)
        // and the last frame's, cleared; the first frame, or after a resize or a frame
        // without the pass, the whole image (its contents were undefined).
        let whole = vk::Rect2D { offset: vk::Offset2D::default(), extent };
        let now = area.map_or(whole, |a| grow(a, 4, extent));
        let render_area = self.drawn.get().map_or(whole, |last| union(last, now));
        self.drawn.set(Some(now));
        let keep = render_area != whole;
        let (centres_from, centres_load) = match over {
            true => (general, vk::AttachmentLoadOp::LOAD),
            false if keep => (general, vk::AttachmentLoadOp::CLEAR),
            false => (vk::ImageLayout::UNDEFINED, vk::AttachmentLoadOp::CLEAR),
        };
        let coverage_from = if keep { general } else { vk::ImageLayout::UNDEFINED };
        let centres_write = if over { Access::COLOR_ATTACHMENT } else { write };
        sync::image_barriers(
            device,
            cmd,
            &[
                info(&self.coverage, coverage_readers, write, coverage_from, attachment),
                info(centres, centre_readers, centres_write, centres_from, attachment),
            ],
        );
        let attachments = [
            contours::attachment(&self.coverage, vk::AttachmentLoadOp::CLEAR),
            contours::attachment(centres, centres_load),
        ];
        let rendering = vk::RenderingInfo::default()
            .render_area(render_area)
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
                device.cmd_set_scissor(cmd, 0, &[render_area]);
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
        sync::image_barriers(
            device,
            cmd,
            &[
                info(&self.coverage, write, coverage_readers, attachment, general),
                info(centres, centres_write, centre_readers, attachment, general),
            ],
        );
    }

    /// Records the per-frame stage: resets the indirect draw and appends the frame's ridges,
    /// valleys and (with `suggestive`) suggestive contours.
    fn cull(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        records: &InteriorRecords,
        sets: &[vk::DescriptorSet; 2],
        suggestive: bool,
    ) {
        let grid = |invocations: u32| {
            let groups = invocations.div_ceil(INTERIOR_GROUP_SIZE);
            (groups.min(CONTOUR_GROUPS_PER_ROW), groups.div_ceil(CONTOUR_GROUPS_PER_ROW))
        };
        let segments = grid(records.crests.max(if suggestive { records.triangles } else { 0 }));
        let push = [records.triangles, records.crests, u32::from(suggestive), records.vertices];
        // The previous frame's cull, draw and vertex reads are done before this frame's reset
        // and cull overwrite the draw and the segments.
        reset_draw(device, cmd, records.draw());
        if segments.0 == 0 {
            sync::memory_barrier(device, cmd, CULL, SEGMENT_READERS);
            return;
        }
        // SAFETY: a command buffer in the recording state; the handles are this pass's and the
        // records', which outlive the frame (the renderer retires them, never destroys them
        // under a pending frame).
        unsafe {
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::COMPUTE,
                self.kernels.layout,
                0,
                sets,
                &[],
            );
            device.cmd_push_constants(
                cmd,
                self.kernels.layout,
                vk::ShaderStageFlags::COMPUTE,
                0,
                bytes_of(&push),
            );
            // Each vertex's view-dependent values once, then each triangle's crossings.
            if suggestive {
                let (x, y) = grid(records.vertices);
                device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, self.kernels.cull[0]);
                device.cmd_dispatch(cmd, x, y, 1);
                sync::memory_barrier(device, cmd, CULL, CULL);
            }
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, self.kernels.cull[1]);
            device.cmd_dispatch(cmd, segments.0, segments.1, 1);
            sync::memory_barrier(device, cmd, CULL, SEGMENT_READERS);
        }
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        self.kernels.destroy(ctx.device());
        ctx.destroy_image(self.coverage);
    }
}

/// `area` grown by `by` pixels each side, within `extent`.
fn grow(area: vk::Rect2D, by: i32, extent: vk::Extent2D) -> vk::Rect2D {
    let x0 = (area.offset.x - by).max(0);
    let y0 = (area.offset.y - by).max(0);
    let x1 = (area.offset.x + area.extent.width as i32 + by).min(extent.width as i32);
    let y1 = (area.offset.y + area.extent.height as i32 + by).min(extent.height as i32);
    rect(x0, y0, x1, y1)
}

/// The smallest rectangle holding `a` and `b`.
fn union(a: vk::Rect2D, b: vk::Rect2D) -> vk::Rect2D {
    let end =
        |r: vk::Rect2D| (r.offset.x + r.extent.width as i32, r.offset.y + r.extent.height as i32);
    let (ax1, ay1) = end(a);
    let (bx1, by1) = end(b);
    rect(a.offset.x.min(b.offset.x), a.offset.y.min(b.offset.y), ax1.max(bx1), ay1.max(by1))
}

fn rect(x0: i32, y0: i32, x1: i32, y1: i32) -> vk::Rect2D {
    vk::Rect2D {
        offset: vk::Offset2D { x: x0, y: y0 },
        extent: vk::Extent2D { width: (x1 - x0).max(0) as u32, height: (y1 - y0).max(0) as u32 },
    }
}

/// Creates the coverage image for outputs of `extent`.
pub fn create_image(ctx: &Context, extent: vk::Extent2D) -> Result<Image> {
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
        | vk::ImageUsageFlags::STORAGE
        | vk::ImageUsageFlags::TRANSFER_SRC;
    ctx.create_image("interior lines", ImageDesc::new_2d(INTERIOR_FORMAT, extent).usage(usage))
}

fn create_pipeline(device: &ash::Device, layout: vk::PipelineLayout) -> Result<vk::Pipeline> {
    pipeline::graphics_pipeline(
        device,
        &pipeline::GraphicsDesc {
            vertex: spirv::INTERIOR_VERT,
            fragment: spirv::INTERIOR_FRAG,
            fragment_specialization: None,
            vertex_bindings: &[],
            vertex_attributes: &[],
            color_formats: &[INTERIOR_FORMAT, contours::CENTRES_FORMAT],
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
