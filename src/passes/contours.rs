//! The contour pass (graphics, `lines.method = "object"` only): SPEC §5's object-space
//! contours. Every edge record of the scene ([`crate::contours`]) is an instance of a quad;
//! `glsl/contour.vert` classifies the edge against the eye (silhouette, convex or concave
//! crease, or nothing) and spans the line's width around the projected segment;
//! `glsl/contour.frag` writes the pixel's coverage by the line where it is visible against the
//! G-buffer's depth. The coverage image (`R8G8B8A8_UNORM`: silhouette, convex crease, concave
//! crease) is blended with `MAX`, so where lines meet or overlap a pixel keeps the larger
//! coverage instead of darkening. The composite inks silhouettes and creases from it instead of
//! the edge pass's flags; material boundaries still come from the flags (they are exact in
//! screen space), and so does the distance field the wash and water line use.
//!
//! In the screen-space method the pass only moves its image to `GENERAL` (no data: the
//! composite binds it but does not read it).

use ash::vk;

use crate::context::Context;
use crate::contours::ContourRecord;
use crate::descriptors::{self, Resource};
use crate::error::Result;
use crate::memory::{Image, ImageDesc};
use crate::passes::gbuffer::GBuffer;
use crate::pipeline;
use crate::shaders::spirv;
use crate::sync::{self, Access};

/// The format of the contour coverage.
pub const CONTOURS_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

const BINDINGS: [descriptors::Binding; 2] = [
    (
        0,
        vk::DescriptorType::UNIFORM_BUFFER,
        vk::ShaderStageFlags::from_raw(
            vk::ShaderStageFlags::VERTEX.as_raw() | vk::ShaderStageFlags::FRAGMENT.as_raw(),
        ),
    ),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
];

/// The contour pass.
pub struct ContourPass {
    set: Option<descriptors::OwnedSet>,
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
    /// The per-pixel coverage by each line type, sized to the output.
    pub contours: Image,
}

impl ContourPass {
    /// Creates the pass reading `gbuffer`'s depth and the frame uniforms.
    pub fn new(ctx: &Context, gbuffer: &GBuffer, frame_uniforms: vk::Buffer) -> Result<Self> {
        ctx.require_format(
            CONTOURS_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE
                | vk::FormatFeatureFlags::COLOR_ATTACHMENT
                | vk::FormatFeatureFlags::COLOR_ATTACHMENT_BLEND
                | vk::FormatFeatureFlags::TRANSFER_SRC,
            "the contour coverage",
        )?;
        let device = ctx.device();
        let mut pass = ContourPass {
            set: None,
            layout: vk::PipelineLayout::null(),
            pipeline: vk::Pipeline::null(),
            contours: create_image(ctx, gbuffer.surface.desc.extent)?,
        };
        let built = (|| {
            let set = pass.set.insert(descriptors::OwnedSet::new(device, &BINDINGS)?);
            pass.layout = pipeline::pipeline_layout(device, &[set.layout], &[])?;
            pass.pipeline = create_pipeline(device, pass.layout)?;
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
                (1, Resource::StorageImage(gbuffer.surface.view)),
            ],
        );
    }

    /// Replaces the coverage image with `contours` (from [`create_image`], of the new
    /// G-buffer's size), destroys the old one and reads `gbuffer` from now on. The GPU must be
    /// done with the old images.
    pub fn replace_image(
        &mut self,
        ctx: &Context,
        contours: Image,
        gbuffer: &GBuffer,
        frame_uniforms: vk::Buffer,
    ) {
        ctx.destroy_image(std::mem::replace(&mut self.contours, contours));
        self.write_set(ctx.device(), gbuffer, frame_uniforms);
    }

