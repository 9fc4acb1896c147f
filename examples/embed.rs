//! gongbi linked as a rendering backend: a host program that owns its Vulkan instance, device,
//! queue, target images and command buffers, and asks gongbi only to record the frame.
//!
//! ```text
//! cargo run --example embed -- [OUT.png] [--width W] [--height H]
//! cargo run --example embed -- [--reversed-z] [--depth-format d32|d24s8|d32s8]
//!     [--no-write-back] --host-depth OUT.png
//! ```
//!
//! The host creates its instance and device itself (enabling what gongbi lists in
//! `gongbi::context`), hands them to `Context::from_raw`, and runs a frame loop with two
//! frames in flight: per frame slot its own `R8G8B8A8_UNORM` target image (a format other than
//! the offscreen path's `R8G8B8A8_SRGB`: the composite then encodes sRGB itself), command
//! buffer, fence and readback buffer. Each frame, gongbi records its passes into the host's
//! command buffer; the host records its own pass after them (a copy of the image into its
//! readback buffer), submits, and once the slot's fence signals reads the pixels back. Between
//! frames it adds a mesh and removes it again, as an engine would. The last frame is written
//! as a PNG (default `embed.png`).
//!
//! With `--host-depth` the host draws into a depth buffer of its own as well (`D32_SFLOAT`, or
//! `--depth-format`), in gongbi's depth convention or reversed (`--reversed-z`: 1 near, 0 far,
//! no far plane): per frame, with its own pipeline, a box that cuts through the scene into its
//! colour and depth; then gongbi records into the same two images (the ground `host`, tested
//! against the host's depth, its own depth written back unless `--no-write-back`); then the
//! host draws a plate behind the scene, which gongbi's written depth hides.
//!
//! `GONGBI_VALIDATION=1` turns on the host's own validation messenger (the Khronos layer with
//! synchronization validation); any message makes the program exit 1. gongbi itself installs
//! no messenger on a host's instance. Teardown order: gongbi's renderer and context first,
//! then the host's own objects, device and instance — the layer reports any object gongbi
//! left behind when the host destroys its device.
//!
//! `tests/embed.rs` runs this same host code on lavapipe and compares its pixels with the
//! owned-mode `Renderer::render` of the same scene and camera.

#![allow(dead_code)] // the test uses the host without `main`

use std::ffi::c_void;
use std::sync::{Arc, Mutex};

use ash::vk;
use glam::Vec3;
use gongbi::context::{HostVulkan, REQUIRED_API_VERSION};
use gongbi::{Camera, Context, FrameId, Renderer, RendererDesc, Scene, Style};

/// Frame slots the host cycles through.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// The host's target format.
pub const TARGET_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

type HostResult<T> = std::result::Result<T, String>;

fn vk_err(call: &'static str) -> impl Fn(vk::Result) -> String {
    move |e| format!("{call} failed: {e:?}")
}

/// The host's validation messages, shared with its messenger through `p_user_data` (one log
/// per instance: tests run on parallel threads).
#[derive(Debug, Default)]
pub struct Messages(Mutex<Vec<String>>);

impl Messages {
    /// Every message so far.
    pub fn all(&self) -> Vec<String> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

unsafe extern "system" fn host_debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid data for the call; `user_data` is the host's `Messages`,
    // kept alive (in an Arc held by the host) until after the messenger is destroyed.
    let (messages, text) = unsafe {
        let messages = &*(user_data as *const Messages);
        let text = (*data).message_as_c_str().map(|m| m.to_string_lossy().into_owned());
        (messages, text.unwrap_or_default())
    };
    eprintln!("host validation [{severity:?}]: {text}");
    messages.0.lock().unwrap_or_else(|e| e.into_inner()).push(format!("[{severity:?}] {text}"));
    vk::FALSE
}

/// The host's Vulkan: instance (with its own messenger), physical device, device and queue.
pub struct Host {
    /// Loaded entry points.
    pub entry: ash::Entry,
    /// The host's instance.
    pub instance: ash::Instance,
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    /// The host's validation messages (stays empty without validation).
    pub messages: Arc<Messages>,
    /// The physical device.
    pub physical_device: vk::PhysicalDevice,
    /// The host's device.
    pub device: ash::Device,
    /// The queue family (graphics + compute).
    pub queue_family: u32,
    /// The queue.
    pub queue: vk::Queue,
    /// The Vulkan 1.2 features the device was created with (`p_next` cleared).
    pub features12: vk::PhysicalDeviceVulkan12Features<'static>,
    /// The Vulkan 1.3 features the device was created with (`p_next` cleared).
    pub features13: vk::PhysicalDeviceVulkan13Features<'static>,
}

impl Host {
    /// Creates the host's instance (with validation + synchronization validation and a
    /// messenger of its own when `validation`) and a device with what gongbi needs, less the
    /// feature named `without` (for testing gongbi's check).
    pub fn new(validation: bool, without: Option<&str>) -> HostResult<Host> {
        // SAFETY: loading the system's Vulkan loader.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| format!("no Vulkan loader: {e}"))?;
        let messages = Arc::new(Messages::default());
        let app = vk::ApplicationInfo::default()
            .application_name(c"gongbi embed host")
            .api_version(REQUIRED_API_VERSION);
        let layers = [c"VK_LAYER_KHRONOS_validation".as_ptr()];
        let mut extensions: Vec<*const std::ffi::c_char> =
            gongbi::context::REQUIRED_INSTANCE_EXTENSIONS.iter().map(|e| e.as_ptr()).collect();
        if validation {
            extensions.push(ash::ext::debug_utils::NAME.as_ptr());
            extensions.push(ash::ext::validation_features::NAME.as_ptr());
        }
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        let messenger_info = || {
            vk::DebugUtilsMessengerCreateInfoEXT::default()
                .message_severity(
                    vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                        | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
                )
                .message_type(
                    vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                        | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                        | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
                )
                .pfn_user_callback(Some(host_debug_callback))
                .user_data(Arc::as_ptr(&messages) as *mut c_void)
        };
        let mut instance_messenger = messenger_info();
        let mut info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_extension_names(&extensions);
        if validation {
            info = info
                .enabled_layer_names(&layers)
                .push_next(&mut features)
                .push_next(&mut instance_messenger);
        }
        // SAFETY: valid create info; the pointers outlive the call.
        let instance =
            unsafe { entry.create_instance(&info, None) }.map_err(vk_err("vkCreateInstance"))?;
        let debug = if validation {
            let loader = ash::ext::debug_utils::Instance::new(&entry, &instance);
            // SAFETY: a valid create info on a live instance.
            let messenger = unsafe { loader.create_debug_utils_messenger(&messenger_info(), None) }
                .map_err(vk_err("vkCreateDebugUtilsMessengerEXT"))?;
            Some((loader, messenger))
        } else {
            None
        };
        match create_device(&instance, without) {
            Ok(made) => Ok(Host {
                entry,
                instance,
                debug,
                messages,
                physical_device: made.physical_device,
                device: made.device,
                queue_family: made.queue_family,
                queue: made.queue,
                features12: made.features12,
                features13: made.features13,
            }),
            Err(e) => {
                // SAFETY: nothing else was made from the instance.
                unsafe {
                    if let Some((loader, messenger)) = &debug {
                        loader.destroy_debug_utils_messenger(*messenger, None);
                    }
                    instance.destroy_instance(None);
                }
                Err(e)
            }
        }
    }
}

