//! The stepped-shading pass (graphics, one full-screen triangle): SPEC §3's formula 15 with the
//! step function, per G-buffer pixel, into `shaded` (`R16G16B16A16_SFLOAT`: rgb = `L_o` linear,
//! a = the step level index, −1 for background). Each pixel takes its material's step function
//! from the material table (`MaterialStyle` of `glsl/shared.h`, indexed by the G-buffer's
//! material id); band edges are anti-aliased over the step input's change across a pixel (its
//! screen-space derivative, which is why this is a fragment pass) or the material's
//! `steps.feather`, whichever is wider. The step input and the number of point-light slots
//! summed ([`POINT_SLOTS`]) are specialization constants: a frame without point lights pays
//! nothing for them, one with one point light for one. Each variant is built when first
//! prepared ([`ShadingPass::prepare`], which the renderer calls when the style, the scene or
//! the lights change), never while a frame is recorded.

use ash::vk;

use crate::context::Context;
use crate::descriptors::{self, Resource};
use crate::error::Result;
use crate::memory::{Image, ImageDesc};
use crate::passes::{gbuffer::GBuffer, FrameBuffers};
use crate::pipeline;
use crate::shaders::shared::{
    MAX_POINT_LIGHTS, SHADE_PER_MATERIAL, SHADE_POINT_SHIFT, STEP_INPUT_LIT, STEP_INPUT_REFLECTANCE,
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

const BINDINGS: [descriptors::Binding; 6] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::FRAGMENT),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (4, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (5, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::FRAGMENT),
];

/// The stepped-shading pass.
pub struct ShadingPass {
    set: Option<descriptors::OwnedSet>,
    layout: vk::PipelineLayout,
    /// The pipelines built so far, indexed by [`variant`].
    pipelines: Vec<Option<vk::Pipeline>>,
    /// The shaded colour and step index, sized to the output.
    pub shaded: Image,
}

