//! The renderer's own target: [`Renderer::render`] and its kin record a frame into an offscreen image (over a host's image and depth values, if given), submit it, wait, and read it back.

use super::*;

/// The offscreen target of [`Renderer::render`], kept between frames of one size.
pub(super) struct Offscreen {
    pub(super) target: Image,
    /// The ground as the composite paints it, copied into `target` before each frame's
    /// composite (see [`GroundCopy`]).
    pub(super) ground: Image,
    pub(super) readback: Buffer,
    /// The host depth of [`Renderer::render_with_depth`] (`D32_SFLOAT`) and its upload and
    /// readback buffer, made by its first call.
    pub(super) depth: Option<(Image, Buffer)>,
    pub(super) pool: vk::CommandPool,
    pub(super) cmd: vk::CommandBuffer,
    pub(super) fence: vk::Fence,
}

pub(super) fn create_offscreen(ctx: &Context, extent: vk::Extent2D) -> Result<Offscreen> {
    ctx.require_format(
        vk::Format::R8G8B8A8_SRGB,
        vk::FormatFeatureFlags::COLOR_ATTACHMENT | vk::FormatFeatureFlags::TRANSFER_SRC,
        "the offscreen target",
    )?;
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
        | vk::ImageUsageFlags::TRANSFER_SRC
        | vk::ImageUsageFlags::TRANSFER_DST;
    let desc = ImageDesc::new_2d(vk::Format::R8G8B8A8_SRGB, extent).usage(usage);
    let target = ctx.create_image("offscreen target", desc)?;
    let ground =
        match crate::passes::composite::create_ground(ctx, vk::Format::R8G8B8A8_SRGB, extent) {
            Ok(ground) => ground,
            Err(e) => {
                ctx.destroy_image(target);
                return Err(e);
            }
        };
    let size = extent.width as u64 * extent.height as u64 * 4;
    let readback = match ctx.create_buffer(
        "offscreen readback",
        size,
        // Also the image a render paints over (Renderer::render_over).
        vk::BufferUsageFlags::TRANSFER_DST | vk::BufferUsageFlags::TRANSFER_SRC,
        MemoryLocation::GpuToCpu,
    ) {
        Ok(b) => b,
        Err(e) => {
            ctx.destroy_image(target);
            ctx.destroy_image(ground);
            return Err(e);
        }
    };
    let device = ctx.device();
    // SAFETY: plain object creation; partial results are destroyed on failure.
    unsafe {
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(ctx.queue_family())
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        let made = device.create_command_pool(&pool_info, None).and_then(|pool| {
            let allocate = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let cmd = device.allocate_command_buffers(&allocate).map(|b| b[0]);
            let fence = cmd.and_then(|cmd| {
                device.create_fence(&vk::FenceCreateInfo::default(), None).map(|f| (cmd, f))
            });
            match fence {
                Ok((cmd, fence)) => Ok((pool, cmd, fence)),
                Err(e) => {
                    device.destroy_command_pool(pool, None);
                    Err(e)
                }
            }
        });
        match made {
            Ok((pool, cmd, fence)) => {
                Ok(Offscreen { target, ground, readback, depth: None, pool, cmd, fence })
            }
            Err(result) => {
                ctx.destroy_buffer(readback);
                ctx.destroy_image(target);
                ctx.destroy_image(ground);
                Err(Error::Vulkan { call: "offscreen command buffer", result })
            }
        }
    }
}

pub(super) fn destroy_offscreen(ctx: &Context, offscreen: Offscreen) {
    // SAFETY: ours and idle (callers wait for the device first).
    unsafe {
        ctx.device().destroy_fence(offscreen.fence, None);
        ctx.device().destroy_command_pool(offscreen.pool, None);
    }
    ctx.destroy_buffer(offscreen.readback);
    if let Some((image, buffer)) = offscreen.depth {
        ctx.destroy_image(image);
        ctx.destroy_buffer(buffer);
    }
    ctx.destroy_image(offscreen.target);
    ctx.destroy_image(offscreen.ground);
}

