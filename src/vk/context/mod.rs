//! The Vulkan core: loader, instance, validation, physical device choice, device, queue and
//! allocator — created and owned by the crate ([`Context::new`]), or handed over by a host
//! program that owns its own instance and device ([`Context::from_raw`]).
//!
//! What a host's device needs for gongbi: Vulkan 1.3 ([`REQUIRED_API_VERSION`], for the
//! instance's `apiVersion` and the physical device), the features [`REQUIRED_DEVICE_FEATURES`]
//! (set them with [`enable_required_features`]), no instance or device extension
//! ([`REQUIRED_INSTANCE_EXTENSIONS`], [`REQUIRED_DEVICE_EXTENSIONS`] are empty; presenting to a
//! window is the host's business), and a queue family with graphics and compute. A host that
//! hands over its depth buffer ([`crate::vk::target::HostDepth`]) needs no feature more: only
//! its format's `SAMPLED_IMAGE` support (and `DEPTH_STENCIL_ATTACHMENT` for the write-back),
//! which Vulkan guarantees for `D16_UNORM` and gongbi checks for the host's format (one line
//! naming it when missing); [`crate::passes::host_depth`] gives the formats and conventions.

mod device;

use device::*;
use std::ffi::{c_void, CStr};
use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

use crate::error::{Error, Result, VkContext};

/// The Vulkan version gongbi needs (dynamic rendering, synchronization2, maintenance4 are core).
pub const REQUIRED_API_VERSION: u32 = vk::API_VERSION_1_3;

/// The validation layer enabled when validation is asked for.
pub const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// How to create a [`Context`].
#[derive(Clone, Debug, Default)]
pub struct ContextDesc {
    /// Enable `VK_LAYER_KHRONOS_validation` with synchronization validation and count its
    /// warnings and errors in [`Context::validation`]. Tests always do; the CLI does when
    /// `GONGBI_VALIDATION=1`.
    pub validation: bool,
    /// Pick the first physical device whose name contains this (case-insensitive). `None`
    /// prefers a discrete GPU, then integrated, then virtual, then CPU.
    pub device_name: Option<String>,
}

impl ContextDesc {
    /// The description the environment asks for: `GONGBI_VALIDATION=1` turns validation on,
    /// `GONGBI_DEVICE=<substring>` picks a device.
    pub fn from_env() -> Self {
        ContextDesc {
            validation: std::env::var("GONGBI_VALIDATION").is_ok_and(|v| v == "1"),
            device_name: std::env::var("GONGBI_DEVICE").ok().filter(|s| !s.is_empty()),
        }
    }
}

/// The validation layer's warnings and errors for one instance (and the allocator's leak
/// report at shutdown). Shared, so it can be read after the [`Context`] is gone.
#[derive(Debug, Default)]
pub struct ValidationLog {
    messages: Mutex<Vec<String>>,
}

impl ValidationLog {
    /// Every message so far.
    pub fn messages(&self) -> Vec<String> {
        self.lock().clone()
    }

    /// How many messages so far.
    pub fn count(&self) -> usize {
        self.lock().len()
    }

    fn push(&self, message: String) {
        log::error!("{message}");
        self.lock().push(message);
    }

    fn lock(&self) -> MutexGuard<'_, Vec<String>> {
        // A poisoned lock still holds the messages; a panic elsewhere must not hide them.
        self.messages.lock().unwrap_or_else(|e| e.into_inner())
    }
}

unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data for the duration of the call, and
    // `user_data` is the `ValidationLog` that the owning Context keeps alive until after the
    // messenger is destroyed.
    let (log, message) = unsafe {
        let log = &*(user_data as *const ValidationLog);
        let message = (*data).message_as_c_str().map(|m| m.to_string_lossy().into_owned());
        (log, message.unwrap_or_default())
    };
    log.push(format!("[{severity:?}] {message}"));
    vk::FALSE
}

