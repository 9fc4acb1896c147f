//! The swapchain of a window's [`Surface`] (feature `window`): creation and recreation,
//! acquire and present, the images and their views, and the per-frame command buffers,
//! semaphores and fences of [`FRAMES_IN_FLIGHT`] frames in flight.
//!
//! A frame: [`Swapchain::acquire`] waits until its frame slot's previous submission is done,
//! acquires an image and begins the slot's command buffer; the caller records into it (for
//! example [`crate::Renderer::record`] with [`Frame::target`]); [`Swapchain::present`] ends
//! it, submits it and presents the image.
//!
//! Synchronisation, and why:
//! - one *acquire* semaphore per frame slot: it is waited on by that slot's submission, so it
//!   is free again once the slot's fence has signalled, which `acquire` waits for;
//! - one *rendered* semaphore per swapchain image, signalled by the submission and waited on by
//!   the present: a present has no fence, so a per-slot semaphore could be re-signalled while
//!   the presentation engine still waits on it; the image's own semaphore is only re-used once
//!   that image has been acquired again, which means its last present is done with it;
//! - one fence per frame slot, reset only just before the submission that signals it, so an
//!   acquire that fails (out of date) leaves it signalled and nothing waits forever.
//!
//! A zero extent (a minimised window) makes no swapchain: [`Swapchain::recreate`] returns
//! `false` and [`Swapchain::acquire`] `None` until the window has a size again.

use ash::vk;

use crate::error::{Error, Result, VkContext};
use crate::vk::context::Context;
use crate::vk::surface::Surface;
use crate::vk::target::Target;

/// How many frames the CPU may record ahead of the GPU.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// The colour formats preferred for the swapchain, best first: sRGB, so the hardware encodes
/// the composite's linear output exactly as for [`crate::Renderer::render`]'s `R8G8B8A8_SRGB`.
const PREFERRED_FORMATS: [vk::Format; 2] = [vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB];

/// One frame slot's command buffer and synchronisation.
struct FrameSync {
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    /// Signalled by the acquire, waited on by the submission.
    acquired: vk::Semaphore,
    /// Signalled when the slot's submission has finished; created signalled.
    done: vk::Fence,
}

/// A frame being recorded: the command buffer (begun) and the image it draws into. Only
/// [`Swapchain::acquire`] makes one; hand it back to the same swapchain's
/// [`Swapchain::present`].
#[must_use = "an acquired frame must be presented"]
#[derive(Debug)]
pub struct Frame {
    /// The frame's primary command buffer, in the recording state.
    pub cmd: vk::CommandBuffer,
    /// The swapchain image.
    pub image: vk::Image,
    /// A 2D colour view of it.
    pub view: vk::ImageView,
    /// Its index in the swapchain.
    pub image_index: u32,
    /// The swapchain's extent.
    pub extent: vk::Extent2D,
    /// The swapchain's format.
    pub format: vk::Format,
    slot: usize,
}

impl Frame {
    /// The frame slot, `0..FRAMES_IN_FLIGHT`.
    pub fn slot(&self) -> usize {
        self.slot
    }

    /// The frame's image as a renderer target: its contents discarded, left in
    /// `layout_after` — `PRESENT_SRC_KHR`, unless the caller records more after the renderer
    /// (a copy for a screenshot) and then moves it to `PRESENT_SRC_KHR` itself.
    pub fn target(&self, layout_after: vk::ImageLayout) -> Target {
        Target {
            image: self.image,
            view: self.view,
            extent: self.extent,
            format: self.format,
            layout_before: vk::ImageLayout::UNDEFINED,
            layout_after,
            depth: None,
        }
    }
}

/// A swapchain, its images and the frames in flight. Owns its [`Surface`].
pub struct Swapchain {
    loader: ash::khr::swapchain::Device,
    /// Null while the surface has a zero extent.
    raw: vk::SwapchainKHR,
    format: vk::SurfaceFormatKHR,
    present_mode: vk::PresentModeKHR,
    usage: vk::ImageUsageFlags,
    extent: vk::Extent2D,
    images: Vec<vk::Image>,
    views: Vec<vk::ImageView>,
    /// One per image: signalled by the submission, waited on by the present.
    rendered: Vec<vk::Semaphore>,
    frames: Vec<FrameSync>,
    next: usize,
    /// The last acquire said the swapchain no longer matches the surface exactly.
    suboptimal: bool,
    surface: Surface,
}