struct MadeDevice {
    physical_device: vk::PhysicalDevice,
    device: ash::Device,
    queue_family: u32,
    queue: vk::Queue,
    features12: vk::PhysicalDeviceVulkan12Features<'static>,
    features13: vk::PhysicalDeviceVulkan13Features<'static>,
}

/// Picks a Vulkan 1.3 device (`GONGBI_DEVICE` filters by name, as for gongbi) and creates it
/// with gongbi's features, less `without`.
fn create_device(instance: &ash::Instance, without: Option<&str>) -> HostResult<MadeDevice> {
    let wanted = std::env::var("GONGBI_DEVICE").ok().filter(|s| !s.is_empty());
    // SAFETY: queries of a live instance's physical devices.
    let (physical_device, family) = unsafe {
        let devices =
            instance.enumerate_physical_devices().map_err(vk_err("vkEnumeratePhysicalDevices"))?;
        devices
            .into_iter()
            .filter_map(|pd| {
                let properties = instance.get_physical_device_properties(pd);
                let name = properties.device_name_as_c_str().ok()?.to_string_lossy();
                let name_ok = wanted
                    .as_ref()
                    .map_or(true, |w| name.to_lowercase().contains(&w.to_lowercase()));
                if properties.api_version < REQUIRED_API_VERSION || !name_ok {
                    return None;
                }
                let flags = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
                let family = instance
                    .get_physical_device_queue_family_properties(pd)
                    .iter()
                    .position(|f| f.queue_flags.contains(flags))?;
                Some((pd, family as u32))
            })
            .next()
            .ok_or("no Vulkan 1.3 device with a graphics + compute queue")?
    };
    let mut features12 = vk::PhysicalDeviceVulkan12Features::default();
    let mut features13 = vk::PhysicalDeviceVulkan13Features::default();
    gongbi::context::enable_required_features(&mut features12, &mut features13);
    match without {
        Some("hostQueryReset") => features12.host_query_reset = vk::FALSE,
        Some("dynamicRendering") => features13.dynamic_rendering = vk::FALSE,
        Some("synchronization2") => features13.synchronization2 = vk::FALSE,
        Some("maintenance4") => features13.maintenance4 = vk::FALSE,
        Some(other) => return Err(format!("unknown feature {other}")),
        None => {}
    }
    let priorities = [1.0];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(family)
        .queue_priorities(&priorities)];
    let extensions: Vec<_> =
        gongbi::context::REQUIRED_DEVICE_EXTENSIONS.iter().map(|e| e.as_ptr()).collect();
    let info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&extensions)
        .push_next(&mut features12)
        .push_next(&mut features13);
    // SAFETY: the physical device supports Vulkan 1.3, whose core includes these features
    // on lavapipe and every desktop driver (gongbi checks them again).
    let device = unsafe { instance.create_device(physical_device, &info, None) }
        .map_err(vk_err("vkCreateDevice"))?;
    // SAFETY: family `family`, queue 0 was created above.
    let queue = unsafe { device.get_device_queue(family, 0) };
    features12.p_next = std::ptr::null_mut();
    features13.p_next = std::ptr::null_mut();
    Ok(MadeDevice { physical_device, device, queue_family: family, queue, features12, features13 })
}

impl Host {
    pub fn gongbi_context(&self) -> gongbi::Result<Context> {
        let handles = HostVulkan {
            entry: self.entry.clone(),
            instance: self.instance.clone(),
            instance_api_version: REQUIRED_API_VERSION,
            physical_device: self.physical_device,
            device: self.device.clone(),
            enabled_features12: &self.features12,
            enabled_features13: &self.features13,
            queue_family: self.queue_family,
            queue: self.queue,
        };
        // SAFETY: every handle is the host's own and live, created from one another with the
        // features `features12`/`features13` record; the host destroys its device only after
        // gongbi's context (see `Drop`, and the callers' drop order); this host is
        // single-threaded, so the queue is never used concurrently.
        unsafe { Context::from_raw(handles) }
    }

    /// A host-visible, coherent buffer of `size` bytes that copies write into.
    fn readback_buffer(&self, size: u64) -> HostResult<(vk::Buffer, vk::DeviceMemory)> {
        let device = &self.device;
        // SAFETY: plain object creation on the host's device; the caller destroys both.
        unsafe {
            let info = vk::BufferCreateInfo::default()
                .size(size)
                .usage(vk::BufferUsageFlags::TRANSFER_DST);
            let buffer = device.create_buffer(&info, None).map_err(vk_err("vkCreateBuffer"))?;
            let requirements = device.get_buffer_memory_requirements(buffer);
            let alloc = vk::MemoryAllocateInfo::default()
                .allocation_size(requirements.size)
                .memory_type_index(self.memory_type(
                    requirements.memory_type_bits,
                    vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT,
                )?);
            let memory =
                device.allocate_memory(&alloc, None).map_err(vk_err("vkAllocateMemory"))?;
            device.bind_buffer_memory(buffer, memory, 0).map_err(vk_err("vkBindBufferMemory"))?;
            Ok((buffer, memory))
        }
    }

    /// A frame slot's primary command buffer from `pool` and its fence, signalled (the first
    /// wait returns at once).
    fn commands(&self, pool: vk::CommandPool) -> HostResult<(vk::CommandBuffer, vk::Fence)> {
        let device = &self.device;
        // SAFETY: plain object creation on the host's device; the pool and the caller own them.
        unsafe {
            let allocate = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let cmd = device
                .allocate_command_buffers(&allocate)
                .map_err(vk_err("vkAllocateCommandBuffers"))?[0];
            let info = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
            let fence = device.create_fence(&info, None).map_err(vk_err("vkCreateFence"))?;
            Ok((cmd, fence))
        }
    }

