//! Test-only hooks (feature `test-hooks`, which the crate's own tests turn on): faults injected
//! into a context's device, and counts of the Vulkan objects and memory it creates.
//!
//! A context made by [`Context::new`] with the feature loads its device's entry points through
//! counting trampolines: every `vkCreate*` and `vkAllocate*` that gongbi calls is counted,
//! `vkAllocateMemory` separately, and once [`Fault::DeviceLost`] is injected every submission
//! and wait returns `VK_ERROR_DEVICE_LOST` as a lost device's do. The trampolines call the real
//! entry points otherwise, so the validation layer sees every call. A host's device
//! ([`Context::from_raw`]) is the host's to instrument: the hooks leave it alone, and so they
//! do the swapchain's entry points (`vkAcquireNextImageKHR`, `vkQueuePresentKHR`, loaded by
//! `ash::khr::swapchain`, not through the device's table).
//!
//! [`Fault::OutOfMemory`] makes one later allocation of gongbi's allocator fail, as a full heap
//! makes it fail.

use std::collections::HashMap;
use std::ffi::{c_void, CStr};
use std::sync::{Mutex, MutexGuard};

use ash::vk::{self, Handle};

use crate::vk::context::Context;

/// A fault for [`Context::inject_fault`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// From now on the device is lost: submissions and waits return `VK_ERROR_DEVICE_LOST`
    /// (the device is waited idle first, so nothing is in flight when it "goes").
    DeviceLost,
    /// After `after` more allocations succeed, the next one fails (once) as out of memory.
    OutOfMemory {
        /// How many allocations succeed before the failing one.
        after: u64,
    },
}

/// What a context's device has created so far ([`Context::object_counts`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ObjectCounts {
    /// Calls of `vkCreate*` and `vkAllocate*` other than `vkAllocateMemory`: images, views,
    /// buffers, pipelines, descriptor pools and sets, command buffers, fences, queries…
    pub objects: u64,
    /// Calls of `vkAllocateMemory` (the allocator's blocks).
    pub memory_blocks: u64,
    /// Allocations of gongbi's allocator (each buffer's and image's memory).
    pub allocations: u64,
}

#[derive(Default)]
struct DeviceState {
    counts: ObjectCounts,
    lost: bool,
    fail_after: Option<u64>,
    /// The real entry points, by name.
    real: HashMap<&'static str, usize>,
}

#[derive(Default)]
struct Registry {
    devices: HashMap<u64, DeviceState>,
    /// Device and queue handles → the device's key.
    owners: HashMap<u64, u64>,
}

static REGISTRY: Mutex<Option<Registry>> = Mutex::new(None);

fn registry() -> MutexGuard<'static, Option<Registry>> {
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

fn with_state<T>(handle: u64, f: impl FnOnce(&mut DeviceState) -> T) -> Option<T> {
    let mut registry = registry();
    let registry = registry.get_or_insert_with(Registry::default);
    let key = *registry.owners.get(&handle)?;
    registry.devices.get_mut(&key).map(f)
}

#[derive(Clone, Copy)]
enum Kind {
    /// Creates an object: counted.
    Create,
    /// Allocates device memory: counted.
    Memory,
    /// Submits or waits: fails on a lost device.
    Wait,
}

/// What a trampoline does before the real call: the real entry point, or the result to
/// return instead of calling it.
fn before(handle: u64, name: &'static str, kind: Kind) -> std::result::Result<usize, vk::Result> {
    let verdict = with_state(handle, |state| {
        match kind {
            Kind::Create => state.counts.objects += 1,
            Kind::Memory => state.counts.memory_blocks += 1,
            Kind::Wait if state.lost => return Err(vk::Result::ERROR_DEVICE_LOST),
            Kind::Wait => {}
        }
        state.real.get(name).copied().ok_or(vk::Result::ERROR_INITIALIZATION_FAILED)
    });
    verdict.unwrap_or(Err(vk::Result::ERROR_INITIALIZATION_FAILED))
}