impl Swapchain {
    /// Creates a swapchain for `surface`, sized by the surface or, where the surface leaves it
    /// to the swapchain, by `extent` (the window's size in pixels). With a zero extent there
    /// are no images yet (see [`Swapchain::recreate`]).
    ///
    /// The format is the first of `B8G8R8A8_SRGB`, `R8G8B8A8_SRGB` the surface offers (else
    /// its first sRGB-nonlinear format) and stays for the swapchain's life; the present mode is
    /// FIFO (always supported, no tearing); images are colour attachments and, where the
    /// surface allows, transfer sources (for screenshots: [`Swapchain::usage`]).
    pub fn new(surface: Surface, extent: vk::Extent2D) -> Result<Self> {
        let ctx = surface.context().clone();
        let format = choose_format(&ctx, &surface.formats()?)?;
        let caps = surface.capabilities()?;
        if !caps.supported_usage_flags.contains(vk::ImageUsageFlags::COLOR_ATTACHMENT) {
            return Err(Error::unsupported("swapchain images usable as colour attachments"));
        }
        let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
            | (caps.supported_usage_flags & vk::ImageUsageFlags::TRANSFER_SRC);
        let mut swapchain = Swapchain {
            loader: ash::khr::swapchain::Device::new(ctx.instance(), ctx.device()),
            raw: vk::SwapchainKHR::null(),
            format,
            present_mode: vk::PresentModeKHR::FIFO,
            usage,
            extent: vk::Extent2D::default(),
            images: Vec::new(),
            views: Vec::new(),
            rendered: Vec::new(),
            frames: Vec::new(),
            next: 0,
            suboptimal: false,
            surface,
        };
        // On failure, Drop destroys what was made.
        for _ in 0..FRAMES_IN_FLIGHT {
            let frame = FrameSync::new(&ctx)?;
            swapchain.frames.push(frame);
        }
        swapchain.recreate(extent)?;
        Ok(swapchain)
    }