    fn memory_type(&self, bits: u32, flags: vk::MemoryPropertyFlags) -> HostResult<u32> {
        // SAFETY: a query of the host's physical device.
        let properties =
            unsafe { self.instance.get_physical_device_memory_properties(self.physical_device) };
        (0..properties.memory_type_count)
            .find(|&i| {
                bits & (1 << i) != 0
                    && properties.memory_types[i as usize].property_flags.contains(flags)
            })
            .ok_or_else(|| format!("no memory type with {flags:?}"))
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        // SAFETY: the host's own objects, destroyed after everything made from them (the
        // frames and gongbi's context are dropped before the host).
        unsafe {
            let _ = self.device.device_wait_idle();
            self.device.destroy_device(None);
            if let Some((loader, messenger)) = &self.debug {
                loader.destroy_debug_utils_messenger(*messenger, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

/// One frame slot: the host's target image, readback buffer, command buffer and fence.
struct Slot {
    image: vk::Image,
    image_memory: vk::DeviceMemory,
    view: vk::ImageView,
    readback: vk::Buffer,
    readback_memory: vk::DeviceMemory,
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
    /// The gongbi frame last recorded in this slot.
    frame: Option<FrameId>,
}

/// The host's frame loop: [`FRAMES_IN_FLIGHT`] slots, a command pool.
pub struct Frames {
    device: ash::Device,
    queue: vk::Queue,
    pool: vk::CommandPool,
    slots: Vec<Slot>,
    extent: vk::Extent2D,
    next: usize,
}

impl Frames {
    /// Creates the slots for targets of `extent`.
    pub fn new(host: &Host, extent: vk::Extent2D) -> HostResult<Frames> {
        let device = host.device.clone();
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(host.queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: a valid create info.
        let pool = unsafe { device.create_command_pool(&pool_info, None) }
            .map_err(vk_err("vkCreateCommandPool"))?;
        let mut frames = Frames {
            device: device.clone(),
            queue: host.queue,
            pool,
            slots: Vec::new(),
            extent,
            next: 0,
        };
        for _ in 0..FRAMES_IN_FLIGHT {
            let slot = frames.create_slot(host)?;
            frames.slots.push(slot);
        }
        Ok(frames)
    }

    fn create_slot(&self, host: &Host) -> HostResult<Slot> {
        let device = &self.device;
        let vk::Extent2D { width, height } = self.extent;
        // SAFETY: plain object creation on the host's device; on failure the program ends
        // and `Frames::drop` destroys what was made (null handles are ignored).
        unsafe {
            let image_info = vk::ImageCreateInfo::default()
                .image_type(vk::ImageType::TYPE_2D)
                .format(TARGET_FORMAT)
                .extent(vk::Extent3D { width, height, depth: 1 })
                .mip_levels(1)
                .array_layers(1)
                .samples(vk::SampleCountFlags::TYPE_1)
                .tiling(vk::ImageTiling::OPTIMAL)
                .usage(vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC)
                .initial_layout(vk::ImageLayout::UNDEFINED);
            let image = device.create_image(&image_info, None).map_err(vk_err("vkCreateImage"))?;
            let requirements = device.get_image_memory_requirements(image);
            let alloc = vk::MemoryAllocateInfo::default()
                .allocation_size(requirements.size)
                .memory_type_index(host.memory_type(
                    requirements.memory_type_bits,
                    vk::MemoryPropertyFlags::DEVICE_LOCAL,
                )?);
            let image_memory =
                device.allocate_memory(&alloc, None).map_err(vk_err("vkAllocateMemory"))?;
            device
                .bind_image_memory(image, image_memory, 0)
                .map_err(vk_err("vkBindImageMemory"))?;
            let view_info = vk::ImageViewCreateInfo::default()
                .image(image)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(TARGET_FORMAT)
                .subresource_range(color_range());
            let view =
                device.create_image_view(&view_info, None).map_err(vk_err("vkCreateImageView"))?;
            let size = width as u64 * height as u64 * 4;
            let (readback, readback_memory) = host.readback_buffer(size)?;
            let (cmd, fence) = host.commands(self.pool)?;
            Ok(Slot {
                image,
                image_memory,
                view,
                readback,
                readback_memory,
                cmd,
                fence,
                frame: None,
            })
        }
    }

    /// Runs one frame in the next slot: waits for the slot's previous frame, has gongbi record
    /// into the slot's command buffer and image, records the host's copy into the readback
    /// buffer after it, and submits. Returns gongbi's frame number.
    pub fn frame(&mut self, renderer: &mut Renderer, camera: &Camera) -> HostResult<FrameId> {
        let slot = &mut self.slots[self.next];
        self.next = (self.next + 1) % FRAMES_IN_FLIGHT;
        let device = &self.device;
        let vk::Extent2D { width, height } = self.extent;
        // SAFETY: the slot's objects are the host's; the fence wait makes the slot's previous
        // frame (FRAMES_IN_FLIGHT frames ago) finished before its command buffer is reset and
        // before gongbi records the next frame, as `Renderer::record` requires.
        unsafe {
            begin_slot(device, slot.cmd, slot.fence)?;
            let target = gongbi::Target {
                image: slot.image,
                view: slot.view,
                extent: self.extent,
                format: TARGET_FORMAT,
                layout_before: vk::ImageLayout::UNDEFINED,
                layout_after: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                depth: None,
            };
            let recorded = renderer.record(slot.cmd, &target, camera);
            let frame = match recorded {
                Ok(frame) => frame,
                Err(e) => {
                    // Leave the command buffer unsubmitted; it is reset next time.
                    let _ = device.end_command_buffer(slot.cmd);
                    return Err(format!("gongbi: {e}"));
                }
            };
            // The host's own pass: gongbi left the image in TRANSFER_SRC_OPTIMAL with its
            // writes available to all later commands; copy it out.
            let region = vk::BufferImageCopy::default()
                .image_subresource(
                    vk::ImageSubresourceLayers::default()
                        .aspect_mask(vk::ImageAspectFlags::COLOR)
                        .layer_count(1),
                )
                .image_extent(vk::Extent3D { width, height, depth: 1 });
            device.cmd_copy_image_to_buffer(
                slot.cmd,
                slot.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                slot.readback,
                &[region],
            );
            submit_slot(device, self.queue, slot.cmd, slot.fence)?;
            slot.frame = Some(frame);
            Ok(frame)
        }
    }

    /// Waits for every slot, then returns the pixels of gongbi frame `frame` (still in its
    /// slot's readback buffer), tightly packed RGBA8 rows.
    pub fn pixels(&self, frame: FrameId) -> HostResult<image::RgbaImage> {
        self.wait()?;
        let slot = self
            .slots
            .iter()
            .find(|s| s.frame == Some(frame))
            .ok_or("that frame's slot has been reused")?;
        let vk::Extent2D { width, height } = self.extent;
        let size = width as usize * height as usize * 4;
        // SAFETY: host-visible, coherent memory of at least `size` bytes; the frame's fence
        // has signalled and its barrier made the copy visible to the host.
        let bytes = unsafe {
            let mapped = self
                .device
                .map_memory(slot.readback_memory, 0, size as u64, vk::MemoryMapFlags::empty())
                .map_err(vk_err("vkMapMemory"))?;
            let bytes = std::slice::from_raw_parts(mapped as *const u8, size).to_vec();
            self.device.unmap_memory(slot.readback_memory);
            bytes
        };
        image::RgbaImage::from_raw(width, height, bytes).ok_or_else(|| "readback size".into())
    }

    /// Waits for every slot's last frame.
    pub fn wait(&self) -> HostResult<()> {
        let fences: Vec<_> = self.slots.iter().map(|s| s.fence).collect();
        // SAFETY: the host's fences.
        unsafe { self.device.wait_for_fences(&fences, true, u64::MAX) }
            .map_err(vk_err("vkWaitForFences"))
    }
}

impl Drop for Frames {
    fn drop(&mut self) {
        let _ = self.wait();
        // SAFETY: the host's objects, idle after the wait; null handles are ignored.
        unsafe {
            for slot in self.slots.drain(..) {
                self.device.destroy_fence(slot.fence, None);
                self.device.destroy_buffer(slot.readback, None);
                self.device.free_memory(slot.readback_memory, None);
                self.device.destroy_image_view(slot.view, None);
                self.device.destroy_image(slot.image, None);
                self.device.free_memory(slot.image_memory, None);
            }
            self.device.destroy_command_pool(self.pool, None);
        }
    }
}

/// Waits for a frame slot's previous frame (its fence), then resets and begins its command
/// buffer for one submission.
///
/// # Safety
/// `cmd` and `fence` are the slot's, of `device`; `cmd` is not recording.
unsafe fn begin_slot(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
) -> HostResult<()> {
    // SAFETY: the caller's contract; the wait makes the command buffer idle before its reset.
    unsafe {
        device.wait_for_fences(&[fence], true, u64::MAX).map_err(vk_err("vkWaitForFences"))?;
        device
            .reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty())
            .map_err(vk_err("vkResetCommandBuffer"))?;
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        device.begin_command_buffer(cmd, &begin).map_err(vk_err("vkBeginCommandBuffer"))
    }
}

/// Makes a frame slot's copies visible to the host, ends its command buffer and submits it,
/// signalling its fence.
///
/// # Safety
/// `cmd` is recording, begun by [`begin_slot`]; `queue` is the host's, not in use elsewhere.
unsafe fn submit_slot(
    device: &ash::Device,
    queue: vk::Queue,
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
) -> HostResult<()> {
    // SAFETY: the caller's contract.
    unsafe {
        let to_host = vk::MemoryBarrier2::default()
            .src_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
            .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
            .dst_stage_mask(vk::PipelineStageFlags2::HOST)
            .dst_access_mask(vk::AccessFlags2::HOST_READ);
        let dependency =
            vk::DependencyInfo::default().memory_barriers(std::slice::from_ref(&to_host));
        device.cmd_pipeline_barrier2(cmd, &dependency);
        device.end_command_buffer(cmd).map_err(vk_err("vkEndCommandBuffer"))?;
        device.reset_fences(&[fence]).map_err(vk_err("vkResetFences"))?;
        let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
        let submit = vk::SubmitInfo2::default().command_buffer_infos(&buffers);
        device.queue_submit2(queue, &[submit], fence).map_err(vk_err("vkQueueSubmit2"))
    }
}

fn color_range() -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange::default()
        .aspect_mask(vk::ImageAspectFlags::COLOR)
        .level_count(1)
        .layer_count(1)
}

/// The scene the example draws, and a camera that frames it.
pub fn scene_and_camera(extent: vk::Extent2D) -> HostResult<(Scene, Camera)> {
    let (scene, _report) = gongbi::default_scene::load().map_err(|e| e.to_string())?;
    let bounds = scene.bounds().ok_or("the scene has no vertices")?;
    let camera = Camera::framing(&bounds, extent.width as f32 / extent.height as f32);
    Ok((scene, camera))
}

/// A small extra mesh (a cube beside the scene) for the add/remove step.
pub fn extra_mesh(scene: &Scene) -> HostResult<gongbi::scene::Mesh> {
    let bounds = scene.bounds().ok_or("the scene has no vertices")?;
    let size = bounds.diagonal() * 0.1;
    let corner = bounds.max - Vec3::splat(size);
    let cube = gongbi::shapes::cuboid(corner, corner + Vec3::splat(size));
    gongbi::shapes::mesh("extra cube", &cube, 0).map_err(|e| e.to_string())
}

/// Renders `frames` frames in `style` through the host's loop — adding a mesh before frame 1
/// and removing it before frame 2 — and returns the last frame's pixels and its GPU times.
pub fn run(
    host: &Host,
    extent: vk::Extent2D,
    frames: usize,
    style: &Style,
) -> HostResult<(image::RgbaImage, Option<gongbi::renderer::PassTimings>)> {
    let ctx = Arc::new(host.gongbi_context().map_err(|e| e.to_string())?);
    let (scene, camera) = scene_and_camera(extent)?;
    let desc = RendererDesc {
        extent,
        target_format: TARGET_FORMAT,
        style: style.clone(),
        frames_in_flight: FRAMES_IN_FLIGHT as u32,
    };
    let mut renderer = Renderer::new(ctx.clone(), &desc).map_err(|e| e.to_string())?;
    renderer.set_scene(&scene).map_err(|e| e.to_string())?;
    let mut frame_loop = Frames::new(host, extent)?;
    let extra = extra_mesh(&scene)?;
    let mut added = None;
    let mut last = None;
    for k in 0..frames {
        if k == 1 {
            added = Some(renderer.add_mesh(&extra).map_err(|e| e.to_string())?);
        }
        if k == 2 {
            if let Some(id) = added.take() {
                renderer.remove_mesh(id).map_err(|e| e.to_string())?;
            }
        }
        last = Some(frame_loop.frame(&mut renderer, &camera)?);
    }
    let last = last.ok_or("no frames")?;
    let pixels = frame_loop.pixels(last)?;
    let timings = renderer.timings_of(last).map_err(|e| e.to_string())?;
    // gongbi first (it destroys only its own objects), then the host's frame objects; the
    // host's device and instance go when `host` does.
    drop(renderer);
    drop(ctx);
    drop(frame_loop);
    Ok((pixels, timings))
}

/// The host's own shaders (`examples/shaders/`, compiled by `build.rs`).
mod host_shaders {
    include!(concat!(env!("OUT_DIR"), "/example_shaders.rs"));
}

/// How the host's depth frame runs (`--host-depth`): the host's depth format and convention,
/// and whether gongbi writes its depth back.
#[derive(Clone, Copy, Debug)]
pub struct DepthOptions {
    /// The host's depth format.
    pub format: vk::Format,
    /// Reversed depth (1 near, 0 far) with an infinite far plane, instead of gongbi's own.
    pub reversed: bool,
    /// gongbi writes its depth back ([`gongbi::HostDepth::write`]).
    pub write: bool,
}

/// What one host-depth frame shows, read back from the host's images: its picture and depth
/// after its first pass (the box on its ground), and after the whole frame (gongbi's objects,
/// then the host's plate behind them); the depths as 0..1 values.
pub struct DepthFrame {
    /// The host's picture before gongbi.
    pub before: image::RgbaImage,
    /// The host's depth before gongbi.
    pub depth_before: Vec<f32>,
    /// The depth after gongbi, before the host's plate: gongbi's written back where its
    /// objects show.
    pub depth_gongbi: Vec<f32>,
    /// The picture at the end.
    pub after: image::RgbaImage,
    /// The depth at the end.
    pub depth_after: Vec<f32>,
    /// The host's world → clip matrix.
    pub view_proj: glam::Mat4,
}

/// The host's colours: its ground, its box, the plate it draws after gongbi.
pub const HOST_GROUND: [f32; 3] = [0.1, 0.12, 0.16];
/// The box's colour (its faces shade it).
pub const HOST_BOX: [f32; 3] = [0.2, 0.45, 0.9];
/// The plate's colour (its faces shade it).
pub const HOST_PLATE: [f32; 3] = [0.85, 0.1, 0.75];

/// The host's projection for `camera`: gongbi's own, or the same lens reversed and infinite.
pub fn host_proj(camera: &Camera, aspect: f32, reversed: bool) -> glam::Mat4 {
    if reversed {
        glam::camera::rh::proj::vulkan::perspective_infinite_reverse(
            camera.fov_y_deg.to_radians(),
            aspect,
            camera.near,
        )
    } else {
        camera.proj(aspect)
    }
}

/// The host's box through the middle of the scene, and its plate behind the scene, as world
/// matrices of the unit cube.
pub fn host_boxes(scene: &Scene, camera: &Camera) -> HostResult<(glam::Mat4, glam::Mat4)> {
    use glam::{Mat4, Quat};
    let bounds = scene.bounds().ok_or("the scene has no vertices")?;
    let centre = bounds.center();
    let radius = bounds.diagonal() * 0.5;
    let cube =
        Mat4::from_translation(centre + Vec3::new(radius * 0.16, radius * 0.12, -radius * 0.05))
            * Mat4::from_quat(Quat::from_rotation_y(0.6) * Quat::from_rotation_x(0.3))
            * Mat4::from_scale(Vec3::splat(radius * 0.2));
    // The plate: a band across the view, behind the scene.
    let world_from_view = camera.view().inverse();
    let centre_in_view = camera.view().transform_point3(centre);
    let plate = world_from_view
        * Mat4::from_translation(centre_in_view - Vec3::new(0.0, radius * 0.1, radius * 1.1))
        * Mat4::from_scale(Vec3::new(radius * 1.6, radius * 0.15, radius * 0.05));
    Ok((cube, plate))
}

/// The aspects of a depth image of `format`.
fn depth_aspects(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D24_UNORM_S8_UINT | vk::Format::D32_SFLOAT_S8_UINT => {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        }
        _ => vk::ImageAspectFlags::DEPTH,
    }
}

/// The host's box pipeline: its shaders, one colour target and the depth test of its
/// convention.
struct BoxPipeline {
    device: ash::Device,
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
}

impl BoxPipeline {
    fn new(device: &ash::Device, format: vk::Format, reversed: bool) -> HostResult<BoxPipeline> {
        // SAFETY: plain object creation on the host's device; destroyed by Drop (the modules
        // right after the pipeline is made).
        unsafe {
            let push = [vk::PushConstantRange::default()
                .stage_flags(vk::ShaderStageFlags::VERTEX)
                .size(80)];
            let info = vk::PipelineLayoutCreateInfo::default().push_constant_ranges(&push);
            let layout = device
                .create_pipeline_layout(&info, None)
                .map_err(vk_err("vkCreatePipelineLayout"))?;
            let mut made =
                BoxPipeline { device: device.clone(), layout, pipeline: vk::Pipeline::null() };
            let module = |code: &[u8]| {
                let words = ash::util::read_spv(&mut std::io::Cursor::new(code))
                    .map_err(|e| format!("SPIR-V: {e}"))?;
                let info = vk::ShaderModuleCreateInfo::default().code(&words);
                device.create_shader_module(&info, None).map_err(vk_err("vkCreateShaderModule"))
            };
            let vertex = module(host_shaders::HOST_BOX_VERT)?;
            let fragment = module(host_shaders::HOST_BOX_FRAG)?;
            let stages = [
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(vk::ShaderStageFlags::VERTEX)
                    .module(vertex)
                    .name(c"main"),
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(vk::ShaderStageFlags::FRAGMENT)
                    .module(fragment)
                    .name(c"main"),
            ];
            let vertex_input = vk::PipelineVertexInputStateCreateInfo::default();
            let assembly = vk::PipelineInputAssemblyStateCreateInfo::default()
                .topology(vk::PrimitiveTopology::TRIANGLE_LIST);
            let viewport =
                vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
            let raster = vk::PipelineRasterizationStateCreateInfo::default()
                .polygon_mode(vk::PolygonMode::FILL)
                .cull_mode(vk::CullModeFlags::NONE)
                .line_width(1.0);
            let multisample = vk::PipelineMultisampleStateCreateInfo::default()
                .rasterization_samples(vk::SampleCountFlags::TYPE_1);
            let depth = vk::PipelineDepthStencilStateCreateInfo::default()
                .depth_test_enable(true)
                .depth_write_enable(true)
                .depth_compare_op(if reversed {
                    vk::CompareOp::GREATER
                } else {
                    vk::CompareOp::LESS
                });
            let blend = [vk::PipelineColorBlendAttachmentState::default()
                .color_write_mask(vk::ColorComponentFlags::RGBA)];
            let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend);
            let dynamic = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
            let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic);
            let formats = [TARGET_FORMAT];
            let mut rendering = vk::PipelineRenderingCreateInfo::default()
                .color_attachment_formats(&formats)
                .depth_attachment_format(format);
            let info = vk::GraphicsPipelineCreateInfo::default()
                .stages(&stages)
                .vertex_input_state(&vertex_input)
                .input_assembly_state(&assembly)
                .viewport_state(&viewport)
                .rasterization_state(&raster)
                .multisample_state(&multisample)
                .depth_stencil_state(&depth)
                .color_blend_state(&blend)
                .dynamic_state(&dynamic)
                .layout(layout)
                .push_next(&mut rendering);
            let pipeline =
                device.create_graphics_pipelines(vk::PipelineCache::null(), &[info], None);
            device.destroy_shader_module(vertex, None);
            device.destroy_shader_module(fragment, None);
            made.pipeline =
                pipeline.map_err(|(_, e)| format!("vkCreateGraphicsPipelines failed: {e:?}"))?[0];
            Ok(made)
        }
    }

    /// Draws the unit cube under `clip_from_box` in `color`, inside a rendering of `extent`.
    ///
    /// # Safety
    /// `cmd` is recording, inside a rendering this pipeline's formats fit.
    unsafe fn draw(
        &self,
        cmd: vk::CommandBuffer,
        extent: vk::Extent2D,
        clip_from_box: glam::Mat4,
        color: [f32; 3],
    ) {
        let mut push = [0f32; 20];
        push[..16].copy_from_slice(&clip_from_box.to_cols_array());
        push[16..19].copy_from_slice(&color);
        let bytes: Vec<u8> = push.iter().flat_map(|f| f.to_le_bytes()).collect();
        let d = &self.device;
        // SAFETY: the caller's contract.
        unsafe {
            d.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, self.pipeline);
            let viewport = vk::Viewport {
                width: extent.width as f32,
                height: extent.height as f32,
                max_depth: 1.0,
                ..Default::default()
            };
            d.cmd_set_viewport(cmd, 0, &[viewport]);
            d.cmd_set_scissor(cmd, 0, &[vk::Rect2D { extent, ..Default::default() }]);
            d.cmd_push_constants(cmd, self.layout, vk::ShaderStageFlags::VERTEX, 0, &bytes);
            d.cmd_draw(cmd, 36, 1, 0, 0);
        }
    }
}