/// What the chosen device is and does, for `gongbi info` and error messages.
#[derive(Clone, Debug)]
pub struct DeviceInfo {
    /// The device's name.
    pub name: String,
    /// Discrete, integrated, virtual or CPU.
    pub device_type: vk::PhysicalDeviceType,
    /// The Vulkan version the device supports.
    pub api_version: u32,
    /// The driver's name and version string.
    pub driver: String,
    /// The largest 2D image side.
    pub max_image_dimension_2d: u32,
    /// The most texels a buffer view holds (the spec's least is 65,536; the line passes read
    /// their records through views, [`Context::texel_view`]).
    pub max_texel_buffer_elements: u32,
    /// Nanoseconds per timestamp tick.
    pub timestamp_period_ns: f32,
    /// Whether the queue supports timestamps.
    pub timestamps: bool,
    /// The device extensions gongbi enabled.
    pub enabled_extensions: Vec<String>,
    /// The features gongbi enabled.
    pub enabled_features: Vec<&'static str>,
    /// Whether validation is on.
    pub validation: bool,
    /// The size of the device's largest device-local memory heap, in bytes: what the
    /// renderer's images must fit in.
    pub device_memory_bytes: u64,
}

/// The instance extensions gongbi needs on a host's instance: none (validation, when the crate
/// creates the instance, adds `VK_EXT_debug_utils` and `VK_EXT_validation_features` itself).
pub const REQUIRED_INSTANCE_EXTENSIONS: &[&CStr] = &[];

/// The device extensions gongbi needs on a host's device: none, everything is Vulkan 1.3 core.
/// (A context that presents to a window adds [`PRESENT_DEVICE_EXTENSIONS`].)
pub const REQUIRED_DEVICE_EXTENSIONS: &[&CStr] = &[];

/// The device features gongbi needs, by their Vulkan names: `hostQueryReset` of
/// `VkPhysicalDeviceVulkan12Features` (the timestamp ring is reset from the host, so a frame's
/// timings can never be mistaken for an older frame's), and `dynamicRendering`,
/// `synchronization2`, `maintenance4` of `VkPhysicalDeviceVulkan13Features` (Debian's glslang
/// emits `LocalSizeId`, which needs maintenance4). No Vulkan 1.0 feature is needed.
/// [`enable_required_features`] sets them in a host's feature structs.
pub const REQUIRED_DEVICE_FEATURES: &[&str] =
    &["hostQueryReset", "dynamicRendering", "synchronization2", "maintenance4"];

/// The features gongbi enables; the same list as [`REQUIRED_DEVICE_FEATURES`].
pub const REQUIRED_FEATURES: &[&str] = REQUIRED_DEVICE_FEATURES;

/// Sets the features of [`REQUIRED_DEVICE_FEATURES`] to true in a host's feature structs (and
/// leaves every other field as it is), for the host's `VkDeviceCreateInfo` chain.
pub fn enable_required_features(
    features12: &mut vk::PhysicalDeviceVulkan12Features<'_>,
    features13: &mut vk::PhysicalDeviceVulkan13Features<'_>,
) {
    features12.host_query_reset = vk::TRUE;
    features13.dynamic_rendering = vk::TRUE;
    features13.synchronization2 = vk::TRUE;
    features13.maintenance4 = vk::TRUE;
}

/// The required features that are false in these structs, by name, in the order of
/// [`REQUIRED_DEVICE_FEATURES`].
pub fn missing_features(
    features12: &vk::PhysicalDeviceVulkan12Features<'_>,
    features13: &vk::PhysicalDeviceVulkan13Features<'_>,
) -> Vec<&'static str> {
    let have = [
        features12.host_query_reset,
        features13.dynamic_rendering,
        features13.synchronization2,
        features13.maintenance4,
    ];
    REQUIRED_DEVICE_FEATURES
        .iter()
        .zip(have)
        .filter(|(_, have)| *have == vk::FALSE)
        .map(|(name, _)| *name)
        .collect()
}

