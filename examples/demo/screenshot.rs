//! Screenshots: the presented swapchain image itself, copied into a host buffer in the frame's
//! own command buffer, so the PNG holds exactly the pixels the window shows.

use ash::vk;
use gongbi::memory::Buffer;
use gongbi::swapchain::{Frame, Swapchain};
use gongbi::sync::{self, Access};
use gongbi::Context;

/// A copy of one frame's image on its way to the host.
pub struct Readback {
    buffer: Buffer,
    extent: vk::Extent2D,
    /// Blue first in memory (`B8G8R8A8_*`).
    bgra: bool,
}

impl Readback {
    /// Records, after the renderer left `frame.image` in `TRANSFER_SRC_OPTIMAL`, its copy into
    /// a new host-visible buffer, and the image's move to `PRESENT_SRC_KHR`.
    ///
    /// # Safety
    /// `frame` is the frame being recorded, its image in `TRANSFER_SRC_OPTIMAL` when the
    /// copy executes; the buffer is read only after the frame's submission has finished.
    pub unsafe fn record(
        ctx: &Context,
        swapchain: &Swapchain,
        frame: &Frame,
    ) -> Result<Readback, String> {
        if !swapchain.usage().contains(vk::ImageUsageFlags::TRANSFER_SRC) {
            return Err("screenshots need swapchain images that can be copied from, \
                        which this surface does not offer"
                .into());
        }
        let bgra = match frame.format {
            vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM => true,
            vk::Format::R8G8B8A8_SRGB | vk::Format::R8G8B8A8_UNORM => false,
            other => return Err(format!("screenshots of a {other:?} swapchain")),
        };
        let vk::Extent2D { width, height } = frame.extent;
        let buffer = ctx
            .create_buffer(
                "screenshot readback",
                width as u64 * height as u64 * 4,
                vk::BufferUsageFlags::TRANSFER_DST,
                gpu_allocator::MemoryLocation::GpuToCpu,
            )
            .map_err(|e| e.to_string())?;
        let device = ctx.device();
        let region = vk::BufferImageCopy::default()
            .image_subresource(
                vk::ImageSubresourceLayers::default()
                    .aspect_mask(vk::ImageAspectFlags::COLOR)
                    .layer_count(1),
            )
            .image_extent(vk::Extent3D { width, height, depth: 1 });
        // SAFETY: per the function's contract; the buffer is new and ours.
        unsafe {
            device.cmd_copy_image_to_buffer(
                frame.cmd,
                frame.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.raw,
                &[region],
            );
        }
        sync::image_barrier(
            device,
            frame.cmd,
            frame.image,
            gongbi::memory::full_range(vk::ImageAspectFlags::COLOR),
            Access::TRANSFER_READ,
            Access::ANY,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            vk::ImageLayout::PRESENT_SRC_KHR,
        );
        sync::memory_barrier(device, frame.cmd, Access::TRANSFER_WRITE, Access::HOST_READ);
        Ok(Readback { buffer, extent: frame.extent, bgra })
    }

    /// The pixels as 8-bit RGBA, once the frame's submission has finished; frees the buffer.
    pub fn finish(self, ctx: &Context) -> Result<image::RgbaImage, String> {
        let mut bytes = self.buffer.mapped().map(<[u8]>::to_vec).unwrap_or_default();
        ctx.destroy_buffer(self.buffer);
        if self.bgra {
            bytes.chunks_exact_mut(4).for_each(|pixel| pixel.swap(0, 2));
        }
        image::RgbaImage::from_raw(self.extent.width, self.extent.height, bytes)
            .ok_or_else(|| "the screenshot buffer is not host-visible".to_string())
    }
}
