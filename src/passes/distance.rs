//! The distance field to the lines the wash and the water line follow (compute): outlines,
//! material boundaries and valleys, by the edge flags or, with object-space lines, by the
//! contour pass's centre-line mask. Exact where the picture needs it, approximate where it is
//! soft (SPEC §2), from two results:
//!
//! - **The line mask** (`mask`, `R32_UINT`, one texel per 8 × 4 pixels, a bit a pixel): the
//!   composite finds the exact distance to the nearest line up to a few pixels away from at
//!   most 2 × 3 of its texels ([`crate::passes::composite::water_radius`]): the 留水线 water
//!   line, a pixel-wide gap beside the ink, needs no more.
//! - **The seeds** (`seeds`, `R32_UINT`, one texel per 4 × 4 pixels: the line pixel nearest the
//!   block's centre, packed x | y << 16 in full-size pixels, `u32::MAX`: none within reach), by
//!   jump flooding at quarter resolution: a sixteenth of the pixels a full-size flood visits.
//!   The 分染 wash, a soft falloff over tens of pixels, takes its distance from the seed of the
//!   pixel's block: at most 3√2 px more than the exact distance (the block's centre is
//!   within 1.5√2 px of the pixel), a fraction of a pixel on average (`tests/painting.rs`
//!   bounds both), which the falloff does not show.
//!
//! - **The form's widths** (`widths`, `R32_UINT`, one texel per 8 × 8 pixels in the image's
//!   first quarter, a float's bits, 0 on the ground or where no line is within reach), for a
//!   wash in proportion to the form ([`crate::style::Wash::share`]): the chord from each
//!   block's nearest line through its centre to the line beyond, sphere-traced over the seeds
//!   (into the scratch image the floods are done with), then averaged over 5 × 5 blocks.
//!
//! [`crate::check::reference::line_distances`] is the composite's distance from the two. Runs only
//! when the style needs it; [`steps`] says how many floods a reach takes.

use ash::vk;

use crate::error::Result;
use crate::gpu::types::bytes_of;
use crate::passes::edges::{EdgePass, MASK_DISPATCH};
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Image, ImageDesc};
use crate::vk::pipeline::ComputeKernel;
use crate::vk::shaders::shared::{
    DISTANCE_FLOOD, DISTANCE_GROUP_SIZE, DISTANCE_MASK, DISTANCE_SEED, DISTANCE_SOURCE_SHIFT,
    DISTANCE_WIDTH, DISTANCE_WIDTH_BLUR, LINE_MASK_HEIGHT, LINE_MASK_WIDTH, SEED_BLOCK, SEED_BOTH,
    SEED_CENTRES, SEED_FLAGS,
};
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};

/// The format of the seed images and of the line mask.
pub const SEEDS_FORMAT: vk::Format = vk::Format::R32_UINT;

/// A texel with no seed within reach.
pub const NO_SEED: u32 = u32::MAX;

const BINDINGS: [descriptors::Binding; 6] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (4, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (5, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
];

/// Where the line mask comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Seeds {
    /// The edge pass's flags (screen-space lines).
    Flags,
    /// The contour pass's centre-line mask (object-space lines).
    Centres,
    /// Both: the edge pass's flags and the centre lines the interior-line pass drew over the
    /// model (screen-space lines with interior lines).
    Both,
}

/// The kernel's pipelines, by specialization: the mask from each source, the seeds, a flood,
/// the form's widths and their blur.
const SPECIALIZATIONS: [u32; 7] = [
    DISTANCE_MASK | SEED_FLAGS << DISTANCE_SOURCE_SHIFT,
    DISTANCE_MASK | SEED_CENTRES << DISTANCE_SOURCE_SHIFT,
    DISTANCE_SEED,
    DISTANCE_FLOOD,
    DISTANCE_MASK | SEED_BOTH << DISTANCE_SOURCE_SHIFT,
    DISTANCE_WIDTH,
    DISTANCE_WIDTH_BLUR,
];
const SEED: usize = 2;
const FLOOD: usize = 3;
const WIDTH: usize = 5;
const WIDTH_BLUR: usize = 6;

/// The kernel's sets: flags → mask, mask → seeds, mask → scratch, seeds → scratch,
/// scratch → seeds, scratch → widths (each also binds the centre-line mask and the view
/// depth).
const MASK_SET: usize = 0;

