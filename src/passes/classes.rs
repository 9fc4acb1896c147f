//! The composite's classes of pixels (compute): which pixels have a line within reach.
//!
//! A CPU driver runs a shader's every branch for every pixel, so the composite would pay its
//! ink window and exact water-line window everywhere. A stencil test, though, is made before
//! the shader, and lavapipe skips the shader for a block of pixels that all fail it. So the
//! composite draws in classes, each its own pipeline
//! ([`crate::passes::composite::Class`]):
//!
//! - the pixels within the ink's and the water line's reach of a line: everything, as one
//!   pipeline without classes would;
//! - the model's other pixels (the G-buffer's [`STENCIL_GEOMETRY`] bit): the pigment, the wash
//!   from the seeds, the silk, no ink;
//! - the ground's other pixels: the silk alone.
//!
//! This pass finds the first class: the ink mask (one `R32_UINT` texel per 8 × 4 pixels, a bit
//! a pixel carrying any line type), then, per row of the mask, the runs of blocks that have an
//! inked pixel at most the reach away in x and in y, into a buffer that is also the indirect
//! draw of their quads (`glsl/classes.vert`). The composite draws the quads into the stencil's
//! [`STENCIL_NEAR`] bit, then each class where its bits say. A far pixel's window holds no line,
//! so its class computes what the full pipeline would, bit for bit (`tests/composite.rs`
//! compares the two).
//!
//! Its time is the composite's in the frame's timings: the pass exists for the composite.

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::Result;
use crate::passes::distance::mask_extent;
use crate::passes::edges::{EdgePass, MASK_DISPATCH};
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Buffer, Image, ImageDesc};
use crate::vk::pipeline::ComputeKernel;
use crate::vk::shaders::shared::{
    CLASSES_GROUP_SIZE, CLASSES_MASK, CLASSES_MASK_INTERIOR, CLASSES_MASK_OBJECT,
    CLASSES_ROWS_PER_GROUP, CLASSES_RUNS, STENCIL_GEOMETRY, STENCIL_NEAR,
};
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};

/// The mask's format.
pub const MASK_FORMAT: vk::Format = vk::Format::R32_UINT;

/// The bytes before the runs: a `VkDrawIndirectCommand`.
const HEADER_BYTES: u64 = 16;

