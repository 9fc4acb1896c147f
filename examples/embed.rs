//! gongbi linked as a rendering backend: a host program that owns its Vulkan instance, device,
//! queue, target images and command buffers, and asks gongbi only to record the frame.
//!
//! ```text
//! cargo run --example embed -- [OUT.png] [--width W] [--height H]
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
            let buffer_info = vk::BufferCreateInfo::default()
                .size(size)
                .usage(vk::BufferUsageFlags::TRANSFER_DST);
            let readback =
                device.create_buffer(&buffer_info, None).map_err(vk_err("vkCreateBuffer"))?;
            let requirements = device.get_buffer_memory_requirements(readback);
            let alloc = vk::MemoryAllocateInfo::default()
                .allocation_size(requirements.size)
                .memory_type_index(host.memory_type(
                    requirements.memory_type_bits,
                    vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT,
                )?);
            let readback_memory =
                device.allocate_memory(&alloc, None).map_err(vk_err("vkAllocateMemory"))?;
            device
                .bind_buffer_memory(readback, readback_memory, 0)
                .map_err(vk_err("vkBindBufferMemory"))?;
            let allocate = vk::CommandBufferAllocateInfo::default()
                .command_pool(self.pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let cmd = device
                .allocate_command_buffers(&allocate)
                .map_err(vk_err("vkAllocateCommandBuffers"))?[0];
            let fence_info = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
            let fence = device.create_fence(&fence_info, None).map_err(vk_err("vkCreateFence"))?;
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
            device
                .wait_for_fences(&[slot.fence], true, u64::MAX)
                .map_err(vk_err("vkWaitForFences"))?;
            device
                .reset_command_buffer(slot.cmd, vk::CommandBufferResetFlags::empty())
                .map_err(vk_err("vkResetCommandBuffer"))?;
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            device
                .begin_command_buffer(slot.cmd, &begin)
                .map_err(vk_err("vkBeginCommandBuffer"))?;
            let target = gongbi::Target {
                image: slot.image,
                view: slot.view,
                extent: self.extent,
                format: TARGET_FORMAT,
                layout_before: vk::ImageLayout::UNDEFINED,
                layout_after: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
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
            let to_host = vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::ALL_TRANSFER)
                .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                .dst_access_mask(vk::AccessFlags2::HOST_READ);
            let dependency =
                vk::DependencyInfo::default().memory_barriers(std::slice::from_ref(&to_host));
            device.cmd_pipeline_barrier2(slot.cmd, &dependency);
            device.end_command_buffer(slot.cmd).map_err(vk_err("vkEndCommandBuffer"))?;
            device.reset_fences(&[slot.fence]).map_err(vk_err("vkResetFences"))?;
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(slot.cmd)];
            let submit = vk::SubmitInfo2::default().command_buffer_infos(&buffers);
            device
                .queue_submit2(self.queue, &[submit], slot.fence)
                .map_err(vk_err("vkQueueSubmit2"))?;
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
            _ if arg.starts_with('-') => return Err(format!("unknown option {arg}")),
            _ => out = arg.into(),
        }
    }
    let validation = std::env::var("GONGBI_VALIDATION").is_ok_and(|v| v == "1");
    let host = Host::new(validation, None)?;
    let (pixels, timings) = run(&host, vk::Extent2D { width, height }, 4, &Style::default())?;
    pixels.save(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    if let Some(t) = timings {
        println!("embed: last frame {:.2} ms on the GPU", t.frame_ms);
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
