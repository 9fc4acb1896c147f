//! The stepped-shading pass (compute): SPEC §3's formula 15 with the step function, per
//! G-buffer pixel, into `shaded` (`R16G16B16A16_SFLOAT`: rgb = `L_o` linear, a = the step
//! level index, −1 for background). The step input and the number of point-light slots summed
//! ([`POINT_SLOTS`]) are specialization constants; every variant is built up front, so
//! switching styles or lights rebuilds nothing. A frame without point lights pays nothing for
//! them, one with one point light for one.

use ash::vk;

use crate::context::Context;
use crate::descriptors::{self, Resource};
use crate::error::Result;
use crate::memory::{Image, ImageDesc};
use crate::passes::gbuffer::GBuffer;
use crate::pipeline::ComputeKernel;
use crate::shaders::shared::{
    MAX_POINT_LIGHTS, SHADE_POINT_SHIFT, SHADING_GROUP_SIZE, STEP_INPUT_LIT, STEP_INPUT_REFLECTANCE,
};
use crate::shaders::spirv;
use crate::style::StepInput;
use crate::sync::{self, Access};

/// The numbers of point-light slots a variant sums, increasing: a frame takes the first that
/// holds its point lights. No more, so that making a renderer stays quick (each pipeline is
/// compiled up front): 0 and 1 are the common cases, and 2 to 4 lights share the last.
pub const POINT_SLOTS: [u32; 3] = [0, 1, MAX_POINT_LIGHTS];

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
        let constants: Vec<u32> = POINT_SLOTS
            .iter()
            .flat_map(|slots| {
                [STEP_INPUT_REFLECTANCE, STEP_INPUT_LIT].map(|s| s | slots << SHADE_POINT_SHIFT)
            })
            .collect();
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
    /// fragment and transfer reads. `points`: how many point-light slots the frame uses (at
    /// most [`MAX_POINT_LIGHTS`]).
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        step_input: StepInput,
        points: usize,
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

/// The index of the pipeline for a step input and a number of point-light slots in use.
fn variant(input: StepInput, points: usize) -> usize {
    let input = match input {
        StepInput::Reflectance => 0,
        StepInput::Lit => 1,
    };
    let slots = POINT_SLOTS.iter().position(|&s| s as usize >= points);
    2 * slots.unwrap_or(POINT_SLOTS.len() - 1) + input
}

/// Creates a shaded image for outputs of `extent`.
pub fn create_image(ctx: &Context, extent: vk::Extent2D) -> Result<Image> {
    let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
    ctx.create_image("shaded", ImageDesc::new_2d(SHADED_FORMAT, extent).usage(usage))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_takes_the_fewest_slots_that_hold_its_point_lights() {
        let slots = |points| POINT_SLOTS[variant(StepInput::Lit, points) / 2];
        assert_eq!([0, 1, 2, 3, 4].map(slots), [0, 1, 4, 4, 4]);
        assert_eq!(variant(StepInput::Reflectance, 0), 0);
        assert_eq!(variant(StepInput::Lit, 1), 3);
    }
}
