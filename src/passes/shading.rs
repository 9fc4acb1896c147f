//! The stepped-shading pass (graphics, one full-screen triangle): SPEC §3's formula 15 with the
//! step function, per G-buffer pixel, into `shaded` (`R32_UINT`: `L_o` linear, 9 bits a channel
//! with a gamma of 2 over [0, `SHADED_RANGE`], and the step level index; `glsl/common.glsl`'s
//! `pack_shaded`, [`unpack_shaded`]). Each pixel takes its material's step function
//! from the material table (`MaterialStyle` of `glsl/shared.h`, indexed by the G-buffer's
//! material id); band edges are anti-aliased over the step input's change across a pixel (its
//! screen-space derivative, which is why this is a fragment pass) or the material's
//! `steps.feather`, whichever is wider. What a frame has is specialised ([`Variant`]): the step
//! input, the point-light slots summed ([`POINT_SLOTS`]) and the directional ones, the number
//! of step levels, whether the materials differ. A CPU driver runs every iteration of a loop,
//! so a frame with one light and five levels pays for one and five, not for the most the
//! pass can take. Each variant is built when first prepared ([`ShadingPass::prepare`], which
//! the renderer calls when the style, the scene or the lights change), never while a frame is
//! recorded.

use ash::vk;

use crate::error::Result;
use crate::passes::{gbuffer::GBuffer, FrameBuffers};
use crate::style::StepInput;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Image, ImageDesc};
use crate::vk::pipeline;
use crate::vk::shaders::shared::{
    MAX_DIRECTIONAL_LIGHTS, MAX_POINT_LIGHTS, MAX_STEP_LEVELS, SHADED_CHANNEL_BITS,
    SHADED_LEVEL_SHIFT, SHADED_RANGE, STENCIL_GEOMETRY, STEP_INPUT_LIT, STEP_INPUT_REFLECTANCE,
};
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};

/// The numbers of point-light slots a variant sums, increasing: a frame takes the first that
/// holds its point lights (0 and 1 are the common cases, and 2 to 4 lights share the last).
pub const POINT_SLOTS: [u32; 3] = [0, 1, MAX_POINT_LIGHTS];

/// The format of the shaded image: 32 bits a texel, half what an `R16G16B16A16_SFLOAT` one costs
/// a CPU driver to store and load (on the bunny at 1080p, 2.3 ms of the pass's constant store).
pub const SHADED_FORMAT: vk::Format = vk::Format::R32_UINT;

/// A shaded texel as `glsl/common.glsl`'s `shaded_radiance` and `shaded_level` decode it: rgb
/// `L_o` linear (to within 2⁻⁹ of √(L / `SHADED_RANGE`), values above the range clamped to it),
/// a the step level index, −1 for background.
pub fn unpack_shaded(texel: u32) -> [f32; 4] {
    let mask = (1 << SHADED_CHANNEL_BITS) - 1;
    let channel = |k: u32| {
        let q = ((texel >> (k * SHADED_CHANNEL_BITS)) & mask) as f32 / mask as f32;
        q * q * SHADED_RANGE
    };
    let level = (texel >> SHADED_LEVEL_SHIFT) as f32 - 1.0;
    [channel(0), channel(1), channel(2), level]
}

const BINDINGS: [descriptors::Binding; 6] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::FRAGMENT),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (4, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (5, vk::DescriptorType::STORAGE_TEXEL_BUFFER, vk::ShaderStageFlags::FRAGMENT),
];