/// The host depth of [`Renderer::render_with_depth`] (`D32_SFLOAT`, sampled, an attachment, a
/// copy's source and destination) and its upload and readback buffer.
pub(super) fn create_offscreen_depth(
    ctx: &Context,
    extent: vk::Extent2D,
) -> Result<(Image, Buffer)> {
    let format = vk::Format::D32_SFLOAT;
    let usage = vk::ImageUsageFlags::SAMPLED
        | vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
        | vk::ImageUsageFlags::TRANSFER_SRC
        | vk::ImageUsageFlags::TRANSFER_DST;
    let features = vk::FormatFeatureFlags::SAMPLED_IMAGE
        | vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT
        | vk::FormatFeatureFlags::TRANSFER_SRC
        | vk::FormatFeatureFlags::TRANSFER_DST;
    ctx.require_format(format, features, "the offscreen host depth")?;
    let desc = ImageDesc::new_2d(format, extent).usage(usage).aspect(vk::ImageAspectFlags::DEPTH);
    let image = ctx.create_image("offscreen host depth", desc)?;
    let size = extent.width as u64 * extent.height as u64 * 4;
    let usage = vk::BufferUsageFlags::TRANSFER_DST | vk::BufferUsageFlags::TRANSFER_SRC;
    match ctx.create_buffer("offscreen host depth", size, usage, MemoryLocation::GpuToCpu) {
        Ok(buffer) => Ok((image, buffer)),
        Err(e) => {
            ctx.destroy_image(image);
            Err(e)
        }
    }
}

impl Renderer {
    /// Renders one frame offscreen and returns it as 8-bit sRGB RGBA. Needs a renderer created
    /// with `target_format = R8G8B8A8_SRGB`. Keeps its target between calls of the same size.
    /// With [`crate::style::Background::Host`] the frame is painted over transparent black.
    pub fn render(&mut self, camera: &Camera) -> Result<image::RgbaImage> {
        self.render_onto(camera, None, None).map(|(image, _)| image)
    }

    /// [`Renderer::render`] over `under` (8-bit sRGB RGBA of the renderer's size), as a host's
    /// own image: with [`crate::style::Background::Host`] its pixels show where neither model
    /// nor ink is and under the ink's anti-aliased edges; the other grounds cover it.
    ///
    /// Errors: [`Error::Invalid`] when `under` is not the renderer's size; those of `render`.
    pub fn render_over(
        &mut self,
        camera: &Camera,
        under: &image::RgbaImage,
    ) -> Result<image::RgbaImage> {
        let vk::Extent2D { width, height } = self.extent;
        if under.dimensions() != (width, height) {
            return Err(Error::invalid(
                "render_over",
                format!(
                    "a {}x{} image under a {width}x{height} renderer",
                    under.width(),
                    under.height()
                ),
            ));
        }
        self.render_onto(camera, Some(under), None).map(|(image, _)| image)
    }

    /// [`Renderer::render_over`] (or [`Renderer::render`] where `under` is `None`) in a host's
    /// frame with its depth buffer: `depth` is tested against as a host's [`HostDepth`] would
    /// be (its image is `D32_SFLOAT`). Returns the frame and the depth buffer after it: the
    /// host's, with gongbi's own written back where its objects show if `depth.write`.
    ///
    /// Errors: [`Error::Invalid`] when `under` or `depth.values` is not the renderer's size,
    /// or for what [`Renderer::record`] refuses of a host depth; those of `render`.
    pub fn render_with_depth(
        &mut self,
        camera: &Camera,
        under: Option<&image::RgbaImage>,
        depth: &HostDepthValues<'_>,
    ) -> Result<(image::RgbaImage, Vec<f32>)> {
        let vk::Extent2D { width, height } = self.extent;
        if depth.values.len() != width as usize * height as usize {
            return Err(Error::invalid(
                "render_with_depth",
                format!("{} depth values for a {width}x{height} renderer", depth.values.len()),
            ));
        }
        if let Some(under) = under {
            if under.dimensions() != (width, height) {
                return Err(Error::invalid(
                    "render_with_depth",
                    format!(
                        "a {}x{} image under a {width}x{height} renderer",
                        under.width(),
                        under.height()
                    ),
                ));
            }
        }
        self.render_onto(camera, under, Some(depth))
    }

