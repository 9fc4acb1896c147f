//! The edge-detection pass: SPEC §4's silhouette, crease and material-boundary tests between
//! each pixel and its 4-neighbours in the G-buffer, into `edges` (`R32_UINT`, the `EDGE_*`
//! bits of `glsl/shared.h`, and the pixel's material id). A pair's line goes on its nearer
//! pixel; the composite turns the bits into anti-aliased ink of that pixel's material's width
//! and colour (none for a line type the material has off, though the wash still deepens
//! towards it). [`crate::check::reference::edge_flags`] is its CPU reference.
//!
//! Only the model's pixels carry lines, and a CPU driver pays for every pixel it shades: the
//! flags are a full-screen fragment pass (`glsl/edges.frag`) stencil-tested against the
//! G-buffer's model and scissored to its area, into the cleared image (a fragment's colour is
//! stored through the rasteriser's tile, where a compute kernel stores one lane at a time: the
//! bunny's flags at 1080 p 12.5 → see docs/PERF.md). A compute kernel (`glsl/edges.comp`, one
//! invocation per 8 × 8 tile) lists the tiles the model covers, for the passes after it that
//! work tile by tile (the speck filter, the distance field, the composite's classes).

use ash::vk;

use crate::error::Result;
use crate::passes::{gbuffer::GBuffer, FrameBuffers};
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Buffer, Image, ImageDesc};
use crate::vk::pipeline::{self, ComputeKernel};
use crate::vk::shaders::shared::{EDGE_GROUP_SIZE, EDGE_TILES_HEADER, STENCIL_GEOMETRY};
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};
use gpu_allocator::MemoryLocation;

/// The format of the edge flags.
pub const EDGES_FORMAT: vk::Format = vk::Format::R32_UINT;

/// The frame uniforms and the G-buffer's lines and depth (read by the flags and the tile list),
/// the tile list.
const BINDINGS: [descriptors::Binding; 4] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, FRAGMENT_AND_COMPUTE),
    (1, vk::DescriptorType::STORAGE_IMAGE, FRAGMENT_AND_COMPUTE),
    (2, vk::DescriptorType::STORAGE_IMAGE, FRAGMENT_AND_COMPUTE),
    (4, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
];

const FRAGMENT_AND_COMPUTE: vk::ShaderStageFlags = vk::ShaderStageFlags::from_raw(
    vk::ShaderStageFlags::FRAGMENT.as_raw() | vk::ShaderStageFlags::COMPUTE.as_raw(),
);

/// The bytes before the tiles (`EDGE_TILES_HEADER` words): the flags' dispatch and the line
/// masks' ([`MASK_DISPATCH`]), each a `VkDispatchIndirectCommand` and a pad.
const HEADER_BYTES: u64 = EDGE_TILES_HEADER as u64 * 4;

/// Where in [`EdgePass::tiles`] the line masks' indirect dispatch is: one workgroup of 64
/// invocations per `EDGE_TILES_PER_MASK_GROUP` listed tiles (`glsl/edge_tiles.glsl`).
pub const MASK_DISPATCH: u64 = 16;

/// The edge-detection pass.
pub struct EdgePass {
    /// Its set, layout and the tile list's pipeline.
    kernel: ComputeKernel,
    /// The flags' pipelines: for a perspective camera, for an orthographic one.
    flags: [vk::Pipeline; 2],
    /// The per-pixel line flags and the tiles, sized to the output.
    images: EdgeImages,
}

/// The flags and the tile list (the flags' indirect dispatch, then the tiles).
pub struct EdgeImages {
    /// The per-pixel line flags.
    pub edges: Image,
    tiles: Buffer,
}

impl EdgeImages {
    /// Destroys them. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        ctx.destroy_image(self.edges);
        ctx.destroy_buffer(self.tiles);
    }
}

impl EdgePass {
    /// Creates the pass reading `gbuffer` and `buffers`.
    pub fn new(ctx: &Context, gbuffer: &GBuffer, buffers: FrameBuffers) -> Result<Self> {
        ctx.require_format(
            EDGES_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE
                | vk::FormatFeatureFlags::COLOR_ATTACHMENT
                | vk::FormatFeatureFlags::TRANSFER_SRC,
            "the edge flags",
        )?;
        let images = create_images(ctx, gbuffer.lines.desc.extent)?;
        let device = ctx.device();
        let kernel = match ComputeKernel::new(device, &BINDINGS, 1, 8, spirv::EDGES_COMP, &[0]) {
            Ok(kernel) => kernel,
            Err(e) => {
                images.destroy(ctx);
                return Err(e);
            }
        };
        let mut pass = EdgePass { kernel, flags: [vk::Pipeline::null(); 2], images };
        let depth_format = gbuffer.depth.desc.format;
        for (slot, parallel) in [false, true].into_iter().enumerate() {
            match create_flags_pipeline(device, pass.kernel.layout(), parallel, depth_format) {
                Ok(pipeline) => pass.flags[slot] = pipeline,
                Err(e) => {
                    pass.destroy(ctx);
                    return Err(e);
                }
            }
        }
        pass.write_set(device, gbuffer, buffers);
        Ok(pass)
    }

