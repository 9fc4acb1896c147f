//! A window's Vulkan surface, and the [`Context`] that can present to it (feature `window`).
//!
//! The surface is made between instance and device creation, because the device is chosen
//! for a queue family that can present to it: [`Context::new_for_window`] makes both.

use std::ffi::CStr;
use std::sync::Arc;

use ash::vk;
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use crate::error::{Error, Result, VkContext};
use crate::vk::context::{Context, ContextDesc, Presentation};

/// A window gongbi can present to: anything with raw display and window handles (a
/// `winit::window::Window`, for one). Shared, so the surface can keep it alive.
pub trait Window: HasDisplayHandle + HasWindowHandle + Send + Sync {}

impl<T: HasDisplayHandle + HasWindowHandle + Send + Sync> Window for T {}

/// A `VkSurfaceKHR` of a window. Keeps the window and the context alive, and destroys the
/// surface (before either) when dropped.
pub struct Surface {
    raw: vk::SurfaceKHR,
    loader: ash::khr::surface::Instance,
    ctx: Arc<Context>,
    // Dropped after the surface is destroyed: a surface must not outlive its window.
    _window: Arc<dyn Window>,
}

impl Context {
    /// A context whose device can present to `window`, and the window's surface: the instance
    /// gets the window system's surface extensions, the device `VK_KHR_swapchain`, and the
    /// queue family is one that presents to the surface.
    ///
    /// Errors: those of [`Context::new`]; [`Error::Unsupported`] naming the missing instance
    /// extension, device extension or presenting queue family, or a window system that Vulkan
    /// has no surface for.
    pub fn new_for_window(
        desc: &ContextDesc,
        window: Arc<dyn Window>,
    ) -> Result<(Arc<Context>, Surface)> {
        let handle_error = |e: raw_window_handle::HandleError| {
            Error::unsupported(format!("a window handle for a Vulkan surface ({e})"))
        };
        let display = window.display_handle().map_err(handle_error)?.as_raw();
        let window_handle = window.window_handle().map_err(handle_error)?.as_raw();
        let extensions = ash_window::enumerate_required_extensions(display).map_err(|_| {
            Error::unsupported(format!("a Vulkan surface for this window system ({display:?})"))
        })?;
        // SAFETY: ash-window returns pointers to the extension names ash defines as statics.
        let instance_extensions =
            extensions.iter().map(|&name| unsafe { CStr::from_ptr(name) }).collect();
        let mut create_surface = |entry: &ash::Entry, instance: &ash::Instance| {
            // SAFETY: the handles come from a live window, which the returned Surface keeps
            // alive for as long as the surface exists.
            unsafe { ash_window::create_surface(entry, instance, display, window_handle, None) }
                .vk("vkCreateSurfaceKHR")
        };
        let present = Presentation { instance_extensions, create_surface: &mut create_surface };
        let (ctx, raw) = Context::create(desc, Some(present))?;
        let ctx = Arc::new(ctx);
        let loader = ash::khr::surface::Instance::new(ctx.entry(), ctx.instance());
        Ok((ctx.clone(), Surface { raw, loader, ctx, _window: window }))
    }
}

impl Surface {
    /// The Vulkan handle.
    pub fn raw(&self) -> vk::SurfaceKHR {
        self.raw
    }

    /// The context the surface was made with.
    pub fn context(&self) -> &Arc<Context> {
        &self.ctx
    }

    /// The surface's current capabilities (extent, image counts, usages, transforms).
    pub fn capabilities(&self) -> Result<vk::SurfaceCapabilitiesKHR> {
        // SAFETY: a surface of this instance, and the device chosen to present to it.
        unsafe {
            self.loader
                .get_physical_device_surface_capabilities(self.ctx.physical_device(), self.raw)
        }
        .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")
    }

    /// The formats and colour spaces the surface offers.
    pub fn formats(&self) -> Result<Vec<vk::SurfaceFormatKHR>> {
        // SAFETY: as for `capabilities`.
        unsafe {
            self.loader.get_physical_device_surface_formats(self.ctx.physical_device(), self.raw)
        }
        .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")
    }

    /// The present modes the surface offers.
    pub fn present_modes(&self) -> Result<Vec<vk::PresentModeKHR>> {
        // SAFETY: as for `capabilities`.
        unsafe {
            self.loader
                .get_physical_device_surface_present_modes(self.ctx.physical_device(), self.raw)
        }
        .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: ours; every swapchain of it is gone (a Swapchain owns its Surface and
        // destroys itself first).
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}
