//! The speck filter (SPEC §5: a visible stroke shorter than `lines.min_length` is not drawn,
//! for every line type and both line methods), after the lines are found and before anything
//! reads them (the distance field, the composite's classes, the composite).
//!
//! A painter draws strokes, not ticks. On a scan, a threshold that keeps the form's lines also
//! keeps mesh-scale fragments a few pixels long (the bunny's ear ticks). The filter works on
//! the 8 × 4 blocks of the model's projected bounds in two compute dispatches
//! (`glsl/specks.comp`): a bit mask per line type — silhouette, crease (convex crease with
//! object-space lines), concave crease, material boundary, suggestive contour, ridge, valley —
//! from the edge flags (screen-space lines) or the contour pass's coverage (object-space
//! lines) and the interior lines' coverage; then, per block and per type it carries, the
//! count of that type's pixels within `L − 1` pixels of the block, `L` the minimum length in
//! pixels on the output. Under `L` times the type's footprint (the pixels a pixel of its
//! length covers: 1 for the edge flags' chains, `w + 1` for a line `w` wide drawn as
//! anti-aliased coverage), the type is taken off the block's pixels (its flag cleared, its
//! coverage zeroed). A stroke at least `L` pixels long has about that many pixels within
//! `L − 1` of each of its pixels; a speck has fewer. Length, not ink, decides: an interior
//! line faded in with its strength counts as much as a strong one. The decision is per block,
//! so a speck within a few pixels of a longer stroke of its type stays (it reads as part of
//! it), and a cluster of specks closer than `L` counts together.
//!
//! What the filter takes off, the distance field does not see: it clears the flags, and for
//! the lines drawn as coverage the pixels' centre-line marks too (where a removed line crossed
//! a kept one of another type, that pixel's mark goes with it: one seed fewer).

use ash::vk;

use crate::error::Result;
use crate::passes::distance::mask_extent;
use crate::passes::edges::MASK_DISPATCH;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Image, ImageDesc};
use crate::vk::pipeline::ComputeKernel;
use crate::vk::shaders::shared::{
    LINE_MASK_HEIGHT, LINE_MASK_WIDTH, SPECKS_FROM_CONTOURS, SPECKS_FROM_FLAGS,
    SPECKS_FROM_INTERIOR, SPECKS_GROUP_SIZE, SPECKS_MASK, SPECKS_PRUNE, SPECKS_TYPES,
};
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};

/// The format of the masks.
pub const MASKS_FORMAT: vk::Format = vk::Format::R32_UINT;

/// The most pixels a minimum length may be on the output (the window's radius is one less):
/// beyond it a block's window grows past what a frame should pay for.
pub const MAX_LENGTH_PX: u32 = 96;

