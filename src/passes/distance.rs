//! The distance field to the ink lines (compute, jump flooding): per pixel, the nearest pixel
//! that carries a line — by the edge flags, or with object-space lines by the contour pass's
//! centre-line mask — (`seeds`, `R32_UINT`, x | y << 16, `u32::MAX`: none within reach). The
//! composite turns it into the 分染 wash and the 留水线 water line. Runs only when the style
//! needs it; [`steps`] says how many floods a reach takes.

use ash::vk;

use crate::context::Context;
use crate::descriptors::{self, Resource};
use crate::error::Result;
use crate::memory::{Image, ImageDesc};
use crate::pipeline::ComputeKernel;
use crate::shaders::shared::{DISTANCE_GROUP_SIZE, SEED_CENTRES, SEED_FLAGS, SEED_NONE};
use crate::shaders::spirv;
use crate::sync::{self, Access};

/// The format of the seed images.
pub const SEEDS_FORMAT: vk::Format = vk::Format::R32_UINT;

/// A texel with no seed within reach.
pub const NO_SEED: u32 = u32::MAX;

const BINDINGS: [descriptors::Binding; 4] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
];

/// Where the first flood finds the lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Seeds {
    /// The edge pass's flags (screen-space lines).
    Flags,
    /// The contour pass's centre-line mask (object-space lines).
    Centres,
}

/// The kernel's pipelines, by specialization: the first flood from each source, then the rest.
const SPECIALIZATIONS: [u32; 3] = [SEED_FLAGS, SEED_CENTRES, SEED_NONE];
const FLOOD: usize = 2;

/// The flood steps that find every seed within `reach` pixels: K, K/2, …, 1 carry a seed up
/// to 2K − 1 pixels, so K is the power of two at or above (reach + 1) / 2; then 1 once more
/// (JFA+1). The first step seeds from the lines as it floods. Empty for no reach.
pub fn steps(reach: f32) -> Vec<i32> {
    if reach <= 0.0 {
        return Vec::new();
    }
    let mut k = (((reach + 1.0) * 0.5).ceil() as u32).max(1).next_power_of_two() as i32;
    let mut steps = Vec::new();
    while k >= 1 {
        steps.push(k);
        k /= 2;
    }
    steps.push(1);
    steps
}

/// The distance-field pass.
pub struct DistancePass {
    /// Its sets — the first flood, from the lines: lines → seeds, lines → scratch; then
    /// seeds → scratch, scratch → seeds (each also binds the centre-line mask) — and its
    /// pipelines ([`SPECIALIZATIONS`]).
    kernel: ComputeKernel,
    /// The result (and the even floods' target).
    pub seeds: Image,
    scratch: Image,
}

impl DistancePass {
    /// Creates the pass reading the edge flags `edges` or the centre-line mask `centres`, and
    /// the frame uniforms.
    pub fn new(
        ctx: &Context,
        edges: &Image,
        centres: &Image,
        frame_uniforms: vk::Buffer,
    ) -> Result<Self> {
        ctx.require_format(
            SEEDS_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE,
            "the distance field",
        )?;
        let images = create_images(ctx, edges.desc.extent)?;
        // The push constant is the flood's step; the specialization constant SEED.
        match ComputeKernel::new(ctx.device(), &BINDINGS, 4, 4, spirv::JFA_COMP, &SPECIALIZATIONS) {
            Ok(kernel) => {
                let DistanceImages { seeds, scratch } = images;
                let pass = DistancePass { kernel, seeds, scratch };
                pass.write_sets(ctx.device(), edges, centres, frame_uniforms);
                Ok(pass)
            }
            Err(e) => {
                images.destroy(ctx);
                Err(e)
            }
        }
    }