/// The flood steps, in quarter-resolution texels, that find every seed within `reach` pixels:
/// K, K/2, …, 1 carry a seed up to 2K − 1 texels, so K is the power of two at or above
/// (reach / 4 + 2) / 2 (a texel more than the reach, for the block's size); then 1 once more
/// (JFA+1). Empty for no reach.
pub fn steps(reach: f32) -> Vec<i32> {
    if reach <= 0.0 {
        return Vec::new();
    }
    let texels = reach / SEED_BLOCK as f32 + 1.0;
    let mut k = (((texels + 1.0) * 0.5).ceil() as u32).max(1).next_power_of_two() as i32;
    let mut steps = Vec::new();
    while k >= 1 {
        steps.push(k);
        k /= 2;
    }
    steps.push(1);
    steps
}

/// The size of the line mask for outputs of `extent`.
pub fn mask_extent(extent: vk::Extent2D) -> vk::Extent2D {
    vk::Extent2D {
        width: extent.width.div_ceil(LINE_MASK_WIDTH),
        height: extent.height.div_ceil(LINE_MASK_HEIGHT),
    }
}

/// The size of the seed images for outputs of `extent`.
pub fn seeds_extent(extent: vk::Extent2D) -> vk::Extent2D {
    let block = SEED_BLOCK;
    vk::Extent2D { width: extent.width.div_ceil(block), height: extent.height.div_ceil(block) }
}

/// The push constants of `glsl/distance.comp`.
#[repr(C)]
#[derive(Clone, Copy)]
struct Push {
    step: i32,
    pad: i32,
    lo: [i32; 2],
    hi: [i32; 2],
}

/// How far beyond the model's area and the field's reach the field is made, pixels: the
/// widths' traces end a few pixels past a line (WIDTH_HIT).
const FIELD_MARGIN: i32 = 16;

/// The seeds' texels a frame's field is made in: the model's area (its pixels lie within it)
/// grown by the field's reach and [`FIELD_MARGIN`], at the seeds' resolution; the whole image
/// without an area. Its lines all lie on the model, and nothing reads a distance beyond the
/// reach (the wash is the model's; the ground's pixels near a line take the exact distance
/// from the mask), so a texel farther out only passes on what the flood finds anyway: the
/// frames are byte for byte the whole image's (bunny and built-in scene at 1080 p; with a
/// margin of 16 px and no reach 677 and 1,372 pixels differed, by up to 3 and 10 / 255). A
/// bunny at 1080 p covers 29 % of the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct FieldArea {
    lo: [i32; 2],
    hi: [i32; 2],
}

impl FieldArea {
    fn of(area: Option<vk::Rect2D>, quarter: vk::Extent2D, margin: i32) -> FieldArea {
        let (qw, qh) = (quarter.width as i32, quarter.height as i32);
        let Some(a) = area else {
            return FieldArea { lo: [0, 0], hi: [qw, qh] };
        };
        let block = SEED_BLOCK as i32;
        let x0 = (a.offset.x - margin).max(0) / block;
        let y0 = (a.offset.y - margin).max(0) / block;
        let x1 = (a.offset.x + a.extent.width as i32 + margin + block - 1) / block;
        let y1 = (a.offset.y + a.extent.height as i32 + margin + block - 1) / block;
        // Even, so that the eighth-resolution blocks of the widths lie whole inside it.
        let even_lo = |v: i32| v & !1;
        let lo = [even_lo(x0), even_lo(y0)];
        let hi = [x1.clamp(lo[0], qw), y1.clamp(lo[1], qh)];
        FieldArea { lo, hi }
    }

    /// Its size in seeds' texels.
    fn size(&self) -> vk::Extent2D {
        vk::Extent2D {
            width: (self.hi[0] - self.lo[0]) as u32,
            height: (self.hi[1] - self.lo[1]) as u32,
        }
    }

    /// Its size in the widths' blocks (two seeds' texels a side).
    fn eighth_size(&self) -> vk::Extent2D {
        let lo8 = [self.lo[0] / 2, self.lo[1] / 2];
        let hi8 = [(self.hi[0] + 1) / 2, (self.hi[1] + 1) / 2];
        vk::Extent2D { width: (hi8[0] - lo8[0]) as u32, height: (hi8[1] - lo8[1]) as u32 }
    }
}

/// The distance-field pass.
pub struct DistancePass {
    /// Its sets (see [`MASK_SET`]) and pipelines ([`SPECIALIZATIONS`]).
    kernel: ComputeKernel,
    /// The images.
    images: DistanceImages,
}