/// A host program's own Vulkan objects, for [`Context::from_raw`]. The host keeps owning
/// every one of them; gongbi only borrows them for the context's lifetime.
#[derive(Clone)]
pub struct HostVulkan<'a> {
    /// The host's loaded entry points.
    pub entry: ash::Entry,
    /// The host's instance.
    pub instance: ash::Instance,
    /// The `apiVersion` the host gave `VkApplicationInfo` when it created the instance (at
    /// least [`REQUIRED_API_VERSION`]); Vulkan has no query for it.
    pub instance_api_version: u32,
    /// The physical device the host's device was created from.
    pub physical_device: vk::PhysicalDevice,
    /// The host's device.
    pub device: ash::Device,
    /// The Vulkan 1.2 features the host enabled in its `VkDeviceCreateInfo` (only the `VkBool32`
    /// fields are read; `p_next` is never followed). Vulkan has no query for what a device
    /// was created with, so the host says.
    pub enabled_features12: &'a vk::PhysicalDeviceVulkan12Features<'a>,
    /// The Vulkan 1.3 features the host enabled, as for `enabled_features12`.
    pub enabled_features13: &'a vk::PhysicalDeviceVulkan13Features<'a>,
    /// The family of `queue`; it must support graphics and compute.
    pub queue_family: u32,
    /// A queue of `device` in `queue_family`. gongbi submits to it only in its convenience
    /// paths (uploads, readbacks, [`crate::Renderer::render`]), and waits for each submission.
    pub queue: vk::Queue,
}

impl std::fmt::Debug for HostVulkan<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HostVulkan")
            .field("instance", &self.instance.handle())
            .field("physical_device", &self.physical_device)
            .field("device", &self.device.handle())
            .field("queue_family", &self.queue_family)
            .field("queue", &self.queue)
            .finish_non_exhaustive()
    }
}

/// Who destroys the instance and device when the [`Context`] goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ownership {
    /// The crate created them ([`Context::new`]) and destroys them.
    Owned,
    /// A host handed them over ([`Context::from_raw`]): the crate destroys only what it
    /// created itself (allocator, command pool, fence) and leaves the rest to the host.
    Borrowed,
}

/// The Vulkan objects every pass needs: instance, device, one graphics+compute queue and the
/// memory allocator. Created and owned by the crate ([`Context::new`]), or borrowed from a
/// host ([`Context::from_raw`]).
pub struct Context {
    entry: ash::Entry,
    instance: ash::Instance,
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    validation: Arc<ValidationLog>,
    physical_device: vk::PhysicalDevice,
    device: ash::Device,
    queue_family: u32,
    queue: vk::Queue,
    allocator: ManuallyDrop<Mutex<Allocator>>,
    once: Mutex<OneTimeCommands>,
    info: DeviceInfo,
    ownership: Ownership,
}

/// A command buffer and fence for uploads and readbacks outside the frame.
struct OneTimeCommands {
    pool: vk::CommandPool,
    buffer: vk::CommandBuffer,
    fence: vk::Fence,
}

/// What a context that presents to a window needs besides a [`ContextDesc`]: the window
/// system's instance extensions, and the surface (made once the instance exists) that the
/// chosen queue family must be able to present to. The device then gets `VK_KHR_swapchain`.
pub(crate) struct Presentation<'a> {
    /// Instance extensions for the surface (`VK_KHR_surface` and the platform's).
    pub instance_extensions: Vec<&'static CStr>,
    /// Creates the surface from the new instance.
    pub create_surface: &'a mut dyn FnMut(&ash::Entry, &ash::Instance) -> Result<vk::SurfaceKHR>,
}

/// The device extensions a presenting context enables.
pub const PRESENT_DEVICE_EXTENSIONS: &[&CStr] = &[ash::khr::swapchain::NAME];

impl Context {
    /// Loads Vulkan, creates an instance (with validation when asked), picks a device and
    /// creates it with the features gongbi needs.
    ///
    /// Errors: [`Error::Loader`] without a Vulkan loader, [`Error::Unsupported`] naming what
    /// no device (or the named device) offers, [`Error::Vulkan`] for a failed call.
    pub fn new(desc: &ContextDesc) -> Result<Self> {
        Self::create(desc, None).map(|(context, _)| context)
    }