    /// The per-pixel line flags.
    pub fn edges(&self) -> &Image {
        &self.images.edges
    }

    /// The tiles the model covers, as the frame's edge pass listed them (`glsl/shared.h`'s
    /// `EDGE_TILES_HEADER`), ready for indirect dispatches and compute reads after it; the
    /// next frame's pass waits for those before it lists again.
    pub fn tiles(&self) -> vk::Buffer {
        self.images.tiles.raw
    }

    fn write_set(&self, device: &ash::Device, gbuffer: &GBuffer, buffers: FrameBuffers) {
        descriptors::write(
            device,
            self.kernel.sets[0],
            &[
                (0, Resource::UniformBuffer(buffers.frame_uniforms)),
                (1, Resource::StorageImage(gbuffer.lines.view)),
                (2, Resource::StorageImage(gbuffer.view_depth.view)),
                (4, Resource::StorageBuffer(self.images.tiles.raw)),
            ],
        );
    }

    /// Replaces the flags and the tiles with `images` (from [`create_images`], of the new
    /// G-buffer's size), destroys the old ones and reads `gbuffer` from now on. The GPU must be
    /// done with the old ones.
    pub fn replace_images(
        &mut self,
        ctx: &Context,
        images: EdgeImages,
        gbuffer: &GBuffer,
        buffers: FrameBuffers,
    ) {
        std::mem::replace(&mut self.images, images).destroy(ctx);
        self.write_set(ctx.device(), gbuffer, buffers);
    }

    /// Records the pass (`parallel`: for an orthographic camera), or with `needed` false only
    /// moves `edges` to `GENERAL` (no data: with object-space lines nothing reads the flags).
    /// Only the tiles that meet `area` (the model's pixels lie within it; `None`: anywhere)
    /// are listed, and only the pixels `stencil` (the G-buffer's depth-stencil view, in
    /// `DEPTH_STENCIL_READ_ONLY_OPTIMAL`) marks as the model's within it are shaded. The
    /// G-buffer must be in `GENERAL`, its writes made visible to compute and fragment reads
    /// (the G-buffer pass does that); leaves `edges` in `GENERAL` for fragment and compute
    /// access (the speck filter takes short strokes off it in place).
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        (needed, parallel): (bool, bool),
        area: Option<vk::Rect2D>,
        stencil: vk::ImageView,
    ) {
        let EdgeImages { edges, tiles } = &self.images;
        let extent = edges.desc.extent;
        let readers = Access::FRAGMENT_READ.and(Access::TRANSFER_READ).and(Access::COMPUTE_READ);
        if !needed {
            // Unneeded, the flags are still bound: the distance field's sets bind them (its
            // first flood then reads the centre lines) and so does the composite.
            sync::image_barrier(
                device,
                cmd,
                edges.raw,
                edges.range(),
                readers,
                Access::FRAGMENT_READ.and(Access::COMPUTE_READ),
                vk::ImageLayout::UNDEFINED,
                vk::ImageLayout::GENERAL,
            );
            return;
        }
        // The list starts again at 0 tiles once the previous frame's dispatch has read it.
        let list_reads = Access::INDIRECT_READ.and(Access::COMPUTE_READ);
        sync::memory_barrier(device, cmd, list_reads, Access::TRANSFER_WRITE);
        let command = [0u32, 1, 1, 0, 0, 1, 1, 0];
        // SAFETY: a command buffer in the recording state; the buffer is ours.
        unsafe {
            device.cmd_update_buffer(cmd, tiles.raw, 0, crate::gpu::types::slice_bytes(&command));
        }
        let all = Access::COMPUTE_READ.and(Access::COMPUTE_WRITE);
        sync::memory_barrier(device, cmd, Access::TRANSFER_WRITE, all);
        // The tiles that meet the area: from its first, as many as it spans.
        let whole = vk::Rect2D { offset: vk::Offset2D::default(), extent };
        let area = area.unwrap_or(whole);
        let first =
            [area.offset.x as u32 / EDGE_GROUP_SIZE, area.offset.y as u32 / EDGE_GROUP_SIZE];
        let end = |start: i32, size: u32| (start as u32 + size).div_ceil(EDGE_GROUP_SIZE);
        let tiles_across = vk::Extent2D {
            width: end(area.offset.x, area.extent.width) - first[0],
            height: end(area.offset.y, area.extent.height) - first[1],
        };
        let push = crate::gpu::types::slice_bytes(&first);
        self.kernel.dispatch(device, cmd, (0, 0), push, tiles_across, EDGE_GROUP_SIZE);
        // The list is read by the line masks' dispatches and the classes.
        sync::memory_barrier(device, cmd, Access::COMPUTE_WRITE, list_reads);
        // The flags, cleared to 0 everywhere, drawn on the model's pixels in the area.
        let writers = Access::COMPUTE_WRITE.and(readers);
        sync::image_barrier(
            device,
            cmd,
            edges.raw,
            edges.range(),
            writers,
            Access::COLOR_ATTACHMENT_WRITE,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        );
        let pipeline = self.flags[usize::from(parallel)];
        let zero = vk::ClearColorValue { uint32: [0; 4] };
        pipeline::draw_fullscreen(
            device,
            cmd,
            (edges.view, extent, pipeline::Contents::Clear(zero), Some(area)),
            Some((stencil, vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL)),
            pipeline,
            (self.kernel.layout(), self.kernel.sets[0]),
        );
        sync::image_barrier(
            device,
            cmd,
            edges.raw,
            edges.range(),
            Access::COLOR_ATTACHMENT_WRITE,
            Access::FRAGMENT_READ.and(Access::COMPUTE_READ).and(Access::COMPUTE_WRITE),
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::GENERAL,
        );
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        // SAFETY: made by this pass; null handles are ignored.
        unsafe {
            for pipeline in self.flags {
                ctx.device().destroy_pipeline(pipeline, None);
            }
        }
        self.kernel.destroy(ctx.device());
        self.images.destroy(ctx);
    }
}