impl DistancePass {
    /// Creates the pass reading the edge pass's flags and tiles or the centre-line mask
    /// `centres`, the G-buffer's `view_depth` and the frame uniforms.
    pub fn new(
        ctx: &Context,
        edges: &EdgePass,
        (centres, view_depth): (&Image, &Image),
        frame_uniforms: vk::Buffer,
    ) -> Result<Self> {
        ctx.require_format(
            SEEDS_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE,
            "the distance field",
        )?;
        let images = create_images(ctx, edges.edges().desc.extent)?;
        let spirv = spirv::DISTANCE_COMP;
        let push = std::mem::size_of::<Push>() as u32;
        match ComputeKernel::new(ctx.device(), &BINDINGS, 6, push, spirv, &SPECIALIZATIONS) {
            Ok(kernel) => {
                let pass = DistancePass { kernel, images };
                pass.write_sets(ctx.device(), edges, (centres, view_depth), frame_uniforms);
                Ok(pass)
            }
            Err(e) => {
                images.destroy(ctx);
                Err(e)
            }
        }
    }

    /// The quarter-resolution seeds (the wash's distance).
    pub fn seeds(&self) -> &Image {
        &self.images.seeds
    }

    /// The line mask (the water line's exact distance).
    pub fn mask(&self) -> &Image {
        &self.images.mask
    }

    /// The form's widths at quarter resolution, on frames that measure them (see
    /// [`DistancePass::record`]).
    pub fn widths(&self) -> &Image {
        &self.images.widths
    }

    /// Points the sets at the images.
    fn write_sets(
        &self,
        device: &ash::Device,
        edges: &EdgePass,
        (centres, view_depth): (&Image, &Image),
        frame_uniforms: vk::Buffer,
    ) {
        let DistanceImages { mask, seeds, scratch, widths } = &self.images;
        let pairs = [
            (edges.edges().view, mask.view),
            (mask.view, seeds.view),
            (mask.view, scratch.view),
            (seeds.view, scratch.view),
            (scratch.view, seeds.view),
            (scratch.view, widths.view),
        ];
        for (set, (source, target)) in self.kernel.sets.iter().zip(pairs) {
            descriptors::write(
                device,
                *set,
                &[
                    (0, Resource::UniformBuffer(frame_uniforms)),
                    (1, Resource::StorageImage(source)),
                    (2, Resource::StorageImage(target)),
                    (3, Resource::StorageImage(centres.view)),
                    (4, Resource::StorageBuffer(edges.tiles())),
                    (5, Resource::StorageImage(view_depth.view)),
                ],
            );
        }
    }

    /// Replaces the images with `images` (from [`create_images`], of the new edge flags' size),
    /// destroys the old ones and reads `edges` and `centres` from now on. The GPU must be done
    /// with the old images.
    pub fn replace_images(
        &mut self,
        ctx: &Context,
        images: DistanceImages,
        edges: &EdgePass,
        inputs: (&Image, &Image),
        frame_uniforms: vk::Buffer,
    ) {
        std::mem::replace(&mut self.images, images).destroy(ctx);
        self.write_sets(ctx.device(), edges, inputs, frame_uniforms);
    }