    /// [`Context::new`], and with `present` also the surface it describes: the instance gets
    /// the surface's extensions, only a queue family that can present to the surface is
    /// chosen, and the device gets [`PRESENT_DEVICE_EXTENSIONS`]. The caller owns the surface
    /// (null without `present`) and destroys it before the context.
    pub(crate) fn create(
        desc: &ContextDesc,
        present: Option<Presentation<'_>>,
    ) -> Result<(Self, vk::SurfaceKHR)> {
        // SAFETY: loading the system's libvulkan; its entry points are called as the spec says.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| Error::Loader(e.to_string()))?;
        let validation = Arc::new(ValidationLog::default());
        let extra_extensions = present.as_ref().map_or(&[][..], |p| &p.instance_extensions[..]);
        let (instance, debug) =
            create_instance(&entry, desc.validation, extra_extensions, &validation)?;
        // Only with the surface extensions enabled: without them its functions are stubs.
        let surface_loader =
            present.is_some().then(|| ash::khr::surface::Instance::new(&entry, &instance));
        let mut surface = vk::SurfaceKHR::null();
        // From here on, a failure must destroy what was made: build the rest in a closure.
        let rest = (|| {
            if let Some(present) = present {
                surface = (present.create_surface)(&entry, &instance)?;
            }
            let present = surface_loader.as_ref().map(|loader| (loader, surface));
            let candidate = choose_device(&instance, desc.device_name.as_deref(), present)?;
            let extensions = if present.is_some() { PRESENT_DEVICE_EXTENSIONS } else { &[] };
            let (device, queue) = create_device(&instance, &candidate, extensions)?;
            Ok((candidate, device, queue))
        })();
        let (candidate, device, queue) = match rest {
            Ok(rest) => rest,
            Err(e) => {
                // SAFETY: nothing else was created from this instance; a null surface is
                // ignored.
                unsafe {
                    if let Some(loader) = &surface_loader {
                        loader.destroy_surface(surface, None);
                    }
                    destroy_instance(&instance, &debug);
                }
                return Err(e);
            }
        };
        let allocator = create_allocator(&instance, &device, candidate.physical_device);
        let once = match &allocator {
            Ok(_) => OneTimeCommands::new(&device, candidate.queue_family),
            Err(_) => Err(Error::invalid("allocator", "not created")),
        };
        let (allocator, once) = match (allocator, once) {
            (Ok(a), Ok(o)) => (a, o),
            (Err(e), _) | (_, Err(e)) => {
                // SAFETY: the device is idle and owns nothing else yet.
                unsafe {
                    device.destroy_device(None);
                    if let Some(loader) = &surface_loader {
                        loader.destroy_surface(surface, None);
                    }
                    destroy_instance(&instance, &debug);
                }
                return Err(e);
            }
        };
        let mut info = device_info(&instance, &candidate, desc.validation);
        if surface != vk::SurfaceKHR::null() {
            info.enabled_extensions = PRESENT_DEVICE_EXTENSIONS
                .iter()
                .map(|e| e.to_string_lossy().into_owned())
                .collect();
        }
        let context = Context {
            entry,
            instance,
            debug,
            validation,
            physical_device: candidate.physical_device,
            device,
            queue_family: candidate.queue_family,
            queue,
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            once: Mutex::new(once),
            info,
            ownership: Ownership::Owned,
        };
        Ok((context, surface))
    }