const BINDINGS: [descriptors::Binding; 6] = [
    (0, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (4, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (5, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (2, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (3, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
];

/// The pass.
pub struct ClassesPass {
    /// Its set and its two pipelines (mask, runs).
    kernel: ComputeKernel,
    /// The images and the runs, sized to the output.
    images: ClassImages,
}

/// The ink mask and the runs buffer (the indirect draw, then the runs).
pub struct ClassImages {
    mask: Image,
    /// The indirect draw of the runs' quads, then the runs.
    pub runs: Buffer,
}

impl ClassImages {
    /// Destroys them. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        ctx.destroy_image(self.mask);
        ctx.destroy_buffer(self.runs);
    }
}

/// Creates the mask and the runs buffer for outputs of `extent` (the mask in `GENERAL`); on
/// failure, nothing is left behind.
pub fn create_images(ctx: &Context, extent: vk::Extent2D) -> Result<ClassImages> {
    let blocks = mask_extent(extent);
    let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST;
    let mask = ctx.create_image("ink mask", ImageDesc::new_2d(MASK_FORMAT, blocks).usage(usage))?;
    // A row has at most one run per two blocks (a run, then a gap).
    let runs = u64::from(blocks.height) * u64::from(blocks.width.div_ceil(2)) * 8;
    let usage = vk::BufferUsageFlags::STORAGE_BUFFER
        | vk::BufferUsageFlags::INDIRECT_BUFFER
        | vk::BufferUsageFlags::TRANSFER_DST;
    let runs =
        match ctx.create_buffer("near runs", HEADER_BYTES + runs, usage, MemoryLocation::GpuOnly) {
            Ok(buffer) => buffer,
            Err(e) => {
                ctx.destroy_image(mask);
                return Err(e);
            }
        };
    let images = ClassImages { mask, runs };
    let transitioned = ctx.submit_once(|cmd| {
        sync::image_barrier(
            ctx.device(),
            cmd,
            images.mask.raw,
            images.mask.range(),
            Access::NONE,
            Access::COMPUTE_WRITE,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::GENERAL,
        );
    });
    match transitioned {
        Ok(()) => Ok(images),
        Err(e) => {
            images.destroy(ctx);
            Err(e)
        }
    }
}

impl ClassesPass {
    /// Creates the pass reading the edge pass's flags and tiles and the lines' coverage: the
    /// interior lines' and the contour pass's (`lines`).
    pub fn new(ctx: &Context, edges: &EdgePass, lines: Coverage<'_>) -> Result<Self> {
        ctx.require_format(MASK_FORMAT, vk::FormatFeatureFlags::STORAGE_IMAGE, "the ink mask")?;
        let images = create_images(ctx, edges.edges().desc.extent)?;
        let constants = [CLASSES_MASK, CLASSES_RUNS, CLASSES_MASK_INTERIOR, CLASSES_MASK_OBJECT];
        match ComputeKernel::new(ctx.device(), &BINDINGS, 1, 4, spirv::CLASSES_COMP, &constants) {
            Ok(kernel) => {
                let pass = ClassesPass { kernel, images };
                pass.write_set(ctx.device(), edges, lines);
                Ok(pass)
            }
            Err(e) => {
                images.destroy(ctx);
                Err(e)
            }
        }
    }

    fn write_set(&self, device: &ash::Device, edges: &EdgePass, lines: Coverage<'_>) {
        descriptors::write(
            device,
            self.kernel.sets[0],
            &[
                (0, Resource::StorageImage(edges.edges().view)),
                (1, Resource::StorageImage(self.images.mask.view)),
                (2, Resource::StorageBuffer(self.images.runs.raw)),
                (3, Resource::StorageBuffer(edges.tiles())),
                (4, Resource::StorageImage(lines.interior.view)),
                (5, Resource::StorageImage(lines.contours.view)),
            ],
        );
    }

    /// The runs buffer: the indirect draw at offset 0, the runs after it.
    pub fn runs(&self) -> vk::Buffer {
        self.images.runs.raw
    }

    /// Replaces the images with `images` (from [`create_images`], of the new edge flags'
    /// size), destroys the old ones and reads `edges` and `lines` from now on. The GPU must be
    /// done with the old ones.
    pub fn replace_images(
        &mut self,
        ctx: &Context,
        images: ClassImages,
        edges: &EdgePass,
        lines: Coverage<'_>,
    ) {
        std::mem::replace(&mut self.images, images).destroy(ctx);
        self.write_set(ctx.device(), edges, lines);
    }

    /// Records the mask and the runs of blocks with a line at most `reach` pixels away (1 to
    /// `LINE_MASK_HEIGHT`): from the flags of `edges` in the tiles it listed (its pass ran this
    /// frame) and, with `source` [`MaskSource::FlagsAndInterior`], the interior lines'
    /// coverage; with [`MaskSource::Object`], from the object-space lines' coverage alone, every
    /// texel (the edge pass did not run). The coverage's pass drew this frame. Leaves the runs
    /// ready for the composite's indirect draw and vertex reads.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        edges: &EdgePass,
        reach: u32,
        source: MaskSource,
    ) {
        let ClassImages { mask, runs } = &self.images;
        let (tiles, edges) = (edges.tiles(), edges.edges());
        let extent = edges.desc.extent;
        let general = vk::ImageLayout::GENERAL;
        let barrier = |image: &Image, src: Access, dst: Access| {
            sync::image_barrier_info(image.raw, image.range(), src, dst, general, general)
        };
        let run_reads = Access::INDIRECT_READ.and(Access::VERTEX_READ);
        sync::image_barriers(
            device,
            cmd,
            &[
                barrier(edges, Access::COMPUTE_WRITE, Access::COMPUTE_READ),
                barrier(mask, Access::COMPUTE_READ, Access::TRANSFER_WRITE),
            ],
        );
        // Only the listed tiles' texels are written: the rest are 0.
        crate::vk::memory::clear_to_zero(device, cmd, mask);
        sync::image_barriers(
            device,
            cmd,
            &[barrier(mask, Access::TRANSFER_WRITE, Access::COMPUTE_WRITE)],
        );
        // The previous frame's draw has read the runs before the count starts again at 0.
        sync::memory_barrier(device, cmd, run_reads, Access::TRANSFER_WRITE);
        let draw = [6u32, 0, 0, 0];
        // SAFETY: a command buffer in the recording state; the buffer is ours, 16 bytes in.
        unsafe {
            device.cmd_update_buffer(cmd, runs.raw, 0, crate::gpu::types::slice_bytes(&draw));
        }
        // (The mask's dispatch binds the runs too.)
        sync::memory_barrier(
            device,
            cmd,
            Access::TRANSFER_WRITE,
            Access::COMPUTE_READ.and(Access::COMPUTE_WRITE),
        );
        let group = CLASSES_GROUP_SIZE;
        match source {
            MaskSource::Flags | MaskSource::FlagsAndInterior => {
                let listed = (tiles, MASK_DISPATCH);
                let mask_pipeline = if source == MaskSource::Flags { 0 } else { 2 };
                self.kernel.dispatch_indirect(device, cmd, (mask_pipeline, 0), listed);
            }
            MaskSource::Object => {
                let texels = mask_extent(extent);
                self.kernel.dispatch(device, cmd, (3, 0), &reach.to_ne_bytes(), texels, group);
            }
        }
        sync::image_barriers(
            device,
            cmd,
            &[barrier(mask, Access::COMPUTE_WRITE, Access::COMPUTE_READ)],
        );
        // One invocation per mask row, CLASSES_ROWS_PER_GROUP to a workgroup of group² (the
        // kernel dispatches group² invocations per group of the extent).
        let rows = mask_extent(extent).height;
        let groups = rows.div_ceil(CLASSES_ROWS_PER_GROUP);
        let dispatch = vk::Extent2D { width: groups * group, height: group };
        self.kernel.dispatch(device, cmd, (1, 0), &reach.to_ne_bytes(), dispatch, group);
        sync::memory_barrier(device, cmd, Access::COMPUTE_WRITE, run_reads);
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        self.kernel.destroy(ctx.device());
        self.images.destroy(ctx);
    }
}

/// The lines' coverage images the mask may read.
#[derive(Clone, Copy)]
pub struct Coverage<'a> {
    /// The interior lines' (`crate::passes::interior`).
    pub interior: &'a Image,
    /// The contour pass's (`crate::passes::contours`).
    pub contours: &'a Image,
}

/// Where a frame's ink mask comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaskSource {
    /// The edge pass's flags.
    Flags,
    /// The edge pass's flags and the interior lines' coverage.
    FlagsAndInterior,
    /// The object-space lines' coverage: the contour pass's and the interior lines'.
    Object,
}

/// The stencil bits of the pixels each class draws: `(compare_mask, reference)`.
pub fn stencil_of(class: crate::passes::composite::Class) -> (u32, u32) {
    use crate::passes::composite::Class;
    match class {
        Class::All | Class::Silk => (0, 0),
        Class::Near => (STENCIL_NEAR, STENCIL_NEAR),
        Class::Geometry => (STENCIL_NEAR | STENCIL_GEOMETRY, STENCIL_GEOMETRY),
        Class::Ground => (STENCIL_NEAR | STENCIL_GEOMETRY, 0),
    }
}