/// The stepped-shading pass.
pub struct ShadingPass {
    set: Option<descriptors::OwnedSet>,
    layout: vk::PipelineLayout,
    /// The pipelines built so far, each for its variant's [`Variant::key`].
    pipelines: Vec<(Variant, vk::Pipeline)>,
    /// The shaded colour and step index, sized to the output.
    pub shaded: Image,
    /// The G-buffer's depth format (its stencil test).
    depth_format: vk::Format,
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
            pipelines: Vec::new(),
            shaded: create_image(ctx, gbuffer.shading.desc.extent)?,
            depth_format: gbuffer.depth.desc.format,
        };
        // Every handle above is destroyed by `destroy` if a later step fails.
        let built = (|| {
            let set = pass.set.insert(descriptors::OwnedSet::new(device, &BINDINGS)?);
            pass.layout = pipeline::pipeline_layout(device, &[set.layout], &[])?;
            pass.prepare(device, Variant::new(step_input))?;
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
        let key = variant.key();
        if !self.pipelines.iter().any(|(v, _)| *v == key) {
            let depth = self.depth_format;
            let pipeline = create_pipeline(device, self.layout, &key.constants(), depth)?;
            self.pipelines.push((key, pipeline));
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
                (5, Resource::TexelBuffer(inputs.material_texels)),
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
    /// computes the same, [`Variant::covers`] it, or at worst any, draws).
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        variant: Variant,
        stencil: vk::ImageView,
        area: Option<vk::Rect2D>,
    ) {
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
        // Unprepared (a caller's mistake): one that covers it computes the same; failing that,
        // whatever exists.
        let key = variant.key();
        let pipeline = self
            .pipelines
            .iter()
            .find(|(v, _)| *v == key)
            .or_else(|| self.pipelines.iter().find(|(v, _)| v.covers(key)))
            .or(self.pipelines.first())
            .map_or(vk::Pipeline::null(), |(_, p)| *p);
        let set = self.set.as_ref().map(|s| s.set).unwrap_or_default();
        // Background pixels keep the clear value (level -1): the stencil test skips them.
        let background = vk::ClearColorValue { uint32: [0; 4] };
        pipeline::draw_fullscreen(
            device,
            cmd,
            (self.shaded.view, extent, pipeline::Contents::Clear(background), area),
            Some((stencil, vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL)),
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
            for (_, pipeline) in &self.pipelines {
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
    constants: &[u32; 5],
    depth_format: vk::Format,
) -> Result<vk::Pipeline> {
    let entries: Vec<_> = (0..constants.len() as u32)
        .map(|i| vk::SpecializationMapEntry { constant_id: i, offset: i * 4, size: 4 })
        .collect();
    let data = crate::gpu::types::slice_bytes(constants);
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
            depth: Some(pipeline::DepthStencil {
                format: depth_format,
                depth_test: pipeline::DepthTest::Off,
                depth_only: false,
                stencil: Some(pipeline::StencilTest {
                    compare_mask: STENCIL_GEOMETRY,
                    write_mask: 0,
                    reference: STENCIL_GEOMETRY,
                }),
            }),
            write_color: true,
            blend_max: false,
            blend_over: false,
            layout,
            dynamic_front_face: false,
            dynamic_cull_mode: false,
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
    /// How many directional-light slots the frame uses (at most `MAX_DIRECTIONAL_LIGHTS`).
    pub directional: usize,
    /// The most levels of any material's step function (1 to `MAX_STEP_LEVELS`).
    pub levels: usize,
    /// The materials differ: each pixel reads its material's entry of the material table
    /// instead of the frame's one entry.
    pub per_material: bool,
}

impl Variant {
    /// The variant that takes whatever a frame of `step_input` may have: every light slot and
    /// step level, per-material reads.
    pub fn new(step_input: StepInput) -> Variant {
        Variant {
            step_input,
            points: MAX_POINT_LIGHTS as usize,
            directional: MAX_DIRECTIONAL_LIGHTS as usize,
            levels: MAX_STEP_LEVELS as usize,
            per_material: true,
        }
    }

    /// The pipeline it takes: the point lights rounded up to a slot count, the counts within
    /// their ranges.
    pub fn key(self) -> Variant {
        let slots = POINT_SLOTS.iter().find(|&&s| s as usize >= self.points);
        Variant {
            points: *slots.unwrap_or(&MAX_POINT_LIGHTS) as usize,
            directional: self.directional.min(MAX_DIRECTIONAL_LIGHTS as usize),
            levels: self.levels.clamp(1, MAX_STEP_LEVELS as usize),
            ..self
        }
    }

    /// Whether this variant's pipeline computes what `other`'s does: the same step input, at
    /// least as many slots and levels (the unused ones add nothing), per-material reads if
    /// `other` has them.
    pub fn covers(self, other: Variant) -> bool {
        self.step_input == other.step_input
            && self.points >= other.points
            && self.directional >= other.directional
            && self.levels >= other.levels
            && (self.per_material || !other.per_material)
    }

    /// Its specialization constants, in `constant_id` order (`glsl/shade.frag`; the composite
    /// takes them too).
    pub(crate) fn constants(self) -> [u32; 5] {
        let input = match self.step_input {
            StepInput::Reflectance => STEP_INPUT_REFLECTANCE,
            StepInput::Lit => STEP_INPUT_LIT,
        };
        let key = self.key();
        [
            input,
            key.points as u32,
            vk::Bool32::from(key.per_material),
            key.directional as u32,
            key.levels as u32,
        ]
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
    fn a_frame_takes_the_fewest_slots_that_hold_its_lights_and_levels() {
        let variant = |points, directional, levels| Variant {
            points,
            directional,
            levels,
            per_material: false,
            ..Variant::new(StepInput::Lit)
        };
        let slots = |points| variant(points, 1, 5).key().points;
        assert_eq!([0, 1, 2, 3, 4].map(slots), [0, 1, 4, 4, 4]);
        assert_eq!(variant(9, 7, 40).key(), variant(4, 4, 16));
        assert_eq!(variant(1, 2, 5).constants(), [STEP_INPUT_LIT, 1, 0, 2, 5]);
        let full = Variant::new(StepInput::Lit);
        assert!(full.covers(variant(3, 2, 5)) && !variant(3, 2, 5).covers(full));
        assert!(!Variant::new(StepInput::Reflectance).covers(variant(0, 0, 1)));
    }
}