const BINDINGS: [descriptors::Binding; 6] = [
    (0, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (4, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (5, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
];

/// The push constants of both dispatches (`glsl/specks.comp`'s `Push`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
struct Push {
    first: [i32; 2],
    blocks: [i32; 2],
    radius: i32,
    length: u32,
    sources: u32,
    listed: u32,
    footprints: [f32; 8],
}

/// Where the lines the filter reads come from, and how wide they are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sources {
    /// The object-space method's contour coverage instead of the edge flags.
    pub object_lines: bool,
    /// The interior lines' coverage too.
    pub interior: bool,
    /// Each type's width on the output in pixels (silhouette, crease or convex crease,
    /// concave crease, material boundary, suggestive contour, ridge, valley): a line `w` wide
    /// drawn as coverage covers `w + 1` pixels a pixel of its length (its anti-aliased edge
    /// reaches half a pixel beyond it each side); the edge flags' chains one, whatever the
    /// ink's width.
    pub widths: [f32; 7],
}

/// The images the filter reads and writes (each the frame's, in `GENERAL`), and the edge pass's
/// tile list.
#[derive(Clone, Copy)]
pub struct Lines<'a> {
    /// The edge flags.
    pub edges: &'a Image,
    /// The edge pass's tiles ([`crate::passes::edges::EdgePass::tiles`]).
    pub tiles: vk::Buffer,
    /// The contour pass's coverage.
    pub contours: &'a Image,
    /// The interior lines' coverage.
    pub interior: &'a Image,
    /// The contour and interior passes' centre lines.
    pub centres: &'a Image,
}

/// The pass.
pub struct SpeckPass {
    kernel: ComputeKernel,
    /// The masks: type t of block (bx, by) at (t × blocks across + bx, by), then the types the
    /// block carries.
    masks: Image,
}

/// The masks for outputs of `extent`, in `GENERAL`.
pub fn create_masks(ctx: &Context, extent: vk::Extent2D) -> Result<Image> {
    let blocks = mask_extent(extent);
    let size = vk::Extent2D { width: blocks.width * (SPECKS_TYPES + 1), height: blocks.height };
    let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST;
    let masks =
        ctx.create_image("speck masks", ImageDesc::new_2d(MASKS_FORMAT, size).usage(usage))?;
    // In GENERAL from the start: each frame's first barrier keeps the layout.
    let transitioned = ctx.submit_once(|cmd| {
        sync::image_barrier(
            ctx.device(),
            cmd,
            masks.raw,
            masks.range(),
            Access::NONE,
            Access::COMPUTE_WRITE,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::GENERAL,
        );
    });
    match transitioned {
        Ok(()) => Ok(masks),
        Err(e) => {
            ctx.destroy_image(masks);
            Err(e)
        }
    }
}

impl SpeckPass {
    /// Creates the pass over `lines` for outputs of `extent`.
    pub fn new(ctx: &Context, extent: vk::Extent2D, lines: Lines<'_>) -> Result<Self> {
        ctx.require_format(MASKS_FORMAT, vk::FormatFeatureFlags::STORAGE_IMAGE, "the speck masks")?;
        let masks = create_masks(ctx, extent)?;
        let push = std::mem::size_of::<Push>() as u32;
        let constants = [SPECKS_MASK, SPECKS_PRUNE];
        match ComputeKernel::new(ctx.device(), &BINDINGS, 1, push, spirv::SPECKS_COMP, &constants) {
            Ok(kernel) => {
                let pass = SpeckPass { kernel, masks };
                pass.write_set(ctx.device(), lines);
                Ok(pass)
            }
            Err(e) => {
                ctx.destroy_image(masks);
                Err(e)
            }
        }
    }

    fn write_set(&self, device: &ash::Device, lines: Lines<'_>) {
        descriptors::write(
            device,
            self.kernel.sets[0],
            &[
                (0, Resource::StorageImage(lines.edges.view)),
                (1, Resource::StorageImage(lines.contours.view)),
                (2, Resource::StorageImage(lines.interior.view)),
                (3, Resource::StorageImage(self.masks.view)),
                (4, Resource::StorageImage(lines.centres.view)),
                (5, Resource::StorageBuffer(lines.tiles)),
            ],
        );
    }

    /// Replaces the masks with `masks` (from [`create_masks`], of the new size), destroys the
    /// old ones and works on `lines` from now on. The GPU must be done with the old ones.
    pub fn replace_images(&mut self, ctx: &Context, masks: Image, lines: Lines<'_>) {
        ctx.destroy_image(std::mem::replace(&mut self.masks, masks));
        self.write_set(ctx.device(), lines);
    }

    /// Records the filter of strokes under `length` pixels over `area` (the model's projected
    /// bounds, pixels) on the lines of `sources`; nothing for a length under 2 pixels. The
    /// lines' images are as their passes left them (`GENERAL`, ready for fragment or compute
    /// reads); they are left ready for fragment, compute and transfer reads.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        lines: Lines<'_>,
        sources: Sources,
        area: vk::Rect2D,
        length: u32,
    ) {
        let length = length.min(MAX_LENGTH_PX);
        let (w, h) = (LINE_MASK_WIDTH as i32, LINE_MASK_HEIGHT as i32);
        let first = [area.offset.x.max(0) / w, area.offset.y.max(0) / h];
        let end = [
            (area.offset.x + area.extent.width as i32 + w - 1) / w,
            (area.offset.y + area.extent.height as i32 + h - 1) / h,
        ];
        let blocks = [end[0] - first[0], end[1] - first[1]];
        if length < 2 || blocks[0] <= 0 || blocks[1] <= 0 {
            return;
        }
        let flags = if sources.object_lines { SPECKS_FROM_CONTOURS } else { SPECKS_FROM_FLAGS };
        let mut footprints = [0.0; 8];
        for (f, w) in footprints.iter_mut().zip(sources.widths) {
            *f = w + 1.0;
        }
        if !sources.object_lines {
            footprints[..4].fill(1.0);
        }
        let push = Push {
            first,
            blocks,
            radius: length as i32 - 1,
            length,
            sources: flags | if sources.interior { SPECKS_FROM_INTERIOR } else { 0 },
            listed: u32::from(!sources.object_lines),
            footprints,
        };
        let push = crate::gpu::types::bytes_of(&push);
        let general = vk::ImageLayout::GENERAL;
        let barrier = |image: &Image, src: Access, dst: Access| {
            sync::image_barrier_info(image.raw, image.range(), src, dst, general, general)
        };
        // All three, whatever the sources: the kernel may write each (synchronization
        // validation takes a storage image the shader writes as written by every dispatch).
        let line_images = |before: [Access; 4], after: [Access; 4]| {
            vec![
                barrier(lines.edges, before[0], after[0]),
                barrier(lines.contours, before[1], after[1]),
                barrier(lines.interior, before[2], after[2]),
                barrier(lines.centres, before[3], after[3]),
            ]
        };
        let read_write = Access::COMPUTE_READ.and(Access::COMPUTE_WRITE);
        let readers = Access::FRAGMENT_READ.and(Access::COMPUTE_READ).and(Access::TRANSFER_READ);
        // As the passes left them: the flags just written by the edge pass, the coverages
        // made visible to their readers.
        let found = [Access::COMPUTE_WRITE.and(readers), readers, readers, readers];
        // The masks are cleared first: a dispatch writes only the blocks it covers.
        let mut first_barriers = line_images(found, [read_write; 4]);
        first_barriers.push(barrier(&self.masks, Access::COMPUTE_READ, Access::TRANSFER_WRITE));
        sync::image_barriers(device, cmd, &first_barriers);
        crate::vk::memory::clear_to_zero(device, cmd, &self.masks);
        let cleared = [barrier(&self.masks, Access::TRANSFER_WRITE, Access::COMPUTE_WRITE)];
        sync::image_barriers(device, cmd, &cleared);
        let extent = vk::Extent2D { width: blocks[0] as u32, height: blocks[1] as u32 };
        let dispatch = |pipeline: usize| match sources.object_lines {
            true => {
                self.kernel.dispatch(device, cmd, (pipeline, 0), push, extent, SPECKS_GROUP_SIZE)
            }
            false => {
                // The tiles the model covers, as the edge pass listed them (its dispatch's
                // barrier made the list ready for indirect and compute reads).
                let listed = (lines.tiles, MASK_DISPATCH);
                self.kernel.dispatch_indirect_with(device, cmd, (pipeline, 0), push, listed);
            }
        };
        dispatch(0);
        let mut middle = line_images([read_write; 4], [read_write; 4]);
        middle.push(barrier(&self.masks, Access::COMPUTE_WRITE, Access::COMPUTE_READ));
        sync::image_barriers(device, cmd, &middle);
        dispatch(1);
        sync::image_barriers(device, cmd, &line_images([read_write; 4], [readers; 4]));
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        self.kernel.destroy(ctx.device());
        ctx.destroy_image(self.masks);
    }
}
