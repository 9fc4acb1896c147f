//! The stepped-shading pass (compute): SPEC §3's formula 15 with the step function, per
//! G-buffer pixel, into `shaded` (`R16G16B16A16_SFLOAT`: rgb = `L_o` linear, a = the step
//! level index, −1 for background). The step input is a specialization constant; both
//! variants are built up front, so switching styles rebuilds nothing.

use ash::vk;

use crate::context::Context;
use crate::descriptors::{self, Resource};
use crate::error::Result;
use crate::memory::{Image, ImageDesc};
use crate::passes::gbuffer::GBuffer;
use crate::pipeline;
use crate::shaders::shared::{SHADING_GROUP_SIZE, STEP_INPUT_LIT, STEP_INPUT_REFLECTANCE};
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
    set: Option<descriptors::OwnedSet>,
    layout: vk::PipelineLayout,
    /// Indexed by [`variant`].
    pipelines: [vk::Pipeline; 2],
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
        let device = ctx.device();
        let mut pass = ShadingPass {
            set: None,
            layout: vk::PipelineLayout::null(),
            pipelines: [vk::Pipeline::null(); 2],
            shaded: create_image(ctx, gbuffer.normal.desc.extent)?,
        };
        let built = (|| {
            let set = pass.set.insert(descriptors::OwnedSet::new(device, &BINDINGS)?);
            pass.layout = pipeline::pipeline_layout(device, &[set.layout], &[])?;
            for input in [StepInput::Reflectance, StepInput::Lit] {
                let constant = match input {
                    StepInput::Reflectance => STEP_INPUT_REFLECTANCE,
                    StepInput::Lit => STEP_INPUT_LIT,
                };
                pass.pipelines[variant(input)] =
                    pipeline::compute_pipeline(device, spirv::SHADE_COMP, pass.layout, constant)?;
            }
            pass.write_set(device, gbuffer, frame_uniforms);
            Ok(())
        })();
        match built {
            Ok(()) => Ok(pass),
            Err(e) => {
                pass.destroy(ctx);
                Err(e)
            }
        }
    }

    fn write_set(&self, device: &ash::Device, gbuffer: &GBuffer, frame_uniforms: vk::Buffer) {
        let Some(set) = &self.set else { return };
        descriptors::write(
            device,
            set.set,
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
    /// fragment and transfer reads.
    pub fn record(&self, device: &ash::Device, cmd: vk::CommandBuffer, step_input: StepInput) {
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
        let groups = |n: u32| n.div_ceil(SHADING_GROUP_SIZE);
        // SAFETY: a command buffer in the recording state; handles owned by this pass.
        unsafe {
            let pipeline = self.pipelines[variant(step_input)];
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, pipeline);
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::COMPUTE,
                self.layout,
                0,
                &[self.set.as_ref().map(|s| s.set).unwrap_or_default()],
                &[],
            );
            device.cmd_dispatch(cmd, groups(extent.width), groups(extent.height), 1);
        }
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
        let device = ctx.device();
        // SAFETY: created by this pass; null handles are ignored.
        unsafe {
            for pipeline in self.pipelines {
                device.destroy_pipeline(pipeline, None);
            }
            device.destroy_pipeline_layout(self.layout, None);
        }
        if let Some(set) = &self.set {
            set.destroy(device);
        }
        ctx.destroy_image(self.shaded);
    }
}

/// The index of a step input's pipeline.
fn variant(input: StepInput) -> usize {
    match input {
        StepInput::Reflectance => 0,
        StepInput::Lit => 1,
    }
}

/// Creates a shaded image for outputs of `extent`.
pub fn create_image(ctx: &Context, extent: vk::Extent2D) -> Result<Image> {
    let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
    ctx.create_image("shaded", ImageDesc::new_2d(SHADED_FORMAT, extent).usage(usage))
}