    /// Records the mask, the seeds and the floods of `steps` (see [`steps`]; nothing when
    /// empty), from `from`: the flags of the tiles `edges` listed (its pass ran this frame:
    /// its barriers cover fragment reads of the flags, this pass adds its own) or the centre
    /// lines (ready for compute reads: the contour pass leaves them so). With `widths` (the
    /// field's reach in pixels) the form's widths too. The seeds and the widths are made only
    /// within `area` (the model's pixels lie within it; None: anywhere) grown by `reach` (the
    /// field's, pixels; see `FieldArea`). Leaves the mask, the seeds and the widths ready for
    /// fragment reads.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        edge_pass: &EdgePass,
        from: Seeds,
        (steps, widths): (&[i32], Option<f32>),
        (area, reach): (Option<vk::Rect2D>, f32),
    ) {
        if steps.is_empty() {
            return;
        }
        let DistanceImages { mask, seeds, scratch, widths: form } = &self.images;
        let edges = edge_pass.edges();
        let extent = edges.desc.extent;
        let image_barrier = |image: &Image, src: Access, dst: Access| {
            sync::image_barrier_info(
                image.raw,
                image.range(),
                src,
                dst,
                vk::ImageLayout::GENERAL,
                vk::ImageLayout::GENERAL,
            )
        };
        let earlier_reads =
            Access::FRAGMENT_READ.and(Access::TRANSFER_READ).and(Access::COMPUTE_READ);
        // From the flags, the listed tiles' texels are written, the others cleared first.
        let flags = from != Seeds::Centres;
        let mask_first = match flags {
            true => Access::TRANSFER_WRITE,
            false => Access::COMPUTE_WRITE,
        };
        let mut barriers = vec![image_barrier(mask, earlier_reads, mask_first)];
        if flags {
            barriers.push(image_barrier(edges, Access::COMPUTE_WRITE, Access::COMPUTE_READ));
        }
        sync::image_barriers(device, cmd, &barriers);
        if flags {
            crate::vk::memory::clear_to_zero(device, cmd, mask);
            sync::image_barriers(
                device,
                cmd,
                &[image_barrier(mask, Access::TRANSFER_WRITE, Access::COMPUTE_WRITE)],
            );
        }
        let mask_pipeline = match from {
            Seeds::Flags => 0,
            Seeds::Centres => 1,
            Seeds::Both => 4,
        };
        let group = DISTANCE_GROUP_SIZE;
        let quarter = seeds_extent(extent);
        let field = FieldArea::of(area, quarter, reach.ceil() as i32 + FIELD_MARGIN);
        let push = |step: i32| Push { step, pad: 0, lo: field.lo, hi: field.hi };
        match from {
            Seeds::Flags | Seeds::Both => {
                let listed = (edge_pass.tiles(), MASK_DISPATCH);
                self.kernel.dispatch_indirect(device, cmd, (mask_pipeline, MASK_SET), listed);
            }
            Seeds::Centres => {
                let set = (mask_pipeline, MASK_SET);
                let mask_push = push(0);
                self.kernel.dispatch(
                    device,
                    cmd,
                    set,
                    bytes_of(&mask_push),
                    mask_extent(extent),
                    group,
                );
            }
        }
        // The seeds go where the floods' alternation ends in `seeds`.
        let mut in_seeds = steps.len() % 2 == 0;
        let (set, first) = if in_seeds { (1, seeds) } else { (2, scratch) };
        sync::image_barriers(
            device,
            cmd,
            &[
                image_barrier(mask, Access::COMPUTE_WRITE, Access::COMPUTE_READ),
                image_barrier(first, earlier_reads, Access::COMPUTE_WRITE),
            ],
        );
        let seeds_push = push(0);
        self.kernel.dispatch(device, cmd, (SEED, set), bytes_of(&seeds_push), field.size(), group);
        for &step in steps {
            let (set, written, next) =
                if in_seeds { (3, seeds, scratch) } else { (4, scratch, seeds) };
            // The texels just written are read next; those about to be written were read by
            // the dispatch before (or the previous frame's composite).
            sync::image_barriers(
                device,
                cmd,
                &[
                    image_barrier(written, Access::COMPUTE_WRITE, Access::COMPUTE_READ),
                    image_barrier(next, earlier_reads, Access::COMPUTE_WRITE),
                ],
            );
            let flood = push(step);
            self.kernel.dispatch(device, cmd, (FLOOD, set), bytes_of(&flood), field.size(), group);
            in_seeds = !in_seeds;
        }
        debug_assert!(in_seeds, "the last flood wrote `seeds`");
        let done = Access::FRAGMENT_READ.and(Access::TRANSFER_READ);
        let Some(reach) = widths else {
            sync::image_barriers(
                device,
                cmd,
                &[
                    image_barrier(seeds, Access::COMPUTE_WRITE, done),
                    image_barrier(mask, Access::COMPUTE_READ, done),
                ],
            );
            return;
        };
        sync::image_barriers(
            device,
            cmd,
            &[
                image_barrier(seeds, Access::COMPUTE_WRITE, Access::COMPUTE_READ),
                image_barrier(scratch, earlier_reads, Access::COMPUTE_WRITE),
            ],
        );
        let reach = push((reach.ceil() as i32).max(1));
        let eighth = field.eighth_size();
        self.kernel.dispatch(device, cmd, (WIDTH, 3), bytes_of(&reach), eighth, group);
        sync::image_barriers(
            device,
            cmd,
            &[
                image_barrier(scratch, Access::COMPUTE_WRITE, Access::COMPUTE_READ),
                image_barrier(form, earlier_reads, Access::COMPUTE_WRITE),
            ],
        );
        self.kernel.dispatch(device, cmd, (WIDTH_BLUR, 5), bytes_of(&reach), eighth, group);
        sync::image_barriers(
            device,
            cmd,
            &[
                image_barrier(seeds, Access::COMPUTE_READ, done),
                image_barrier(form, Access::COMPUTE_WRITE, done),
                image_barrier(mask, Access::COMPUTE_READ, done),
            ],
        );
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        self.kernel.destroy(ctx.device());
        self.images.destroy(ctx);
    }
}

/// The pass's images: the line mask, the seeds, the scratch image the floods alternate with
/// and the form's widths.
pub struct DistanceImages {
    mask: Image,
    seeds: Image,
    scratch: Image,
    widths: Image,
}