    /// (Re)creates the swapchain for the surface's current size (or `extent`, where the surface
    /// leaves the size to the swapchain): after a resize, an out-of-date or suboptimal present.
    /// Waits for the device. Returns `false`, with no swapchain, when the size is zero (a
    /// minimised window): call again once the window has a size.
    pub fn recreate(&mut self, extent: vk::Extent2D) -> Result<bool> {
        let ctx = self.surface.context().clone();
        let caps = self.surface.capabilities()?;
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: extent.width.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: extent
                    .height
                    .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        // SAFETY: a valid device; waiting makes every image, view and semaphore idle (the
        // queue's presents included), so the old ones may be destroyed below.
        unsafe { ctx.device().device_wait_idle() }.vk("vkDeviceWaitIdle")?;
        self.suboptimal = false;
        let old = std::mem::replace(&mut self.raw, vk::SwapchainKHR::null());
        self.destroy_images(&ctx);
        if extent.width == 0 || extent.height == 0 {
            // SAFETY: idle, and its views are gone.
            unsafe { self.loader.destroy_swapchain(old, None) };
            self.extent = vk::Extent2D::default();
            return Ok(false);
        }
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let composite_alpha = [
            vk::CompositeAlphaFlagsKHR::OPAQUE,
            vk::CompositeAlphaFlagsKHR::INHERIT,
            vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED,
            vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED,
        ]
        .into_iter()
        .find(|&a| caps.supported_composite_alpha.contains(a))
        .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE);
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(self.surface.raw())
            .min_image_count(count)
            .image_format(self.format.format)
            .image_color_space(self.format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(self.usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(composite_alpha)
            .present_mode(self.present_mode)
            .clipped(true)
            .old_swapchain(old);
        // SAFETY: a valid create info for this device's surface; the old swapchain is retired
        // by the call (even when it fails) and idle, so it is destroyed either way.
        let created = unsafe {
            let created = self.loader.create_swapchain(&info, None);
            self.loader.destroy_swapchain(old, None);
            created.vk("vkCreateSwapchainKHR")?
        };
        self.raw = created;
        self.extent = extent;
        // SAFETY: our swapchain; what is made is stored at once, so Drop destroys it on failure.
        unsafe {
            self.images =
                self.loader.get_swapchain_images(self.raw).vk("vkGetSwapchainImagesKHR")?;
            for &image in &self.images {
                let view_info = vk::ImageViewCreateInfo::default()
                    .image(image)
                    .view_type(vk::ImageViewType::TYPE_2D)
                    .format(self.format.format)
                    .subresource_range(crate::vk::memory::full_range(vk::ImageAspectFlags::COLOR));
                let view =
                    ctx.device().create_image_view(&view_info, None).vk("vkCreateImageView")?;
                self.views.push(view);
                let semaphore = ctx
                    .device()
                    .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
                    .vk("vkCreateSemaphore")?;
                self.rendered.push(semaphore);
            }
        }
        Ok(true)
    }

    /// Waits until the next frame slot is free, acquires an image and begins the slot's command
    /// buffer. `None` when there is no usable swapchain (out of date, or a zero extent): call
    /// [`Swapchain::recreate`] with the window's size.
    pub fn acquire(&mut self) -> Result<Option<Frame>> {
        if self.raw == vk::SwapchainKHR::null() {
            return Ok(None);
        }
        let device = self.surface.context().device();
        let slot = self.next;
        let frame = &self.frames[slot];
        // SAFETY: our fence, semaphore, pool and swapchain. The fence wait makes the slot's
        // command buffer and acquire semaphore free for reuse.
        unsafe {
            device.wait_for_fences(&[frame.done], true, u64::MAX).vk("vkWaitForFences")?;
            let acquired = self.loader.acquire_next_image(
                self.raw,
                u64::MAX,
                frame.acquired,
                vk::Fence::null(),
            );
            let image_index = match acquired {
                Ok((index, suboptimal)) => {
                    // Still usable, and the semaphore is signalled: draw and present this
                    // frame, then recreate.
                    self.suboptimal |= suboptimal;
                    index
                }
                Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => return Ok(None),
                Err(result) => return Err(result).vk("vkAcquireNextImageKHR"),
            };
            device
                .reset_command_pool(frame.pool, vk::CommandPoolResetFlags::empty())
                .vk("vkResetCommandPool")?;
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            device.begin_command_buffer(frame.cmd, &begin).vk("vkBeginCommandBuffer")?;
            let index = image_index as usize;
            Ok(Some(Frame {
                cmd: frame.cmd,
                image: self.images[index],
                view: self.views[index],
                image_index,
                extent: self.extent,
                format: self.format.format,
                slot,
            }))
        }
    }

    /// Ends the frame's command buffer, submits it (after the image is acquired, before the
    /// present) and presents the image. Returns `false` when the swapchain is out of date or
    /// suboptimal and should be recreated before the next frame.
    pub fn present(&mut self, frame: Frame) -> Result<bool> {
        let ctx = self.surface.context();
        let device = ctx.device();
        let sync = &self.frames[frame.slot];
        let rendered = self.rendered[frame.image_index as usize];
        self.next = (frame.slot + 1) % FRAMES_IN_FLIGHT;
        // SAFETY: the frame came from `acquire` of this swapchain, which has not been
        // recreated since (recreate waits for the device, and a frame is presented before the
        // next acquire), so its command buffer is recording and its image acquired.
        unsafe {
            device.end_command_buffer(frame.cmd).vk("vkEndCommandBuffer")?;
            device.reset_fences(&[sync.done]).vk("vkResetFences")?;
            // The renderer's first barrier on the image starts at ALL_COMMANDS, which includes
            // the colour-attachment stage the acquire semaphore is waited on at.
            let waits = [vk::SemaphoreSubmitInfo::default()
                .semaphore(sync.acquired)
                .stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)];
            let signals = [vk::SemaphoreSubmitInfo::default()
                .semaphore(rendered)
                .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(frame.cmd)];
            let submit = vk::SubmitInfo2::default()
                .wait_semaphore_infos(&waits)
                .command_buffer_infos(&buffers)
                .signal_semaphore_infos(&signals);
            device.queue_submit2(ctx.queue(), &[submit], sync.done).vk("vkQueueSubmit2")?;
            let wait = [rendered];
            let swapchains = [self.raw];
            let indices = [frame.image_index];
            let present = vk::PresentInfoKHR::default()
                .wait_semaphores(&wait)
                .swapchains(&swapchains)
                .image_indices(&indices);
            match self.loader.queue_present(ctx.queue(), &present) {
                Ok(suboptimal) => Ok(!(suboptimal || self.suboptimal)),
                Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(false),
                Err(result) => Err(result).vk("vkQueuePresentKHR"),
            }
        }
    }

