//! The edge-detection pass (compute): SPEC §4's silhouette, crease and material-boundary tests
//! between each pixel and its 4-neighbours in the G-buffer, into `edges` (`R32_UINT`, the
//! `EDGE_*` bits of `glsl/shared.h`, and the pixel's material id). A pair's line goes on its
//! nearer pixel; the composite turns the bits into anti-aliased ink of that pixel's
//! material's width and colour (none for a line type the material has off, though the wash
//! still deepens towards it). [`crate::check::reference::edge_flags`] is its CPU reference.
//!
//! Only the model's pixels carry lines, and a CPU driver pays for every invocation it runs: the
//! pass lists the 8 × 8 tiles the model covers (one invocation a tile), clears the flags, and
//! computes the listed tiles only, by an indirect dispatch (a bunny at 1080 p covers 18 % of
//! the tiles).

use ash::vk;

use crate::error::Result;
use crate::passes::{gbuffer::GBuffer, FrameBuffers};
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Buffer, Image, ImageDesc};
use crate::vk::pipeline::ComputeKernel;
use crate::vk::shaders::shared::{
    EDGES_FLAGS, EDGES_FLAGS_PARALLEL, EDGES_TILES, EDGE_GROUP_SIZE, EDGE_TILES_HEADER,
};
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};
use gpu_allocator::MemoryLocation;

/// The format of the edge flags.
pub const EDGES_FORMAT: vk::Format = vk::Format::R32_UINT;

const BINDINGS: [descriptors::Binding; 5] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (4, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
];

/// The bytes before the tiles (`EDGE_TILES_HEADER` words): the flags' dispatch and the line
/// masks' ([`MASK_DISPATCH`]), each a `VkDispatchIndirectCommand` and a pad.
const HEADER_BYTES: u64 = EDGE_TILES_HEADER as u64 * 4;

/// Where in [`EdgePass::tiles`] the line masks' indirect dispatch is: one workgroup of 64
/// invocations per `EDGE_TILES_PER_MASK_GROUP` listed tiles (`glsl/edge_tiles.glsl`).
pub const MASK_DISPATCH: u64 = 16;

/// The edge-detection pass.
pub struct EdgePass {
    /// Its set, layout and pipelines (tiles, flags).
    kernel: ComputeKernel,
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
            vk::FormatFeatureFlags::STORAGE_IMAGE | vk::FormatFeatureFlags::TRANSFER_SRC,
            "the edge flags",
        )?;
        let images = create_images(ctx, gbuffer.lines.desc.extent)?;
        let constants = [EDGES_TILES, EDGES_FLAGS, EDGES_FLAGS_PARALLEL];
        match ComputeKernel::new(ctx.device(), &BINDINGS, 1, 8, spirv::EDGES_COMP, &constants) {
            Ok(kernel) => {
                let pass = EdgePass { kernel, images };
                pass.write_set(ctx.device(), gbuffer, buffers);
                Ok(pass)
            }
            Err(e) => {
                images.destroy(ctx);
                Err(e)
            }
        }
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
                (3, Resource::StorageImage(self.images.edges.view)),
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
    /// are looked at. The G-buffer must be in `GENERAL`, its writes made visible to compute
    /// reads (the G-buffer pass does that); leaves `edges` in `GENERAL` for fragment reads.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        needed: bool,
        parallel: bool,
        area: Option<vk::Rect2D>,
    ) {
        let EdgeImages { edges, tiles } = &self.images;
        let extent = edges.desc.extent;
        // Unneeded, the flags are still bound: the distance field's sets bind them (its first
        // flood then reads the centre lines) and so does the composite. Needed, they are
        // cleared first.
        let next = if needed {
            Access::TRANSFER_WRITE
        } else {
            Access::FRAGMENT_READ.and(Access::COMPUTE_READ)
        };
        sync::image_barrier(
            device,
            cmd,
            edges.raw,
            edges.range(),
            Access::FRAGMENT_READ.and(Access::TRANSFER_READ).and(Access::COMPUTE_READ),
            next,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::GENERAL,
        );
        if !needed {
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
        crate::vk::memory::clear_to_zero(device, cmd, edges);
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
        sync::memory_barrier(device, cmd, Access::COMPUTE_WRITE, list_reads);
        let flags = if parallel { 2 } else { 1 };
        self.kernel.dispatch_indirect(device, cmd, (flags, 0), (tiles.raw, 0));
        // The list is read again by the line masks' dispatches (the flags' binds it writable).
        sync::memory_barrier(device, cmd, Access::COMPUTE_WRITE, list_reads);
        sync::image_barrier(
            device,
            cmd,
            edges.raw,
            edges.range(),
            Access::COMPUTE_WRITE,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
            vk::ImageLayout::GENERAL,
        );
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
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