    /// [`Renderer::render`] onto `under`, or for a host ground onto transparent black, with the
    /// host's `depth` if given; returns the frame and the depth after it (empty without).
    pub(super) fn render_onto(
        &mut self,
        camera: &Camera,
        under: Option<&image::RgbaImage>,
        depth: Option<&HostDepthValues<'_>>,
    ) -> Result<(image::RgbaImage, Vec<f32>)> {
        let format = self.composite.as_ref().map(|c| c.target_format);
        if format != Some(vk::Format::R8G8B8A8_SRGB) {
            return Err(Error::invalid("renderer", "render() needs target_format R8G8B8A8_SRGB"));
        }
        if self.offscreen.is_none() {
            self.offscreen = Some(create_offscreen(&self.ctx, self.extent)?);
            // A new image, maybe with an old one's handle: not painted yet.
            if let Some(composite) = &self.composite {
                composite.forget_ground();
            }
        }
        if let (Some(_), Some(offscreen)) = (depth, self.offscreen.as_mut()) {
            if offscreen.depth.is_none() {
                offscreen.depth = Some(create_offscreen_depth(&self.ctx, self.extent)?);
            }
        }
        let host = self.style.background == crate::style::Background::Host;
        if let (Some(values), Some((_, buffer))) =
            (depth, self.offscreen.as_mut().and_then(|o| o.depth.as_mut()))
        {
            let mapped = buffer.mapped_mut();
            let mapped =
                mapped.ok_or_else(|| Error::unsupported("host-visible readback memory"))?;
            mapped.copy_from_slice(slice_bytes(values.values));
        }
        if let (Some(under), Some(offscreen)) = (under, self.offscreen.as_mut()) {
            let mapped = offscreen.readback.mapped_mut();
            let mapped =
                mapped.ok_or_else(|| Error::unsupported("host-visible readback memory"))?;
            mapped.copy_from_slice(under.as_raw());
        }
        let Some(offscreen) = &self.offscreen else {
            return Err(Error::invalid("renderer", "no offscreen target"));
        };
        let (image, view, readback, cmd, fence) = (
            offscreen.target.raw,
            offscreen.target.view,
            offscreen.readback.raw,
            offscreen.cmd,
            offscreen.fence,
        );
        let ground = GroundCopy { image: offscreen.ground.raw, view: offscreen.ground.view };
        let host_depth = depth.zip(offscreen.depth.as_ref()).map(|(values, (image, buffer))| {
            let host = HostDepth {
                image: image.raw,
                view: image.view,
                format: vk::Format::D32_SFLOAT,
                layout_before: vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                layout_after: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                view_proj: values.view_proj,
                write: values.write,
            };
            (host, buffer.raw)
        });
        let ctx = self.ctx.clone();
        let device = ctx.device();
        let vk::Extent2D { width, height } = self.extent;
        let target = Target {
            image,
            view,
            extent: self.extent,
            format: vk::Format::R8G8B8A8_SRGB,
            layout_before: if under.is_some() || host {
                vk::ImageLayout::TRANSFER_DST_OPTIMAL
            } else {
                vk::ImageLayout::UNDEFINED
            },
            layout_after: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            depth: host_depth.map(|(host, _)| host),
        };
        // SAFETY: our own command buffer, fence and images; the fence wait below makes the
        // command buffer idle before it is reset next time, and makes every frame recorded
        // before this one finished (each was waited for the same way), as `record` requires.
        unsafe {
            device
                .reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty())
                .vk("vkResetCommandBuffer")?;
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            device.begin_command_buffer(cmd, &begin).vk("vkBeginCommandBuffer")?;
            // A whole image's copy to or from a tightly packed buffer.
            let whole = |aspect| {
                let layers =
                    vk::ImageSubresourceLayers::default().aspect_mask(aspect).layer_count(1);
                vk::BufferImageCopy::default()
                    .image_subresource(layers)
                    .image_extent(vk::Extent3D { width, height, depth: 1 })
            };
            if target.layout_before == vk::ImageLayout::TRANSFER_DST_OPTIMAL {
                // The image the frame paints over: `under`, or transparent black.
                let range = crate::vk::memory::full_range(vk::ImageAspectFlags::COLOR);
                sync::image_barrier(
                    device,
                    cmd,
                    image,
                    range,
                    Access::TRANSFER_READ,
                    Access::TRANSFER_WRITE,
                    vk::ImageLayout::UNDEFINED,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                );
                if under.is_some() {
                    // The host's writes to the buffer are visible to the submission.
                    let region = whole(vk::ImageAspectFlags::COLOR);
                    let layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
                    device.cmd_copy_buffer_to_image(cmd, readback, image, layout, &[region]);
                } else {
                    let clear = vk::ClearColorValue { float32: [0.0; 4] };
                    let layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
                    device.cmd_clear_color_image(cmd, image, layout, &clear, &[range]);
                }
                // Its reads finish before the frame's readback copy overwrites the buffer.
                sync::memory_barrier(device, cmd, Access::TRANSFER_READ, Access::TRANSFER_WRITE);
            }
            let depth_region = whole(vk::ImageAspectFlags::DEPTH);
            if let Some((host, buffer)) = host_depth {
                // The host's depth: the values the host's writes to the buffer made visible.
                let range = crate::vk::memory::full_range(vk::ImageAspectFlags::DEPTH);
                sync::image_barrier(
                    device,
                    cmd,
                    host.image,
                    range,
                    Access::TRANSFER_READ,
                    Access::TRANSFER_WRITE,
                    vk::ImageLayout::UNDEFINED,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                );
                let layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
                device.cmd_copy_buffer_to_image(cmd, buffer, host.image, layout, &[depth_region]);
                // Its reads finish before the readback copy overwrites the buffer.
                sync::memory_barrier(device, cmd, Access::TRANSFER_READ, Access::TRANSFER_WRITE);
            }
            let recorded = self.record_into(cmd, &target, camera, Some(ground));
            if recorded.is_ok() {
                let layout = vk::ImageLayout::TRANSFER_SRC_OPTIMAL;
                if let Some((host, buffer)) = host_depth {
                    device.cmd_copy_image_to_buffer(
                        cmd,
                        host.image,
                        layout,
                        buffer,
                        &[depth_region],
                    );
                }
                let region = whole(vk::ImageAspectFlags::COLOR);
                device.cmd_copy_image_to_buffer(cmd, image, layout, readback, &[region]);
                sync::memory_barrier(device, cmd, Access::TRANSFER_WRITE, Access::HOST_READ);
            }
            device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
            recorded?;
            device.reset_fences(&[fence]).vk("vkResetFences")?;
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            let submit = vk::SubmitInfo2::default().command_buffer_infos(&buffers);
            device.queue_submit2(ctx.queue(), &[submit], fence).vk("vkQueueSubmit2")?;
            device.wait_for_fences(&[fence], true, u64::MAX).vk("vkWaitForFences")?;
        }
        let bytes = self
            .offscreen
            .as_ref()
            .and_then(|o| o.readback.mapped())
            .map(|m| m.to_vec())
            .unwrap_or_default();
        let depth_after = match (depth, self.offscreen.as_ref().and_then(|o| o.depth.as_ref())) {
            (Some(_), Some((_, buffer))) => buffer
                .mapped()
                .map(|m| super::readback::decode_u32(m).into_iter().map(f32::from_bits).collect())
                .unwrap_or_default(),
            _ => Vec::new(),
        };
        let image = image::RgbaImage::from_raw(width, height, bytes)
            .ok_or_else(|| Error::unsupported("host-visible readback memory"))?;
        Ok((image, depth_after))
    }
}