impl DistanceImages {
    /// Destroys the images. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        ctx.destroy_image(self.mask);
        ctx.destroy_image(self.seeds);
        ctx.destroy_image(self.scratch);
        ctx.destroy_image(self.widths);
    }
}

/// Creates the images for outputs of `extent`, all in `GENERAL` (so the composite may read
/// them even on frames that skip the pass); on failure, none is left behind.
pub fn create_images(ctx: &Context, extent: vk::Extent2D) -> Result<DistanceImages> {
    let usage = vk::ImageUsageFlags::STORAGE
        | vk::ImageUsageFlags::TRANSFER_SRC
        | vk::ImageUsageFlags::TRANSFER_DST;
    let create =
        |name, extent| ctx.create_image(name, ImageDesc::new_2d(SEEDS_FORMAT, extent).usage(usage));
    let mask = create("distance line mask", mask_extent(extent))?;
    let seeds = match create("distance seeds", seeds_extent(extent)) {
        Ok(seeds) => seeds,
        Err(e) => {
            ctx.destroy_image(mask);
            return Err(e);
        }
    };
    let scratch = match create("distance scratch", seeds_extent(extent)) {
        Ok(scratch) => scratch,
        Err(e) => {
            ctx.destroy_image(mask);
            ctx.destroy_image(seeds);
            return Err(e);
        }
    };
    let widths = match create("distance form widths", seeds_extent(extent)) {
        Ok(widths) => widths,
        Err(e) => {
            ctx.destroy_image(mask);
            ctx.destroy_image(seeds);
            ctx.destroy_image(scratch);
            return Err(e);
        }
    };
    let images = DistanceImages { mask, seeds, scratch, widths };
    let transitioned = ctx.submit_once(|cmd| {
        let all = [&images.mask, &images.seeds, &images.scratch, &images.widths];
        let barriers = all.map(|image| {
            sync::image_barrier_info(
                image.raw,
                image.range(),
                Access::NONE,
                Access::FRAGMENT_READ,
                vk::ImageLayout::UNDEFINED,
                vk::ImageLayout::GENERAL,
            )
        });
        sync::image_barriers(ctx.device(), cmd, &barriers);
    });
    match transitioned {
        Ok(()) => Ok(images),
        Err(e) => {
            images.destroy(ctx);
            Err(e)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_field_area_is_the_model_area_grown_by_the_margin_within_the_seeds() {
        let quarter = vk::Extent2D { width: 480, height: 270 };
        let whole = FieldArea::of(None, quarter, 100);
        assert_eq!(whole, FieldArea { lo: [0, 0], hi: [480, 270] });
        let rect = |x, y, w, h| vk::Rect2D {
            offset: vk::Offset2D { x, y },
            extent: vk::Extent2D { width: w, height: h },
        };
        // 400..1200 x 200..1000 px, grown by 40 px: seeds 90..310 x 40..260 (lo even).
        let a = FieldArea::of(Some(rect(400, 200, 800, 800)), quarter, 40);
        assert_eq!(a, FieldArea { lo: [90, 40], hi: [310, 260] });
        assert_eq!(a.size(), vk::Extent2D { width: 220, height: 220 });
        assert_eq!(a.eighth_size(), vk::Extent2D { width: 110, height: 110 });
        // Clamped to the image; an odd first texel rounded down to an even one.
        let b = FieldArea::of(Some(rect(10, 6, 1900, 1074)), quarter, 0);
        assert_eq!(b, FieldArea { lo: [2, 0], hi: [478, 270] });
    }

    #[test]
    fn steps_cover_the_reach_in_quarter_texels_and_end_with_two_unit_steps() {
        assert!(steps(0.0).is_empty());
        assert_eq!(steps(1.0), vec![2, 1, 1]);
        // 90 px: 23.5 texels of 4 px.
        assert_eq!(steps(90.0), vec![16, 8, 4, 2, 1, 1]);
        for reach in [0.5, 3.0, 5.0, 44.0, 64.0, 128.0] {
            let s = steps(reach);
            let texels = reach / SEED_BLOCK as f32 + 1.0;
            assert!((2 * s[0] - 1) as f32 >= texels, "{reach}: {s:?}");
            assert_eq!(s.last(), Some(&1), "{reach}: {s:?}");
        }
        let quarter = seeds_extent(vk::Extent2D { width: 1921, height: 1080 });
        assert_eq!((quarter.width, quarter.height), (481, 270));
        let mask = mask_extent(vk::Extent2D { width: 1921, height: 1081 });
        assert_eq!((mask.width, mask.height), (241, 271));
    }
}