    /// A context on a host program's own instance, device and queue (SPEC §6, "the caller
    /// hands over its own handles"). gongbi creates only its memory allocator and a command
    /// pool, buffer and fence for uploads, and destroys only those when the context is
    /// dropped; the host's objects stay the host's.
    ///
    /// Checks: the instance's `apiVersion` and the physical device are Vulkan 1.3 or later,
    /// the physical device supports every feature of [`REQUIRED_DEVICE_FEATURES`] (through
    /// `vkGetPhysicalDeviceFeatures2`) and the host says it enabled them
    /// ([`HostVulkan::enabled_features12`], [`HostVulkan::enabled_features13`]), and the queue
    /// family exists and supports graphics and compute. Each failure is an
    /// [`Error::Unsupported`] naming what is missing.
    ///
    /// Validation: the host owns the instance, so it owns any debug messenger, and every
    /// validation message about gongbi's work reaches the host's messenger.
    /// [`Context::validation`] stays empty in this mode, except for the allocator's report of
    /// allocations still live when the context is dropped.
    ///
    /// # Safety
    /// - `entry`, `instance` and `device` are live and loaded from one another;
    ///   `physical_device` is the one `device` was created from, and `instance` was created
    ///   with `apiVersion` = `instance_api_version`;
    /// - `device` was created with every feature of [`REQUIRED_DEVICE_FEATURES`] enabled
    ///   (for example through [`enable_required_features`]) and with the features that
    ///   `enabled_features12`/`enabled_features13` say, and with the extensions of
    ///   [`REQUIRED_DEVICE_EXTENSIONS`];
    /// - `queue` is a queue of `device` in family `queue_family`;
    /// - the host outlives the context: it destroys `device` and `instance` only after the
    ///   context and every [`crate::Renderer`] made from it have been dropped (the validation
    ///   layer reports objects left alive at `vkDestroyDevice`);
    /// - `queue` is externally synchronised, as Vulkan requires: no other thread uses it while
    ///   a gongbi call that submits (uploads, scene changes, readbacks, `render`) runs, and no
    ///   thread uses any queue of `device` while a call that waits for the whole device runs
    ///   (`Renderer::resize`, and dropping a `Renderer`, call `vkDeviceWaitIdle`).
    pub unsafe fn from_raw(host: HostVulkan<'_>) -> Result<Self> {
        let HostVulkan {
            entry,
            instance,
            instance_api_version,
            physical_device,
            device,
            enabled_features12,
            enabled_features13,
            queue_family,
            queue,
        } = host;
        let version_text =
            |v: u32| format!("{}.{}", vk::api_version_major(v), vk::api_version_minor(v));
        if instance_api_version < REQUIRED_API_VERSION {
            return Err(Error::unsupported(format!(
                "an instance created with apiVersion 1.3 (the host's asks for {})",
                version_text(instance_api_version)
            )));
        }
        // SAFETY: a physical device of this instance (the caller's contract).
        let (properties, families, supported) = unsafe {
            let properties = instance.get_physical_device_properties(physical_device);
            let families = instance.get_physical_device_queue_family_properties(physical_device);
            let mut features12 = vk::PhysicalDeviceVulkan12Features::default();
            let mut features13 = vk::PhysicalDeviceVulkan13Features::default();
            let mut features = vk::PhysicalDeviceFeatures2::default()
                .push_next(&mut features12)
                .push_next(&mut features13);
            instance.get_physical_device_features2(physical_device, &mut features);
            (properties, families, missing_features(&features12, &features13))
        };
        let name = properties
            .device_name_as_c_str()
            .map_or_else(|_| "<unnamed device>".to_string(), |n| n.to_string_lossy().into_owned());
        if properties.api_version < REQUIRED_API_VERSION {
            return Err(Error::unsupported(format!(
                "Vulkan 1.3 ({name} offers {})",
                version_text(properties.api_version)
            )));
        }
        if let Some(feature) = supported.first() {
            return Err(Error::unsupported(format!(
                "the device feature {feature} ({name} does not support it)"
            )));
        }
        if let Some(feature) = missing_features(enabled_features12, enabled_features13).first() {
            return Err(Error::unsupported(format!(
                "the device feature {feature} (the host's device was created without it; \
                 gongbi::context::enable_required_features sets what gongbi needs)"
            )));
        }
        let wanted = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
        match families.get(queue_family as usize) {
            Some(family) if family.queue_flags.contains(wanted) => {}
            Some(_) => {
                return Err(Error::unsupported(format!(
                    "graphics and compute on the host's queue family {queue_family}"
                )))
            }
            None => {
                return Err(Error::invalid(
                    "queue_family",
                    format!("{queue_family} (the device has {} families)", families.len()),
                ))
            }
        }
        let allocator = create_allocator(&instance, &device, physical_device)?;
        let once = match OneTimeCommands::new(&device, queue_family) {
            Ok(once) => once,
            Err(e) => {
                drop(allocator);
                return Err(e);
            }
        };
        let candidate =
            Candidate { physical_device, name, device_type: properties.device_type, queue_family };
        let info = device_info(&instance, &candidate, false);
        Ok(Context {
            entry,
            instance,
            debug: None,
            validation: Arc::new(ValidationLog::default()),
            physical_device,
            device,
            queue_family,
            queue,
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            once: Mutex::new(once),
            info,
            ownership: Ownership::Borrowed,
        })
    }