macro_rules! trampolines {
    ($($name:ident $kind:ident ($first:ident: $first_ty:ty $(, $arg:ident: $ty:ty)*);)*) => {
        $(
            #[allow(non_snake_case)]
            unsafe extern "system" fn $name(
                $first: $first_ty $(, $arg: $ty)*
            ) -> vk::Result {
                match before($first.as_raw(), stringify!($name), Kind::$kind) {
                    // SAFETY: `real` is the entry point the driver returned for this name,
                    // whose signature this trampoline copies; the arguments are the caller's.
                    Ok(real) => unsafe {
                        let real: unsafe extern "system" fn($first_ty $(, $ty)*) -> vk::Result =
                            std::mem::transmute(real);
                        real($first $(, $arg)*)
                    },
                    Err(result) => result,
                }
            }
        )*

        /// The trampoline for entry point `name`, if it has one, and its name.
        fn trampoline(name: &CStr) -> Option<(&'static str, *const c_void)> {
            $(
                if name.to_bytes() == stringify!($name).as_bytes() {
                    return Some((stringify!($name), $name as *const c_void));
                }
            )*
            None
        }
    };
}

type Callbacks = *const vk::AllocationCallbacks<'static>;

trampolines! {
    vkCreateBuffer Create(d: vk::Device, i: *const vk::BufferCreateInfo<'static>, a: Callbacks,
        o: *mut vk::Buffer);
    vkCreateImage Create(d: vk::Device, i: *const vk::ImageCreateInfo<'static>, a: Callbacks,
        o: *mut vk::Image);
    vkCreateImageView Create(d: vk::Device, i: *const vk::ImageViewCreateInfo<'static>,
        a: Callbacks, o: *mut vk::ImageView);
    vkCreateSampler Create(d: vk::Device, i: *const vk::SamplerCreateInfo<'static>, a: Callbacks,
        o: *mut vk::Sampler);
    vkCreateShaderModule Create(d: vk::Device, i: *const vk::ShaderModuleCreateInfo<'static>,
        a: Callbacks, o: *mut vk::ShaderModule);
    vkCreatePipelineLayout Create(d: vk::Device, i: *const vk::PipelineLayoutCreateInfo<'static>,
        a: Callbacks, o: *mut vk::PipelineLayout);
    vkCreateGraphicsPipelines Create(d: vk::Device, c: vk::PipelineCache, n: u32,
        i: *const vk::GraphicsPipelineCreateInfo<'static>, a: Callbacks, o: *mut vk::Pipeline);
    vkCreateComputePipelines Create(d: vk::Device, c: vk::PipelineCache, n: u32,
        i: *const vk::ComputePipelineCreateInfo<'static>, a: Callbacks, o: *mut vk::Pipeline);
    vkCreateDescriptorSetLayout Create(d: vk::Device,
        i: *const vk::DescriptorSetLayoutCreateInfo<'static>, a: Callbacks,
        o: *mut vk::DescriptorSetLayout);
    vkCreateDescriptorPool Create(d: vk::Device, i: *const vk::DescriptorPoolCreateInfo<'static>,
        a: Callbacks, o: *mut vk::DescriptorPool);
    vkAllocateDescriptorSets Create(d: vk::Device,
        i: *const vk::DescriptorSetAllocateInfo<'static>, o: *mut vk::DescriptorSet);
    vkCreateCommandPool Create(d: vk::Device, i: *const vk::CommandPoolCreateInfo<'static>,
        a: Callbacks, o: *mut vk::CommandPool);
    vkAllocateCommandBuffers Create(d: vk::Device,
        i: *const vk::CommandBufferAllocateInfo<'static>, o: *mut vk::CommandBuffer);
    vkCreateFence Create(d: vk::Device, i: *const vk::FenceCreateInfo<'static>, a: Callbacks,
        o: *mut vk::Fence);
    vkCreateSemaphore Create(d: vk::Device, i: *const vk::SemaphoreCreateInfo<'static>,
        a: Callbacks, o: *mut vk::Semaphore);
    vkCreateQueryPool Create(d: vk::Device, i: *const vk::QueryPoolCreateInfo<'static>,
        a: Callbacks, o: *mut vk::QueryPool);
    vkAllocateMemory Memory(d: vk::Device, i: *const vk::MemoryAllocateInfo<'static>,
        a: Callbacks, o: *mut vk::DeviceMemory);
    vkQueueSubmit2 Wait(q: vk::Queue, n: u32, s: *const vk::SubmitInfo2<'static>, f: vk::Fence);
    vkQueueWaitIdle Wait(q: vk::Queue);
    vkDeviceWaitIdle Wait(d: vk::Device);
    vkWaitForFences Wait(d: vk::Device, n: u32, f: *const vk::Fence, all: vk::Bool32, t: u64);
    vkGetQueryPoolResults Wait(d: vk::Device, p: vk::QueryPool, first: u32, n: u32, size: usize,
        data: *mut c_void, stride: vk::DeviceSize, flags: vk::QueryResultFlags);
}

/// Loads `device`'s entry points through the trampolines and registers it and `queue`.
///
/// # Safety
/// `device` is a live device of `instance`, and `queue` one of its queues.
pub(crate) unsafe fn load_device(
    instance: &ash::Instance,
    device: vk::Device,
    queue: vk::Queue,
) -> ash::Device {
    let get = instance.fp_v1_0().get_device_proc_addr;
    let mut real = HashMap::new();
    let load = |name: &CStr| -> *const c_void {
        // SAFETY: a valid device and a NUL-terminated name.
        let address = unsafe { get(device, name.as_ptr()) };
        let Some(address) = address else { return std::ptr::null() };
        match trampoline(name) {
            Some((name, trampoline)) => {
                real.insert(name, address as usize);
                trampoline
            }
            None => address as *const c_void,
        }
    };
    // SAFETY: the loader returns the device's entry points (or the trampolines wrapping them).
    let loaded = unsafe { ash::Device::load_with(load, device) };
    let mut registry = registry();
    let registry = registry.get_or_insert_with(Registry::default);
    let key = device.as_raw();
    registry.devices.insert(key, DeviceState { real, ..DeviceState::default() });
    registry.owners.insert(key, key);
    registry.owners.insert(queue.as_raw(), key);
    loaded
}

/// Forgets a device that is being destroyed.
pub(crate) fn forget(device: vk::Device) {
    let mut registry = registry();
    if let Some(registry) = registry.as_mut() {
        let key = device.as_raw();
        registry.devices.remove(&key);
        registry.owners.retain(|_, owner| *owner != key);
    }
}

/// Counts an allocation of gongbi's allocator, or fails it where a fault says so.
pub(crate) fn allocation(device: vk::Device) -> std::result::Result<(), &'static str> {
    with_state(device.as_raw(), |state| {
        if let Some(left) = state.fail_after.as_mut() {
            if *left == 0 {
                state.fail_after = None;
                return Err("out of device memory (injected by gongbi's test hooks)");
            }
            *left -= 1;
        }
        state.counts.allocations += 1;
        Ok(())
    })
    .unwrap_or(Ok(()))
}

impl Context {
    /// Test-only (feature `test-hooks`): makes this context's device behave as if `fault`
    /// happened. Does nothing to a host's device ([`Context::from_raw`]).
    pub fn inject_fault(&self, fault: Fault) {
        if fault == Fault::DeviceLost {
            // SAFETY: a valid device; nothing else may use its queues meanwhile (the context's
            // contract for waits of the whole device).
            let _ = unsafe { self.device().device_wait_idle() };
        }
        with_state(self.device().handle().as_raw(), |state| match fault {
            Fault::DeviceLost => state.lost = true,
            Fault::OutOfMemory { after } => state.fail_after = Some(after),
        });
    }

    /// Test-only (feature `test-hooks`): what this context's device has created so far; all
    /// zero for a host's device.
    pub fn object_counts(&self) -> ObjectCounts {
        with_state(self.device().handle().as_raw(), |state| state.counts).unwrap_or_default()
    }
}