    /// Records the pass: with `records` (the buffer and its count), clears the coverage and
    /// draws every record's quad; without, only moves the image to `GENERAL`. The G-buffer's
    /// writes must be visible to fragment reads (the G-buffer pass does that); leaves the
    /// coverage in `GENERAL` for fragment reads.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        records: Option<(vk::Buffer, u32)>,
    ) {
        let image = &self.contours;
        let extent = image.desc.extent;
        let Some((buffer, count)) = records else {
            sync::image_barrier(
                device,
                cmd,
                image.raw,
                image.range(),
                Access::FRAGMENT_READ.and(Access::TRANSFER_READ),
                Access::FRAGMENT_READ,
                vk::ImageLayout::UNDEFINED,
                vk::ImageLayout::GENERAL,
            );
            return;
        };
        sync::image_barrier(
            device,
            cmd,
            image.raw,
            image.range(),
            Access::FRAGMENT_READ.and(Access::TRANSFER_READ),
            Access::COLOR_ATTACHMENT_WRITE,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        );
        let attachment = vk::RenderingAttachmentInfo::default()
            .image_view(image.view)
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::CLEAR)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue::default());
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .color_attachments(std::slice::from_ref(&attachment));
        // SAFETY: a command buffer in the recording state; the handles are this pass's and the
        // renderer's record buffer, which outlives the frame (it is retired, not destroyed).
        unsafe {
            device.cmd_begin_rendering(cmd, &rendering);
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, self.pipeline);
            pipeline::set_viewport(device, cmd, extent);
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::GRAPHICS,
                self.layout,
                0,
                &[self.set.as_ref().map(|s| s.set).unwrap_or_default()],
                &[],
            );
            device.cmd_bind_vertex_buffers(cmd, 0, &[buffer], &[0]);
            device.cmd_draw(cmd, 6, count, 0, 0);
            device.cmd_end_rendering(cmd);
        }
        sync::image_barrier(
            device,
            cmd,
            image.raw,
            image.range(),
            Access::COLOR_ATTACHMENT_WRITE,
            Access::FRAGMENT_READ.and(Access::TRANSFER_READ),
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::GENERAL,
        );
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        let device = ctx.device();
        // SAFETY: created by this pass; null handles are ignored.
        unsafe {
            device.destroy_pipeline(self.pipeline, None);
            device.destroy_pipeline_layout(self.layout, None);
        }
        if let Some(set) = &self.set {
            set.destroy(device);
        }
        ctx.destroy_image(self.contours);
    }
}

/// Creates a coverage image for outputs of `extent`.
pub fn create_image(ctx: &Context, extent: vk::Extent2D) -> Result<Image> {
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
        | vk::ImageUsageFlags::STORAGE
        | vk::ImageUsageFlags::TRANSFER_SRC;
    ctx.create_image("contours", ImageDesc::new_2d(CONTOURS_FORMAT, extent).usage(usage))
}

fn create_pipeline(device: &ash::Device, layout: vk::PipelineLayout) -> Result<vk::Pipeline> {
    let bindings = [vk::VertexInputBindingDescription::default()
        .binding(0)
        .stride(std::mem::size_of::<ContourRecord>() as u32)
        .input_rate(vk::VertexInputRate::INSTANCE)];
    let attribute = |location: u32, offset: usize| {
        vk::VertexInputAttributeDescription::default()
            .location(location)
            .binding(0)
            .format(vk::Format::R32G32B32A32_SFLOAT)
            .offset(offset as u32)
    };
    let attributes = [
        attribute(0, std::mem::offset_of!(ContourRecord, a)),
        attribute(1, std::mem::offset_of!(ContourRecord, b)),
        attribute(2, std::mem::offset_of!(ContourRecord, c0)),
        attribute(3, std::mem::offset_of!(ContourRecord, c1)),
    ];
    pipeline::graphics_pipeline(
        device,
        &pipeline::GraphicsDesc {
            vertex: spirv::CONTOUR_VERT,
            fragment: spirv::CONTOUR_FRAG,
            fragment_specialization: None,
            vertex_bindings: &bindings,
            vertex_attributes: &attributes,
            color_formats: &[CONTOURS_FORMAT],
            depth_format: None,
            blend_max: true,
            layout,
        },
    )
}