/// The grid of tiles over outputs of `extent`.
fn tile_grid(extent: vk::Extent2D) -> vk::Extent2D {
    vk::Extent2D {
        width: extent.width.div_ceil(EDGE_GROUP_SIZE),
        height: extent.height.div_ceil(EDGE_GROUP_SIZE),
    }
}

/// Creates the flags image and the tile list for outputs of `extent`; on failure, nothing is
/// left behind.
pub fn create_images(ctx: &Context, extent: vk::Extent2D) -> Result<EdgeImages> {
    let usage = vk::ImageUsageFlags::STORAGE
        | vk::ImageUsageFlags::COLOR_ATTACHMENT
        | vk::ImageUsageFlags::TRANSFER_SRC
        | vk::ImageUsageFlags::TRANSFER_DST;
    let edges = ctx.create_image("edges", ImageDesc::new_2d(EDGES_FORMAT, extent).usage(usage))?;
    let grid = tile_grid(extent);
    let bytes = HEADER_BYTES + 4 * u64::from(grid.width) * u64::from(grid.height);
    let usage = vk::BufferUsageFlags::STORAGE_BUFFER
        | vk::BufferUsageFlags::INDIRECT_BUFFER
        | vk::BufferUsageFlags::TRANSFER_DST;
    let tiles = match ctx.create_buffer("edge tiles", bytes, usage, MemoryLocation::GpuOnly) {
        Ok(tiles) => tiles,
        Err(e) => {
            ctx.destroy_image(edges);
            return Err(e);
        }
    };
    let images = EdgeImages { edges, tiles };
    // No tiles until the pass first runs: a dispatch over the list is then empty.
    let zeroed = ctx.submit_once(|cmd| {
        // SAFETY: a command buffer in the recording state; the buffer is ours.
        unsafe { ctx.device().cmd_fill_buffer(cmd, images.tiles.raw, 0, vk::WHOLE_SIZE, 0) };
        let reads = Access::INDIRECT_READ.and(Access::COMPUTE_READ);
        sync::memory_barrier(ctx.device(), cmd, Access::TRANSFER_WRITE, reads);
    });
    match zeroed {
        Ok(()) => Ok(images),
        Err(e) => {
            images.destroy(ctx);
            Err(e)
        }
    }
}

/// The flags' pipeline: a full-screen triangle into the flags, stencil-tested against the
/// model (`parallel`: for an orthographic camera).
fn create_flags_pipeline(
    device: &ash::Device,
    layout: vk::PipelineLayout,
    parallel: bool,
    depth_format: vk::Format,
) -> Result<vk::Pipeline> {
    let entries = [vk::SpecializationMapEntry { constant_id: 0, offset: 0, size: 4 }];
    let data = u32::from(parallel).to_ne_bytes();
    let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(&data);
    pipeline::graphics_pipeline(
        device,
        &pipeline::GraphicsDesc {
            vertex: spirv::FULLSCREEN_VERT,
            fragment: spirv::EDGES_FRAG,
            fragment_specialization: Some(&specialization),
            vertex_bindings: &[],
            vertex_attributes: &[],
            color_formats: &[EDGES_FORMAT],
            depth: Some(pipeline::DepthStencil {
                format: depth_format,
                depth_test: pipeline::DepthTest::Off,
                depth_only: false,
                stencil: Some(pipeline::StencilTest {
                    compare_mask: STENCIL_GEOMETRY,
                    write_mask: 0,
                    reference: STENCIL_GEOMETRY,
                }),
            }),
            write_color: true,
            blend_max: false,
            blend_over: false,
            layout,
            dynamic_front_face: false,
            dynamic_cull_mode: false,
        },
    )
}