    /// Whether the instance and device are the crate's own ([`Context::new`]) rather than a
    /// host's ([`Context::from_raw`]).
    pub fn owns_device(&self) -> bool {
        self.ownership == Ownership::Owned
    }

    /// The loaded Vulkan entry points.
    pub fn entry(&self) -> &ash::Entry {
        &self.entry
    }

    /// The instance.
    pub fn instance(&self) -> &ash::Instance {
        &self.instance
    }

    /// The physical device in use.
    pub fn physical_device(&self) -> vk::PhysicalDevice {
        self.physical_device
    }

    /// The logical device.
    pub fn device(&self) -> &ash::Device {
        &self.device
    }

    /// The queue family of [`Context::queue`] (graphics + compute).
    pub fn queue_family(&self) -> u32 {
        self.queue_family
    }

    /// The queue gongbi submits to (only in its convenience paths).
    pub fn queue(&self) -> vk::Queue {
        self.queue
    }

    /// What the device is and what gongbi enabled.
    pub fn info(&self) -> &DeviceInfo {
        &self.info
    }

    /// The validation messages of this instance (empty without validation).
    pub fn validation(&self) -> Arc<ValidationLog> {
        self.validation.clone()
    }

    /// The memory allocator.
    pub(crate) fn allocator(&self) -> MutexGuard<'_, Allocator> {
        self.allocator.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Checks that `format` supports `features` with optimal tiling.
    pub(crate) fn require_format(
        &self,
        format: vk::Format,
        features: vk::FormatFeatureFlags,
        purpose: &str,
    ) -> Result<()> {
        // SAFETY: a valid physical device of this instance.
        let properties = unsafe {
            self.instance.get_physical_device_format_properties(self.physical_device, format)
        };
        if properties.optimal_tiling_features.contains(features) {
            Ok(())
        } else {
            Err(Error::unsupported(format!("{format:?} with {features:?} (for {purpose})")))
        }
    }