impl ShadingPass {
    /// Creates the pass reading `gbuffer` and `inputs`, with the pipeline of `step_input`
    /// without point lights.
    pub fn new(
        ctx: &Context,
        gbuffer: &GBuffer,
        inputs: FrameBuffers,
        step_input: StepInput,
    ) -> Result<Self> {
        ctx.require_format(
            SHADED_FORMAT,
            vk::FormatFeatureFlags::COLOR_ATTACHMENT
                | vk::FormatFeatureFlags::STORAGE_IMAGE
                | vk::FormatFeatureFlags::TRANSFER_SRC,
            "the shaded image",
        )?;
        let device = ctx.device();
        let mut pass = ShadingPass {
            set: None,
            layout: vk::PipelineLayout::null(),
            pipelines: vec![None; 4 * POINT_SLOTS.len()],
            shaded: create_image(ctx, gbuffer.shading.desc.extent)?,
        };
        // Every handle above is destroyed by `destroy` if a later step fails.
        let built = (|| {
            let set = pass.set.insert(descriptors::OwnedSet::new(device, &BINDINGS)?);
            pass.layout = pipeline::pipeline_layout(device, &[set.layout], &[])?;
            pass.prepare(device, Variant { step_input, points: 0, per_material: false })?;
            pass.write_set(device, gbuffer, inputs);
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

    /// Builds the pipeline of `variant` if it does not exist yet.
    pub fn prepare(&mut self, device: &ash::Device, variant: Variant) -> Result<()> {
        let index = variant.index();
        if self.pipelines[index].is_none() {
            let constant = variant.constant();
            self.pipelines[index] = Some(create_pipeline(device, self.layout, constant)?);
        }
        Ok(())
    }

    fn write_set(&self, device: &ash::Device, gbuffer: &GBuffer, inputs: FrameBuffers) {
        let Some(set) = &self.set else { return };
        descriptors::write(
            device,
            set.set,
            &[
                (0, Resource::UniformBuffer(inputs.frame_uniforms)),
                (1, Resource::StorageImage(gbuffer.shading.view)),
                (2, Resource::StorageImage(gbuffer.view_depth.view)),
                (3, Resource::StorageImage(gbuffer.paint.view)),
                (4, Resource::StorageImage(gbuffer.lines.view)),
                (5, Resource::StorageBuffer(inputs.materials)),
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
        inputs: FrameBuffers,
    ) {
        ctx.destroy_image(std::mem::replace(&mut self.shaded, shaded));
        self.write_set(ctx.device(), gbuffer, inputs);
    }

    /// Records the pass. The G-buffer must be in `GENERAL`, written before a barrier to
    /// fragment reads (the G-buffer pass records that barrier); leaves `shaded` in `GENERAL`
    /// ready for fragment and transfer reads. `variant` must have been prepared (else one that
    /// computes the same, with more slots or per-material reads, or at worst any, draws).
    pub fn record(&self, device: &ash::Device, cmd: vk::CommandBuffer, variant: Variant) {
        let extent = self.shaded.desc.extent;
        sync::image_barrier(
            device,
            cmd,
            self.shaded.raw,
            self.shaded.range(),
            Access::FRAGMENT_READ.and(Access::TRANSFER_READ),
            Access::COLOR_ATTACHMENT_WRITE,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        );
        // Unprepared (a caller's mistake): the same step input with more slots or with
        // per-material reads computes the same; failing that, whatever exists.
        let wanted = variant.index();
        let pipeline = (wanted..self.pipelines.len())
            .step_by(2)
            .chain(0..self.pipelines.len())
            .find_map(|i| self.pipelines[i])
            .unwrap_or_default();
        let set = self.set.as_ref().map(|s| s.set).unwrap_or_default();
        pipeline::draw_fullscreen(
            device,
            cmd,
            (self.shaded.view, extent),
            pipeline,
            (self.layout, set),
        );
        sync::image_barrier(
            device,
            cmd,
            self.shaded.raw,
            self.shaded.range(),
            Access::COLOR_ATTACHMENT_WRITE,
            Access::FRAGMENT_READ,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::GENERAL,
        );
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        let device = ctx.device();
        // SAFETY: created by this pass; null handles are ignored.
        unsafe {
            for pipeline in self.pipelines.iter().flatten() {
                device.destroy_pipeline(*pipeline, None);
            }
            device.destroy_pipeline_layout(self.layout, None);
        }
        if let Some(set) = &self.set {
            set.destroy(device);
        }
        ctx.destroy_image(self.shaded);
    }
}

fn create_pipeline(
    device: &ash::Device,
    layout: vk::PipelineLayout,
    constant: u32,
) -> Result<vk::Pipeline> {
    let (entry, data) = pipeline::specialize_u32(&constant);
    let entries = [entry];
    let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(data);
    pipeline::graphics_pipeline(
        device,
        &pipeline::GraphicsDesc {
            vertex: spirv::FULLSCREEN_VERT,
            fragment: spirv::SHADE_FRAG,
            fragment_specialization: Some(&specialization),
            vertex_bindings: &[],
            vertex_attributes: &[],
            color_formats: &[SHADED_FORMAT],
            depth_format: None,
            blend_max: false,
            layout,
        },
    )
}

/// What one shading pipeline is specialised for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Variant {
    /// What is stepped.
    pub step_input: StepInput,
    /// How many point-light slots the frame uses (at most [`MAX_POINT_LIGHTS`]): the variant
    /// sums the fewest of [`POINT_SLOTS`] that hold them.
    pub points: usize,
    /// The materials differ: each pixel reads its material's entry of the material table
    /// instead of the frame's one entry.
    pub per_material: bool,
}

impl Variant {
    /// The index of its pipeline: the step input in bit 0, then the slot count, then
    /// per-material reads (so that stepping by 2 from an index keeps the step input).
    fn index(self) -> usize {
        let input = match self.step_input {
            StepInput::Reflectance => 0,
            StepInput::Lit => 1,
        };
        let slots = POINT_SLOTS.iter().position(|&s| s as usize >= self.points);
        let slots = slots.unwrap_or(POINT_SLOTS.len() - 1);
        2 * (slots + POINT_SLOTS.len() * usize::from(self.per_material)) + input
    }

    /// Its specialization constant (`VARIANT` of `glsl/shade.frag`).
    fn constant(self) -> u32 {
        let input = match self.step_input {
            StepInput::Reflectance => STEP_INPUT_REFLECTANCE,
            StepInput::Lit => STEP_INPUT_LIT,
        };
        let slots = POINT_SLOTS[(self.index() / 2) % POINT_SLOTS.len()];
        let per_material = if self.per_material { SHADE_PER_MATERIAL } else { 0 };
        input | slots << SHADE_POINT_SHIFT | per_material
    }
}

/// Creates a shaded image for outputs of `extent`.
pub fn create_image(ctx: &Context, extent: vk::Extent2D) -> Result<Image> {
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
        | vk::ImageUsageFlags::STORAGE
        | vk::ImageUsageFlags::TRANSFER_SRC;
    ctx.create_image("shaded", ImageDesc::new_2d(SHADED_FORMAT, extent).usage(usage))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_takes_the_fewest_slots_that_hold_its_point_lights() {
        let variant =
            |points, per_material| Variant { step_input: StepInput::Lit, points, per_material };
        let slots = |points| POINT_SLOTS[variant(points, false).index() / 2];
        assert_eq!([0, 1, 2, 3, 4].map(slots), [0, 1, 4, 4, 4]);
        let reflectance =
            Variant { step_input: StepInput::Reflectance, points: 0, per_material: false };
        assert_eq!(reflectance.index(), 0);
        assert_eq!(variant(1, false).index(), 3);
        assert_eq!(variant(1, true).index(), 9);
        assert_eq!(
            variant(4, true).constant(),
            STEP_INPUT_LIT | 4 << SHADE_POINT_SHIFT | SHADE_PER_MATERIAL
        );
    }
}
