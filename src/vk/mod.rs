//! The Vulkan layer: the device and what gongbi builds on it, knowing nothing of scenes or
//! styles. One module per Vulkan concept: the context (instance, device, queue, the features
//! gongbi needs), memory (images and buffers through `gpu-allocator`), pipelines, descriptor
//! sets, synchronization2 barriers, the compiled shaders, the host's targets, and, with the
//! `window` feature, a window's surface and swapchain.

pub mod context;
pub mod descriptors;
#[cfg(feature = "test-hooks")]
pub mod hooks;
pub mod memory;
pub mod pipeline;
pub mod shaders;
#[cfg(feature = "window")]
pub mod surface;
#[cfg(feature = "window")]
pub mod swapchain;
pub mod sync;
pub mod target;