impl Drop for BoxPipeline {
    fn drop(&mut self) {
        // SAFETY: the host's objects, idle (the frame loop waits for its fences first).
        unsafe {
            self.device.destroy_pipeline(self.pipeline, None);
            self.device.destroy_pipeline_layout(self.layout, None);
        }
    }
}

/// One slot of the host-depth loop: a colour and a depth image of the host's, a readback
/// buffer for five pictures (colour and depth before gongbi, the depth after it, colour and
/// depth at the end), a command buffer and a fence.
struct DepthSlot {
    images: [(vk::Image, vk::DeviceMemory); 2],
    views: [vk::ImageView; 2],
    readback: vk::Buffer,
    readback_memory: vk::DeviceMemory,
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
}

/// The host-depth frame loop: [`FRAMES_IN_FLIGHT`] slots; per frame the host draws its box
/// into its colour and depth, gongbi records into both, and the host draws its plate after.
struct DepthFrames {
    device: ash::Device,
    queue: vk::Queue,
    pool: vk::CommandPool,
    slots: Vec<DepthSlot>,
    extent: vk::Extent2D,
    options: DepthOptions,
    pipeline: BoxPipeline,
}

impl DepthFrames {
    fn new(host: &Host, extent: vk::Extent2D, options: DepthOptions) -> HostResult<DepthFrames> {
        let device = host.device.clone();
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(host.queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // SAFETY: a valid create info.
        let pool = unsafe { device.create_command_pool(&pool_info, None) }
            .map_err(vk_err("vkCreateCommandPool"))?;
        let pipeline = BoxPipeline::new(&device, options.format, options.reversed)?;
        let mut frames = DepthFrames {
            device: device.clone(),
            queue: host.queue,
            pool,
            slots: Vec::new(),
            extent,
            options,
            pipeline,
        };
        for _ in 0..FRAMES_IN_FLIGHT {
            let slot = frames.create_slot(host)?;
            frames.slots.push(slot);
        }
        Ok(frames)
    }

    fn create_slot(&self, host: &Host) -> HostResult<DepthSlot> {
        let device = &self.device;
        let vk::Extent2D { width, height } = self.extent;
        let format = self.options.format;
        let image = |format: vk::Format, usage: vk::ImageUsageFlags, aspect| -> HostResult<_> {
            // SAFETY: plain object creation on the host's device; `Drop` destroys it.
            unsafe {
                let info = vk::ImageCreateInfo::default()
                    .image_type(vk::ImageType::TYPE_2D)
                    .format(format)
                    .extent(vk::Extent3D { width, height, depth: 1 })
                    .mip_levels(1)
                    .array_layers(1)
                    .samples(vk::SampleCountFlags::TYPE_1)
                    .tiling(vk::ImageTiling::OPTIMAL)
                    .usage(usage)
                    .initial_layout(vk::ImageLayout::UNDEFINED);
                let image = device.create_image(&info, None).map_err(vk_err("vkCreateImage"))?;
                let requirements = device.get_image_memory_requirements(image);
                let alloc = vk::MemoryAllocateInfo::default()
                    .allocation_size(requirements.size)
                    .memory_type_index(host.memory_type(
                        requirements.memory_type_bits,
                        vk::MemoryPropertyFlags::DEVICE_LOCAL,
                    )?);
                let memory =
                    device.allocate_memory(&alloc, None).map_err(vk_err("vkAllocateMemory"))?;
                device.bind_image_memory(image, memory, 0).map_err(vk_err("vkBindImageMemory"))?;
                let range = vk::ImageSubresourceRange::default()
                    .aspect_mask(aspect)
                    .level_count(1)
                    .layer_count(1);
                let info = vk::ImageViewCreateInfo::default()
                    .image(image)
                    .view_type(vk::ImageViewType::TYPE_2D)
                    .format(format)
                    .subresource_range(range);
                let view =
                    device.create_image_view(&info, None).map_err(vk_err("vkCreateImageView"))?;
                Ok(((image, memory), view))
            }
        };
        let color = image(
            TARGET_FORMAT,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            vk::ImageAspectFlags::COLOR,
        )?;
        // gongbi samples the depth (and writes it back as an attachment).
        let depth = image(
            format,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
                | vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_SRC,
            vk::ImageAspectFlags::DEPTH,
        )?;
        let (readback, readback_memory) =
            host.readback_buffer(width as u64 * height as u64 * 4 * 5)?;
        let (cmd, fence) = host.commands(self.pool)?;
        Ok(DepthSlot {
            images: [color.0, depth.0],
            views: [color.1, depth.1],
            readback,
            readback_memory,
            cmd,
            fence,
        })
    }

    /// Records and submits one frame in slot `k mod FRAMES_IN_FLIGHT`.
    fn frame(
        &mut self,
        k: usize,
        renderer: &mut Renderer,
        camera: &Camera,
        boxes: (glam::Mat4, glam::Mat4),
        view_proj: glam::Mat4,
    ) -> HostResult<()> {
        let slot = &self.slots[k % FRAMES_IN_FLIGHT];
        let device = &self.device;
        let extent = self.extent;
        let vk::Extent2D { width, height } = extent;
        let options = self.options;
        let [(color, _), (depth, _)] = slot.images;
        let [color_view, depth_view] = slot.views;
        let all = |aspect| {
            vk::ImageSubresourceRange::default().aspect_mask(aspect).level_count(1).layer_count(1)
        };
        let (color_range, depth_range) =
            (all(vk::ImageAspectFlags::COLOR), all(depth_aspects(options.format)));
        let attachment = vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL;
        let depth_attachment = vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        let barrier = |image, range, from, to| {
            vk::ImageMemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
                .src_access_mask(vk::AccessFlags2::MEMORY_READ | vk::AccessFlags2::MEMORY_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
                .dst_access_mask(vk::AccessFlags2::MEMORY_READ | vk::AccessFlags2::MEMORY_WRITE)
                .old_layout(from)
                .new_layout(to)
                .image(image)
                .subresource_range(range)
        };
        let copy_out = |offset: u64, image, aspect, layout| {
            let region = vk::BufferImageCopy::default()
                .buffer_offset(offset)
                .image_subresource(
                    vk::ImageSubresourceLayers::default().aspect_mask(aspect).layer_count(1),
                )
                .image_extent(vk::Extent3D { width, height, depth: 1 });
            // SAFETY: recording `slot.cmd`; the host's buffer holds five pictures.
            unsafe {
                device.cmd_copy_image_to_buffer(slot.cmd, image, layout, slot.readback, &[region])
            };
        };
        let picture = width as u64 * height as u64 * 4;
        let src = vk::ImageLayout::TRANSFER_SRC_OPTIMAL;
        // SAFETY: the slot's objects are the host's; the fence wait makes the slot's previous
        // frame finished before its command buffer is reset and before gongbi records the
        // next frame, as `Renderer::record` requires.
        unsafe {
            begin_slot(device, slot.cmd, slot.fence)?;
            let barriers = |list: &[vk::ImageMemoryBarrier2<'_>]| {
                let dependency = vk::DependencyInfo::default().image_memory_barriers(list);
                device.cmd_pipeline_barrier2(slot.cmd, &dependency);
            };
            let undefined = vk::ImageLayout::UNDEFINED;
            barriers(&[
                barrier(color, color_range, undefined, attachment),
                barrier(depth, depth_range, undefined, depth_attachment),
            ]);
            // The host's first pass: its ground and its box, in its own depth convention.
            let far = if options.reversed { 0.0 } else { 1.0 };
            let rendering = |load: vk::AttachmentLoadOp| {
                let color = vk::RenderingAttachmentInfo::default()
                    .image_view(color_view)
                    .image_layout(attachment)
                    .load_op(load)
                    .store_op(vk::AttachmentStoreOp::STORE)
                    .clear_value(vk::ClearValue {
                        color: vk::ClearColorValue {
                            float32: [HOST_GROUND[0], HOST_GROUND[1], HOST_GROUND[2], 1.0],
                        },
                    });
                let depth = vk::RenderingAttachmentInfo::default()
                    .image_view(depth_view)
                    .image_layout(depth_attachment)
                    .load_op(load)
                    .store_op(vk::AttachmentStoreOp::STORE)
                    .clear_value(vk::ClearValue {
                        depth_stencil: vk::ClearDepthStencilValue { depth: far, stencil: 0 },
                    });
                (color, depth)
            };
            // One host pass: a box (the unit cube under `world`) in `colour`.
            let host_pass = |load, world: glam::Mat4, colour| {
                let (color_info, depth_info) = rendering(load);
                let info = vk::RenderingInfo::default()
                    .render_area(vk::Rect2D { extent, ..Default::default() })
                    .layer_count(1)
                    .color_attachments(std::slice::from_ref(&color_info))
                    .depth_attachment(&depth_info);
                device.cmd_begin_rendering(slot.cmd, &info);
                self.pipeline.draw(slot.cmd, extent, view_proj * world, colour);
                device.cmd_end_rendering(slot.cmd);
            };
            // Copies of the colour (at picture `color_at`, if any) and the depth (at picture
            // `depth_at`) into the readback buffer, the images back to attachments after.
            let snapshot = |color_at: Option<u64>, depth_at: u64| {
                let mut images = vec![(depth, depth_range, depth_attachment)];
                if color_at.is_some() {
                    images.push((color, color_range, attachment));
                }
                let to = |from: Option<vk::ImageLayout>, to: Option<vk::ImageLayout>| -> Vec<_> {
                    images
                        .iter()
                        .map(|&(i, r, l)| barrier(i, r, from.unwrap_or(l), to.unwrap_or(l)))
                        .collect()
                };
                barriers(&to(None, Some(src)));
                if let Some(at) = color_at {
                    copy_out(at * picture, color, vk::ImageAspectFlags::COLOR, src);
                }
                copy_out(depth_at * picture, depth, vk::ImageAspectFlags::DEPTH, src);
                barriers(&to(Some(src), None));
            };
            host_pass(vk::AttachmentLoadOp::CLEAR, boxes.0, HOST_BOX);
            // What the host had before gongbi.
            snapshot(Some(0), 1);
            // gongbi, into the host's colour over its pixels, tested against its depth.
            let target = gongbi::Target {
                image: color,
                view: color_view,
                extent,
                format: TARGET_FORMAT,
                layout_before: attachment,
                layout_after: attachment,
                depth: Some(gongbi::HostDepth {
                    image: depth,
                    view: depth_view,
                    format: options.format,
                    layout_before: depth_attachment,
                    layout_after: depth_attachment,
                    view_proj,
                    write: options.write,
                }),
            };
            if let Err(e) = renderer.record(slot.cmd, &target, camera) {
                let _ = device.end_command_buffer(slot.cmd);
                return Err(format!("gongbi: {e}"));
            }
            // The depth after gongbi.
            snapshot(None, 4);
            // The host's second pass: its plate behind the scene, tested against the depth
            // gongbi wrote back; then the end of the frame.
            host_pass(vk::AttachmentLoadOp::LOAD, boxes.1, HOST_PLATE);
            snapshot(Some(2), 3);
            submit_slot(device, self.queue, slot.cmd, slot.fence)?;
        }
        Ok(())
    }

    /// Waits for every slot, then reads slot `k mod FRAMES_IN_FLIGHT`'s five pictures.
    fn read(&self, k: usize, view_proj: glam::Mat4) -> HostResult<DepthFrame> {
        let fences: Vec<_> = self.slots.iter().map(|s| s.fence).collect();
        // SAFETY: the host's fences.
        unsafe { self.device.wait_for_fences(&fences, true, u64::MAX) }
            .map_err(vk_err("vkWaitForFences"))?;
        let slot = &self.slots[k % FRAMES_IN_FLIGHT];
        let vk::Extent2D { width, height } = self.extent;
        let picture = width as usize * height as usize * 4;
        // SAFETY: host-visible, coherent memory of five pictures; the frame's fence has
        // signalled and its barrier made the copies visible to the host.
        let bytes = unsafe {
            let size = 5 * picture as u64;
            let mapped = self
                .device
                .map_memory(slot.readback_memory, 0, size, vk::MemoryMapFlags::empty())
                .map_err(vk_err("vkMapMemory"))?;
            let bytes = std::slice::from_raw_parts(mapped as *const u8, 5 * picture).to_vec();
            self.device.unmap_memory(slot.readback_memory);
            bytes
        };
        let format = self.options.format;
        let depths = |bytes: &[u8]| -> Vec<f32> {
            bytes
                .chunks_exact(4)
                .map(|b| {
                    let word = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
                    match format {
                        // 24 bits of depth in the low bits of a 32-bit word.
                        vk::Format::D24_UNORM_S8_UINT | vk::Format::X8_D24_UNORM_PACK32 => {
                            (word & 0xFF_FFFF) as f32 / 16_777_215.0
                        }
                        _ => f32::from_bits(word),
                    }
                })
                .collect()
        };
        let image = |bytes: &[u8]| {
            image::RgbaImage::from_raw(width, height, bytes.to_vec()).ok_or("readback size")
        };
        Ok(DepthFrame {
            before: image(&bytes[..picture])?,
            depth_before: depths(&bytes[picture..2 * picture]),
            after: image(&bytes[2 * picture..3 * picture])?,
            depth_gongbi: depths(&bytes[4 * picture..]),
            depth_after: depths(&bytes[3 * picture..4 * picture]),
            view_proj,
        })
    }
}

impl Drop for DepthFrames {
    fn drop(&mut self) {
        let fences: Vec<_> = self.slots.iter().map(|s| s.fence).collect();
        // SAFETY: the host's objects, idle after the wait; null handles are ignored.
        unsafe {
            let _ = self.device.wait_for_fences(&fences, true, u64::MAX);
            for slot in self.slots.drain(..) {
                self.device.destroy_fence(slot.fence, None);
                self.device.destroy_buffer(slot.readback, None);
                self.device.free_memory(slot.readback_memory, None);
                for (view, (image, memory)) in slot.views.iter().zip(slot.images) {
                    self.device.destroy_image_view(*view, None);
                    self.device.destroy_image(image, None);
                    self.device.free_memory(memory, None);
                }
            }
            self.device.destroy_command_pool(self.pool, None);
        }
    }
}

/// Runs `frames` frames of the host's depth loop in `style` (its ground `host`: the host's
/// pixels show): per frame the host draws its box through the scene into its own colour and
/// depth, gongbi records into both, and the host draws its plate behind the scene. Returns
/// the last frame's pictures.
pub fn run_with_depth(
    host: &Host,
    extent: vk::Extent2D,
    frames: usize,
    style: &Style,
    options: DepthOptions,
) -> HostResult<DepthFrame> {
    let ctx = Arc::new(host.gongbi_context().map_err(|e| e.to_string())?);
    let (scene, camera) = scene_and_camera(extent)?;
    let style = Style { background: gongbi::style::Background::Host, ..style.clone() };
    let desc = RendererDesc {
        extent,
        target_format: TARGET_FORMAT,
        style,
        frames_in_flight: FRAMES_IN_FLIGHT as u32,
    };
    let mut renderer = Renderer::new(ctx.clone(), &desc).map_err(|e| e.to_string())?;
    renderer.set_scene(&scene).map_err(|e| e.to_string())?;
    let aspect = extent.width as f32 / extent.height as f32;
    let view_proj = host_proj(&camera, aspect, options.reversed) * camera.view();
    let boxes = host_boxes(&scene, &camera)?;
    let mut frame_loop = DepthFrames::new(host, extent, options)?;
    for k in 0..frames {
        frame_loop.frame(k, &mut renderer, &camera, boxes, view_proj)?;
    }
    let frame = frame_loop.read(frames.saturating_sub(1), view_proj)?;
    drop(renderer);
    drop(ctx);
    drop(frame_loop);
    Ok(frame)
}

fn main() -> std::process::ExitCode {
    match main_inner() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("embed: error: {message}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn main_inner() -> HostResult<()> {
    let mut out = std::path::PathBuf::from("embed.png");
    let (mut width, mut height) = (640u32, 400u32);
    let mut host_depth = false;
    let mut reversed = false;
    let mut write = true;
    let mut format = vk::Format::D32_SFLOAT;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut number = |name: &str| -> HostResult<u32> {
            args.next()
                .and_then(|v| v.parse().ok())
                .filter(|&v| v > 0)
                .ok_or_else(|| format!("{name} takes a positive number"))
        };
        match arg.as_str() {
            "--width" => width = number("--width")?,
            "--height" => height = number("--height")?,
            "--host-depth" => {
                host_depth = true;
                if let Some(next) = args.next() {
                    out = next.into();
                }
            }
            "--reversed-z" => reversed = true,
            "--no-write-back" => write = false,
            "--depth-format" => {
                format = match args.next().as_deref() {
                    Some("d32") => vk::Format::D32_SFLOAT,
                    Some("d24s8") => vk::Format::D24_UNORM_S8_UINT,
                    Some("d32s8") => vk::Format::D32_SFLOAT_S8_UINT,
                    _ => return Err("--depth-format takes d32, d24s8 or d32s8".into()),
                }
            }
            _ if arg.starts_with('-') => return Err(format!("unknown option {arg}")),
            _ => out = arg.into(),
        }
    }
    let validation = std::env::var("GONGBI_VALIDATION").is_ok_and(|v| v == "1");
    let host = Host::new(validation, None)?;
    let extent = vk::Extent2D { width, height };
    if host_depth {
        let options = DepthOptions { format, reversed, write };
        let frame = run_with_depth(&host, extent, 4, &Style::default(), options)?;
        frame.after.save(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    } else {
        let (pixels, timings) = run(&host, extent, 4, &Style::default())?;
        pixels.save(&out).map_err(|e| format!("{}: {e}", out.display()))?;
        if let Some(t) = timings {
            println!("embed: last frame {:.2} ms on the GPU", t.frame_ms);
        }
    }
    // The layer's last words (objects left alive) come at the host's vkDestroyDevice.
    let messages = host.messages.clone();
    drop(host);
    println!("embed: wrote {}", out.display());
    match messages.all().len() {
        0 => Ok(()),
        n => Err(format!("{n} validation messages")),
    }
}
