//! The composite (graphics, one full-screen triangle): the shaded colour over the paper ground,
//! or a debug view, into the caller's target image, whatever its colour-attachment format.

use ash::vk;

use crate::context::Context;
use crate::descriptors::{self, Resource};
use crate::error::Result;
use crate::passes::{gbuffer::GBuffer, shading::ShadingPass};
use crate::pipeline;
use crate::shaders::spirv;

const BINDINGS: [descriptors::Binding; 5] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::FRAGMENT),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (4, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
];

/// Whether a format stores sRGB-encoded values (the hardware encodes on write).
pub fn is_srgb(format: vk::Format) -> bool {
    matches!(
        format,
        vk::Format::R8G8B8A8_SRGB
            | vk::Format::B8G8R8A8_SRGB
            | vk::Format::A8B8G8R8_SRGB_PACK32
            | vk::Format::R8G8B8_SRGB
            | vk::Format::B8G8R8_SRGB
    )
}

/// The composite pass, built for one target format.
pub struct CompositePass {
    set_layout: vk::DescriptorSetLayout,
    pool: vk::DescriptorPool,
    set: vk::DescriptorSet,
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    /// The target format the pipeline was built for.
    pub target_format: vk::Format,
}

impl CompositePass {
    /// Creates the pass for targets of `target_format`.
    pub fn new(
        ctx: &Context,
        target_format: vk::Format,
        gbuffer: &GBuffer,
        shading: &ShadingPass,
        frame_uniforms: vk::Buffer,
    ) -> Result<Self> {
        ctx.require_format(
            target_format,
            vk::FormatFeatureFlags::COLOR_ATTACHMENT,
            "the target image",
        )?;
        let device = ctx.device();
        let mut pass = CompositePass {
            set_layout: descriptors::set_layout(device, &BINDINGS)?,
            pool: vk::DescriptorPool::null(),
            set: vk::DescriptorSet::null(),
            layout: vk::PipelineLayout::null(),
            pipeline: vk::Pipeline::null(),
            target_format,
        };
        let built = (|| {
            pass.pool = descriptors::pool(device, &BINDINGS, 1)?;
            pass.set = descriptors::allocate(device, pass.pool, pass.set_layout, 1)?[0];
            pass.layout = pipeline::pipeline_layout(device, &[pass.set_layout], &[])?;
            let srgb = vk::Bool32::from(is_srgb(target_format));
            let entries = [vk::SpecializationMapEntry { constant_id: 0, offset: 0, size: 4 }];
            let data = srgb.to_ne_bytes();
            let specialization =
                vk::SpecializationInfo::default().map_entries(&entries).data(&data);
            pass.pipeline = pipeline::graphics_pipeline(
                device,
                &pipeline::GraphicsDesc {
                    vertex: spirv::FULLSCREEN_VERT,
                    fragment: spirv::COMPOSITE_FRAG,
                    fragment_specialization: Some(&specialization),
                    vertex_bindings: &[],
                    vertex_attributes: &[],
                    color_formats: &[target_format],
                    depth_format: None,
                    layout: pass.layout,
                },
            )?;
            pass.write_set(device, gbuffer, shading, frame_uniforms);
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

    /// Points the pass at (resized) inputs. The GPU must be done with the old ones.
    pub fn write_set(
        &self,
        device: &ash::Device,
        gbuffer: &GBuffer,
        shading: &ShadingPass,
        frame_uniforms: vk::Buffer,
    ) {
        descriptors::write(
            device,
            self.set,
            &[
                (0, Resource::UniformBuffer(frame_uniforms)),
                (1, Resource::StorageImage(gbuffer.normal.view)),
                (2, Resource::StorageImage(gbuffer.facet.view)),
                (3, Resource::StorageImage(gbuffer.surface.view)),
                (4, Resource::StorageImage(shading.shaded.view)),
            ],
        );
    }

    /// Records the pass into `target_view` (in `COLOR_ATTACHMENT_OPTIMAL`) of `extent`.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        target_view: vk::ImageView,
        extent: vk::Extent2D,
    ) {
        let attachment = vk::RenderingAttachmentInfo::default()
            .image_view(target_view)
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::DONT_CARE)
            .store_op(vk::AttachmentStoreOp::STORE);
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .color_attachments(std::slice::from_ref(&attachment));
        // SAFETY: a command buffer in the recording state; handles owned by this pass or the
        // caller's target view.
        unsafe {
            device.cmd_begin_rendering(cmd, &rendering);
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, self.pipeline);
            pipeline::set_viewport(device, cmd, extent);
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::GRAPHICS,
                self.layout,
                0,
                &[self.set],
                &[],
            );
            device.cmd_draw(cmd, 3, 1, 0, 0);
            device.cmd_end_rendering(cmd);
        }
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        let device = ctx.device();
        // SAFETY: created by this pass; null handles are ignored.
        unsafe {
            device.destroy_pipeline(self.pipeline, None);
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_descriptor_pool(self.pool, None);
            device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}