    /// Points the sets at the images.
    fn write_sets(
        &self,
        device: &ash::Device,
        edges: &Image,
        centres: &Image,
        frame_uniforms: vk::Buffer,
    ) {
        let pairs = [
            (edges.view, self.seeds.view),
            (edges.view, self.scratch.view),
            (self.seeds.view, self.scratch.view),
            (self.scratch.view, self.seeds.view),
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
        edges: &Image,
        centres: &Image,
        frame_uniforms: vk::Buffer,
    ) {
        ctx.destroy_image(std::mem::replace(&mut self.seeds, images.seeds));
        ctx.destroy_image(std::mem::replace(&mut self.scratch, images.scratch));
        self.write_sets(ctx.device(), edges, centres, frame_uniforms);
    }

    /// Records the floods of `steps` (see [`steps`]; nothing when empty), seeded from `from`.
    /// The edge flags (`edges`) must be written before a barrier to compute reads (the edge
    /// pass's barrier covers fragment reads; this one adds its own); the centre lines are
    /// ready for compute reads (the contour pass leaves them so). Leaves `seeds` ready for
    /// fragment reads.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        edges: &Image,
        from: Seeds,
        steps: &[i32],
    ) {
        if steps.is_empty() {
            return;
        }
        let extent = self.seeds.desc.extent;
        let flags_ready = (from == Seeds::Flags).then(|| {
            sync::image_barrier_info(
                edges.raw,
                edges.range(),
                Access::COMPUTE_WRITE,
                Access::COMPUTE_READ,
                vk::ImageLayout::GENERAL,
                vk::ImageLayout::GENERAL,
            )
        });
        let earlier_reads = sync::image_barrier_info(
            self.seeds.raw,
            self.seeds.range(),
            Access::FRAGMENT_READ.and(Access::TRANSFER_READ),
            Access::COMPUTE_WRITE,
            vk::ImageLayout::GENERAL,
            vk::ImageLayout::GENERAL,
        );
        let barriers: Vec<_> = flags_ready.into_iter().chain([earlier_reads]).collect();
        sync::image_barriers(device, cmd, &barriers);
        let dispatch = |pipeline: (usize, usize), step: i32| {
            let push = step.to_ne_bytes();
            self.kernel.dispatch(device, cmd, pipeline, &push, extent, DISTANCE_GROUP_SIZE);
        };
        let between = |written: &Image, next: &Image| {
            // The pass just written is read next; the one about to be written was read by the
            // pass before (or the previous frame's composite).
            let written = sync::image_barrier_info(
                written.raw,
                written.range(),
                Access::COMPUTE_WRITE,
                Access::COMPUTE_READ,
                vk::ImageLayout::GENERAL,
                vk::ImageLayout::GENERAL,
            );
            let next = sync::image_barrier_info(
                next.raw,
                next.range(),
                Access::COMPUTE_READ.and(Access::FRAGMENT_READ),
                Access::COMPUTE_WRITE,
                vk::ImageLayout::GENERAL,
                vk::ImageLayout::GENERAL,
            );
            sync::image_barriers(device, cmd, &[written, next]);
        };
        // Each flood after the first swaps the images: the first writes the one that makes the
        // last write `seeds`.
        let mut in_seeds = (steps.len() - 1) % 2 == 0;
        let first = match from {
            Seeds::Flags => 0,
            Seeds::Centres => 1,
        };
        dispatch((first, if in_seeds { 0 } else { 1 }), steps[0]);
        for &step in &steps[1..] {
            let (set, written, next) = if in_seeds {
                (2, &self.seeds, &self.scratch)
            } else {
                (3, &self.scratch, &self.seeds)
            };
            between(written, next);
            dispatch((FLOOD, set), step);
            in_seeds = !in_seeds;
        }
        debug_assert!(in_seeds, "the last flood wrote `seeds`");
        sync::image_barrier(
            device,
            cmd,
            self.seeds.raw,
            self.seeds.range(),
            Access::COMPUTE_WRITE,
            Access::FRAGMENT_READ.and(Access::TRANSFER_READ),
            vk::ImageLayout::GENERAL,
            vk::ImageLayout::GENERAL,
        );
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        self.kernel.destroy(ctx.device());
        ctx.destroy_image(self.seeds);
        ctx.destroy_image(self.scratch);
    }
}

/// The pass's two seed images: the result and the scratch image the floods alternate with.
pub struct DistanceImages {
    seeds: Image,
    scratch: Image,
}

impl DistanceImages {
    /// Destroys both images. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        ctx.destroy_image(self.seeds);
        ctx.destroy_image(self.scratch);
    }
}

/// Creates the seed images for outputs of `extent`, both in `GENERAL` (so the composite may
/// read `seeds` even on frames that skip the pass); on failure, none is left behind.
pub fn create_images(ctx: &Context, extent: vk::Extent2D) -> Result<DistanceImages> {
    let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
    let create =
        |name| ctx.create_image(name, ImageDesc::new_2d(SEEDS_FORMAT, extent).usage(usage));
    let seeds = create("distance seeds")?;
    let scratch = match create("distance scratch") {
        Ok(scratch) => scratch,
        Err(e) => {
            ctx.destroy_image(seeds);
            return Err(e);
        }
    };
    let images = DistanceImages { seeds, scratch };
    let transitioned = ctx.submit_once(|cmd| {
        let barriers = [&images.seeds, &images.scratch].map(|image| {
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
    fn steps_cover_the_reach_and_end_with_two_unit_steps() {
        assert!(steps(0.0).is_empty());
        assert_eq!(steps(1.0), vec![1, 1]);
        assert_eq!(steps(22.0), vec![16, 8, 4, 2, 1, 1]);
        assert_eq!(steps(31.0), vec![16, 8, 4, 2, 1, 1]);
        assert_eq!(steps(32.0), vec![32, 16, 8, 4, 2, 1, 1]);
        for reach in [0.5, 3.0, 5.0, 44.0, 64.0] {
            let s = steps(reach);
            assert!((2 * s[0] - 1) as f32 >= reach, "{reach}: {s:?}");
            assert_eq!(s.last(), Some(&1), "{reach}: {s:?}");
        }
    }
}
