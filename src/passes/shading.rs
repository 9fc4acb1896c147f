//! The stepped-shading pass (compute): SPEC §3's formula 15 with the step function, per
//! G-buffer pixel, into `shaded` (`R16G16B16A16_SFLOAT`: rgb = `L_o` linear, a = the step
//! level index, −1 for background). The step input, and whether the point-light slots are
//! summed, are specialization constants; all four variants are built up front, so switching
//! styles or lights rebuilds nothing.

use ash::vk;

use crate::context::Context;
use crate::descriptors::{self, Resource};
use crate::error::Result;
use crate::memory::{Image, ImageDesc};
use crate::passes::gbuffer::GBuffer;
use crate::pipeline::ComputeKernel;
use crate::shaders::shared::{
    SHADE_POINT_LIGHTS, SHADING_GROUP_SIZE, STEP_INPUT_LIT, STEP_INPUT_REFLECTANCE,
};
use crate::shaders::spirv;
use crate::style::StepInput;
use crate::sync::{self, Access};

/// The format of the shaded image.
pub const SHADED_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

const BINDINGS: [descriptors::Binding; 5] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (4, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
];

/// The stepped-shading pass.
pub struct ShadingPass {
    /// Its set, layout and pipelines, indexed by [`variant`].
    kernel: ComputeKernel,
    /// The shaded colour and step index, sized to the output.
    pub shaded: Image,
}

impl ShadingPass {
    /// Creates the pass reading `gbuffer` and the frame uniforms.
    pub fn new(ctx: &Context, gbuffer: &GBuffer, frame_uniforms: vk::Buffer) -> Result<Self> {
        ctx.require_format(
            SHADED_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE | vk::FormatFeatureFlags::TRANSFER_SRC,
            "the shaded image",
        )?;
        let shaded = create_image(ctx, gbuffer.normal.desc.extent)?;
        // In the order of `variant`.
        let constants = [
            STEP_INPUT_REFLECTANCE,
            STEP_INPUT_LIT,
            STEP_INPUT_REFLECTANCE | SHADE_POINT_LIGHTS,
            STEP_INPUT_LIT | SHADE_POINT_LIGHTS,
        ];
        match ComputeKernel::new(ctx.device(), &BINDINGS, 1, 0, spirv::SHADE_COMP, &constants) {
            Ok(kernel) => {
                let pass = ShadingPass { kernel, shaded };
                pass.write_set(ctx.device(), gbuffer, frame_uniforms);
                Ok(pass)
            }
            Err(e) => {
                ctx.destroy_image(shaded);
                Err(e)
            }
        }
    }

    fn write_set(&self, device: &ash::Device, gbuffer: &GBuffer, frame_uniforms: vk::Buffer) {
        descriptors::write(
            device,
            self.kernel.sets[0],
            &[
                (0, Resource::UniformBuffer(frame_uniforms)),
                (1, Resource::StorageImage(gbuffer.normal.view)),
                (2, Resource::StorageImage(gbuffer.surface.view)),
                (3, Resource::StorageImage(gbuffer.albedo.view)),
                (4, Resource::StorageImage(self.shaded.view)),
            ],
        );
    }

    /// Replaces the shaded image with `shaded` (from [`create_image`], of the new G-buffer's
    /// size), destroys the old one and reads `gbuffer` from now on. The GPU must be done with
    /// the old images.
    pub fn replace_image(
        &mut self,
        ctx: &Context,
        shaded: Image,
        gbuffer: &GBuffer,
        frame_uniforms: vk::Buffer,
    ) {
        ctx.destroy_image(std::mem::replace(&mut self.shaded, shaded));
        self.write_set(ctx.device(), gbuffer, frame_uniforms);
    }

    /// Records the pass. The G-buffer must be in `GENERAL`, written before a barrier to compute
    /// reads (the G-buffer pass records that barrier); leaves `shaded` in `GENERAL` ready for
    /// fragment and transfer reads. `points`: whether the frame has point lights.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        step_input: StepInput,
        points: bool,
    ) {
        let extent = self.shaded.desc.extent;
        sync::image_barrier(
            device,
            cmd,
            self.shaded.raw,
            self.shaded.range(),
            Access::FRAGMENT_READ.and(Access::TRANSFER_READ),
            Access::COMPUTE_WRITE,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::GENERAL,
        );
        let pipeline = (variant(step_input, points), 0);
        self.kernel.dispatch(device, cmd, pipeline, &[], extent, SHADING_GROUP_SIZE);
        sync::image_barrier(
            device,
            cmd,
            self.shaded.raw,
            self.shaded.range(),
            Access::COMPUTE_WRITE,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
            vk::ImageLayout::GENERAL,
        );
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        self.kernel.destroy(ctx.device());
        ctx.destroy_image(self.shaded);
    }
}

/// The index of the pipeline for a step input, with or without point lights.
fn variant(input: StepInput, points: bool) -> usize {
    let input = match input {
        StepInput::Reflectance => 0,
        StepInput::Lit => 1,
    };
    input + if points { 2 } else { 0 }
}

/// Creates a shaded image for outputs of `extent`.
pub fn create_image(ctx: &Context, extent: vk::Extent2D) -> Result<Image> {
    let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
    ctx.create_image("shaded", ImageDesc::new_2d(SHADED_FORMAT, extent).usage(usage))
}
