//! The silk ground (compute): per pixel the weave's brightness, the ageing's depth and the
//! water line's wander, packed in one `R32_UINT` texel (`GROUND_*` of `glsl/shared.h`). They
//! depend only on the pixel, the output size and the style's silk, so the pass runs when one
//! of those changes, not every frame (SPEC §2 "What is fixed and what is free"): the composite
//! loads one texel where it computed a dozen value noises.

use std::cell::Cell;

use ash::vk;

use crate::error::Result;
use crate::gpu::types::FrameUniforms;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Image, ImageDesc};
use crate::vk::pipeline::ComputeKernel;
use crate::vk::shaders::{shared::GROUND_GROUP_SIZE, spirv};
use crate::vk::sync::{self, Access};

/// The format of the ground.
pub const GROUND_FORMAT: vk::Format = vk::Format::R32_UINT;

const BINDINGS: [descriptors::Binding; 2] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
];

/// What the ground is made from: the output size and the frame's silk parameters
/// (`FrameUniforms::silk` and `silk_weave`, as bits).
type Made = [u32; 8];

fn made_from(frame: &FrameUniforms) -> Made {
    let [w, h] = frame.extent.map(f32::to_bits);
    let [a, b, c, d] = frame.silk.map(f32::to_bits);
    let [e, f, _, _] = frame.silk_weave.map(f32::to_bits);
    [w, h, a, b, c, d, e, f]
}

/// The silk-ground pass.
pub struct GroundPass {
    kernel: ComputeKernel,
    /// The ground, sized to the output.
    pub ground: Image,
    /// What the ground in `ground` was recorded from (`None`: nothing yet).
    made: Cell<Option<Made>>,
}

impl GroundPass {
    /// Creates the pass for outputs of `extent`, reading the frame uniforms.
    pub fn new(ctx: &Context, extent: vk::Extent2D, frame_uniforms: vk::Buffer) -> Result<Self> {
        ctx.require_format(
            GROUND_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE,
            "the silk ground",
        )?;
        let ground = create_image(ctx, extent)?;
        match ComputeKernel::new(ctx.device(), &BINDINGS, 1, 0, spirv::GROUND_COMP, &[0]) {
            Ok(kernel) => {
                let pass = GroundPass { kernel, ground, made: Cell::new(None) };
                pass.write_set(ctx.device(), frame_uniforms);
                Ok(pass)
            }
            Err(e) => {
                ctx.destroy_image(ground);
                Err(e)
            }
        }
    }

    fn write_set(&self, device: &ash::Device, frame_uniforms: vk::Buffer) {
        descriptors::write(
            device,
            self.kernel.sets[0],
            &[
                (0, Resource::UniformBuffer(frame_uniforms)),
                (1, Resource::StorageImage(self.ground.view)),
            ],
        );
    }

    /// Replaces the ground with `ground` (from [`create_image`], of the new output size) and
    /// destroys the old one; the next [`GroundPass::record`] makes it. The GPU must be done
    /// with the old image.
    pub fn replace_image(&mut self, ctx: &Context, ground: Image, frame_uniforms: vk::Buffer) {
        ctx.destroy_image(std::mem::replace(&mut self.ground, ground));
        self.made.set(None);
        self.write_set(ctx.device(), frame_uniforms);
    }

    /// Records the pass if the ground `frame` (this frame's uniforms, updated before it) asks
    /// for is not the one last recorded; else nothing. Leaves the ground ready for fragment
    /// reads. Queue order carries a recorded ground to every later frame: a caller records
    /// and submits its frames in order (the renderer's contract).
    pub fn record(&self, device: &ash::Device, cmd: vk::CommandBuffer, frame: &FrameUniforms) {
        let made = made_from(frame);
        if self.made.get() == Some(made) {
            return;
        }
        let barrier = |src, dst, old| {
            sync::image_barrier(
                device,
                cmd,
                self.ground.raw,
                self.ground.range(),
                src,
                dst,
                old,
                vk::ImageLayout::GENERAL,
            )
        };
        // Earlier frames' composites read the old ground.
        barrier(Access::FRAGMENT_READ, Access::COMPUTE_WRITE, vk::ImageLayout::UNDEFINED);
        let extent = self.ground.desc.extent;
        self.kernel.dispatch(device, cmd, (0, 0), &[], extent, GROUND_GROUP_SIZE);
        barrier(Access::COMPUTE_WRITE, Access::FRAGMENT_READ, vk::ImageLayout::GENERAL);
        self.made.set(Some(made));
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        self.kernel.destroy(ctx.device());
        ctx.destroy_image(self.ground);
    }
}

/// Creates a ground image for outputs of `extent`.
pub fn create_image(ctx: &Context, extent: vk::Extent2D) -> Result<Image> {
    let usage = vk::ImageUsageFlags::STORAGE;
    ctx.create_image("silk ground", ImageDesc::new_2d(GROUND_FORMAT, extent).usage(usage))
}