    /// Whether every submitted frame has finished on the GPU (does not wait). Then
    /// [`crate::Renderer::timings`] returns at once.
    pub fn is_idle(&self) -> Result<bool> {
        let device = self.surface.context().device();
        for frame in &self.frames {
            // SAFETY: our fence.
            if !unsafe { device.get_fence_status(frame.done) }.vk("vkGetFenceStatus")? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Waits until every submitted frame has finished on the GPU.
    pub fn wait_idle(&self) -> Result<()> {
        let fences: Vec<_> = self.frames.iter().map(|f| f.done).collect();
        // SAFETY: our fences; each is signalled or belongs to a submitted batch.
        unsafe { self.surface.context().device().wait_for_fences(&fences, true, u64::MAX) }
            .vk("vkWaitForFences")
    }

    /// The images' size; zero while there is no swapchain.
    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// The images' format (a renderer drawing into them is created for it).
    pub fn format(&self) -> vk::Format {
        self.format.format
    }

    /// The images' usage: always `COLOR_ATTACHMENT`, `TRANSFER_SRC` where the surface allows.
    pub fn usage(&self) -> vk::ImageUsageFlags {
        self.usage
    }

    /// The present mode.
    pub fn present_mode(&self) -> vk::PresentModeKHR {
        self.present_mode
    }

    /// The number of swapchain images (0 without a swapchain).
    pub fn image_count(&self) -> usize {
        self.images.len()
    }

    /// The surface presented to.
    pub fn surface(&self) -> &Surface {
        &self.surface
    }

    /// Destroys the views and per-image semaphores. The device must be idle.
    fn destroy_images(&mut self, ctx: &Context) {
        // SAFETY: ours and idle (per the contract).
        unsafe {
            for view in self.views.drain(..) {
                ctx.device().destroy_image_view(view, None);
            }
            for semaphore in self.rendered.drain(..) {
                ctx.device().destroy_semaphore(semaphore, None);
            }
        }
        self.images.clear();
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        let ctx = self.surface.context().clone();
        // SAFETY: waiting first makes everything idle; all of it was created here, and the
        // surface (a field) is dropped after this body, so after its swapchain.
        unsafe {
            let _ = ctx.device().device_wait_idle();
            self.destroy_images(&ctx);
            self.loader.destroy_swapchain(self.raw, None);
            for frame in self.frames.drain(..) {
                ctx.device().destroy_fence(frame.done, None);
                ctx.device().destroy_semaphore(frame.acquired, None);
                ctx.device().destroy_command_pool(frame.pool, None);
            }
        }
    }
}

impl FrameSync {
    fn new(ctx: &Context) -> Result<Self> {
        let device = ctx.device();
        // SAFETY: plain object creation; partial results are destroyed on failure.
        unsafe {
            let pool_info = vk::CommandPoolCreateInfo::default()
                .queue_family_index(ctx.queue_family())
                .flags(vk::CommandPoolCreateFlags::TRANSIENT);
            let pool = device.create_command_pool(&pool_info, None).vk("vkCreateCommandPool")?;
            let allocate = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let cmd = device.allocate_command_buffers(&allocate);
            let acquired = device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None);
            let signalled = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
            let done = device.create_fence(&signalled, None);
            match (cmd, acquired, done) {
                (Ok(cmd), Ok(acquired), Ok(done)) => {
                    Ok(FrameSync { pool, cmd: cmd[0], acquired, done })
                }
                (cmd, acquired, done) => {
                    if let Ok(semaphore) = acquired {
                        device.destroy_semaphore(semaphore, None);
                    }
                    if let Ok(fence) = done {
                        device.destroy_fence(fence, None);
                    }
                    device.destroy_command_pool(pool, None);
                    let result = cmd.err().or(acquired.err()).or(done.err());
                    Err(result.map_or(Error::DeviceLost, |result| Error::Vulkan {
                        call: "frame command buffer and synchronisation",
                        result,
                    }))
                }
            }
        }
    }
}

fn choose_format(ctx: &Context, formats: &[vk::SurfaceFormatKHR]) -> Result<vk::SurfaceFormatKHR> {
    let nonlinear = vk::ColorSpaceKHR::SRGB_NONLINEAR;
    if let [only] = formats {
        if only.format == vk::Format::UNDEFINED {
            // The surface takes any format.
            return Ok(vk::SurfaceFormatKHR {
                format: PREFERRED_FORMATS[0],
                color_space: nonlinear,
            });
        }
    }
    let attachment = |format: vk::Format| {
        ctx.require_format(format, vk::FormatFeatureFlags::COLOR_ATTACHMENT, "the swapchain")
            .is_ok()
    };
    PREFERRED_FORMATS
        .iter()
        .find_map(|&wanted| {
            formats.iter().find(|f| f.format == wanted && f.color_space == nonlinear)
        })
        .or_else(|| formats.iter().find(|f| f.color_space == nonlinear && attachment(f.format)))
        .copied()
        .ok_or_else(|| {
            let offered: Vec<_> = formats.iter().map(|f| format!("{:?}", f.format)).collect();
            Error::unsupported(format!(
                "a surface format in the sRGB colour space usable as a colour attachment \
                 (the surface offers {})",
                offered.join(", ")
            ))
        })
}