    /// Records `record` into a command buffer, submits it and waits for it to finish. For
    /// uploads and readbacks, not for frames.
    pub(crate) fn submit_once(&self, record: impl FnOnce(vk::CommandBuffer)) -> Result<()> {
        let once = self.once.lock().unwrap_or_else(|e| e.into_inner());
        let device = &self.device;
        // SAFETY: the pool, buffer and fence belong to this device, are used only under this
        // lock, and the fence wait below guarantees the buffer is no longer executing.
        unsafe {
            device
                .reset_command_buffer(once.buffer, vk::CommandBufferResetFlags::empty())
                .vk("vkResetCommandBuffer")?;
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            device.begin_command_buffer(once.buffer, &begin).vk("vkBeginCommandBuffer")?;
            record(once.buffer);
            device.end_command_buffer(once.buffer).vk("vkEndCommandBuffer")?;
            device.reset_fences(&[once.fence]).vk("vkResetFences")?;
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(once.buffer)];
            let submit = vk::SubmitInfo2::default().command_buffer_infos(&buffers);
            device.queue_submit2(self.queue, &[submit], once.fence).vk("vkQueueSubmit2")?;
            device.wait_for_fences(&[once.fence], true, u64::MAX).vk("vkWaitForFences")?;
        }
        Ok(())
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        // SAFETY: every object destroyed below was created by this context; waiting first makes
        // destroying them legal, and the order is the reverse of creation. A host's device
        // and instance are left alone, and so are its queues, which may be busy with its own
        // work: nothing is waited for, since each submission of ours waited for its fence
        // and every Renderer waits for the device when it is dropped.
        unsafe {
            let owned = self.ownership == Ownership::Owned;
            if owned {
                let _ = self.device.device_wait_idle();
            }
            let once = self.once.get_mut().unwrap_or_else(|e| e.into_inner());
            self.device.destroy_fence(once.fence, None);
            self.device.destroy_command_pool(once.pool, None);
            let allocator = ManuallyDrop::take(&mut self.allocator);
            let allocator = allocator.into_inner().unwrap_or_else(|e| e.into_inner());
            let report = allocator.generate_report();
            if !report.allocations.is_empty() {
                let names: Vec<_> = report.allocations.iter().map(|a| a.name.as_str()).collect();
                self.validation.push(format!(
                    "gpu-allocator: {} allocations still live at shutdown: {}",
                    names.len(),
                    names.join(", ")
                ));
            }
            drop(allocator);
            if owned {
                #[cfg(feature = "test-hooks")]
                crate::vk::hooks::forget(self.device.handle());
                self.device.destroy_device(None);
                destroy_instance(&self.instance, &self.debug);
            }
        }
    }
}

fn create_allocator(
    instance: &ash::Instance,
    device: &ash::Device,
    physical_device: vk::PhysicalDevice,
) -> Result<Allocator> {
    let mut debug_settings = gpu_allocator::AllocatorDebugSettings::default();
    debug_settings.log_leaks_on_shutdown = false; // reported into the validation log instead
    Allocator::new(&AllocatorCreateDesc {
        instance: instance.clone(),
        device: device.clone(),
        physical_device,
        debug_settings,
        buffer_device_address: false,
        allocation_sizes: Default::default(),
    })
    .map_err(|e| Error::OutOfMemory { name: "allocator".into(), reason: e.to_string() })
}

/// # Safety
/// Everything created from `instance` other than the messenger must already be destroyed.
unsafe fn destroy_instance(
    instance: &ash::Instance,
    debug: &Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
) {
    // SAFETY: per the function's contract.
    unsafe {
        if let Some((loader, messenger)) = debug {
            loader.destroy_debug_utils_messenger(*messenger, None);
        }
        instance.destroy_instance(None);
    }
}

impl OneTimeCommands {
    fn new(device: &ash::Device, queue_family: u32) -> Result<Self> {
        // SAFETY: plain object creation on a valid device; partial results are destroyed.
        unsafe {
            let pool_info = vk::CommandPoolCreateInfo::default()
                .queue_family_index(queue_family)
                .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
            let pool = device.create_command_pool(&pool_info, None).vk("vkCreateCommandPool")?;
            let allocate = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let fence = device.create_fence(&vk::FenceCreateInfo::default(), None);
            match (device.allocate_command_buffers(&allocate), fence) {
                (Ok(buffers), Ok(fence)) => Ok(OneTimeCommands { pool, buffer: buffers[0], fence }),
                (buffers, fence) => {
                    if let Ok(fence) = fence {
                        device.destroy_fence(fence, None);
                    }
                    device.destroy_command_pool(pool, None);
                    Err(buffers.err().or(fence.err()).map_or(Error::DeviceLost, |result| {
                        Error::Vulkan { call: "vkAllocateCommandBuffers", result }
                    }))
                }
            }
        }
    }
}

type Instance =
    (ash::Instance, Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>);

/// The surface a presenting context's queue family must present to, and its loader.
type PresentSurface<'a> = (&'a ash::khr::surface::Instance, vk::SurfaceKHR);
