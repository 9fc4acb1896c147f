//! # gongbi
//!
//! Real-time rendering of 3D meshes in the style of Chinese meticulous painting (工笔): layered
//! flat colour washes, fine uniform ink outlines and a silk ground, on raw Vulkan 1.3.
//!
//! The frame: a G-buffer pass ([`passes::gbuffer`]) → the stepped-shading pass
//! ([`passes::shading`], the paper's formula 15) → the composite ([`passes::composite`]) into
//! the caller's image. [`reference`](mod@reference) is the CPU reference of the same formulas.
//!
//! The crate is in layers, each importing only those below it (`docs/ARCHITECTURE.md` in the
//! repository draws the frame and the layers): [`vk`] (the Vulkan layer: context, memory, pipelines, barriers,
//! the host's targets), [`mod@scene`] (the CPU scene, camera, geometry and loaders), [`mod@style`],
//! [`gpu`] (the scene on the device), [`passes`] (one module per pass), [`frame`] (the
//! [`Renderer`]) and [`check`] (the CPU reference, the ground truth, the baseline). The modules'
//! earlier paths (`gongbi::renderer`, `gongbi::camera`, `gongbi::reference`, …) are
//! re-exported at the root.
//!
//! ## Two ways in
//!
//! **The crate owns the device.** [`Context::new`] loads Vulkan, creates an instance (with
//! validation when asked), picks a device and creates it; [`Renderer::render`] renders
//! offscreen and returns an [`image::RgbaImage`]:
//!
//! ```no_run
//! use std::sync::Arc;
//! # fn main() -> gongbi::Result<()> {
//! let ctx = Arc::new(gongbi::Context::new(&gongbi::ContextDesc::from_env())?);
//! let (scene, _report) = gongbi::obj::load_obj(std::path::Path::new("model.obj"))?;
//! let desc = gongbi::RendererDesc {
//!     extent: ash::vk::Extent2D { width: 640, height: 480 },
//!     target_format: ash::vk::Format::R8G8B8A8_SRGB,
//!     style: gongbi::Style::default(),
//!     frames_in_flight: 2,
//! };
//! let mut renderer = gongbi::Renderer::new(ctx, &desc)?;
//! renderer.set_scene(&scene)?;
//! let camera = gongbi::Camera::framing(&scene.bounds().unwrap(), 640.0 / 480.0);
//! renderer.render(&camera)?.save("out.png").ok();
//! # Ok(()) }
//! ```
//!
//! **The host owns the device** (an engine linking gongbi as its backend). The host creates its
//! instance with `apiVersion` 1.3 and its device with the features of
//! [`context::REQUIRED_DEVICE_FEATURES`] ([`context::enable_required_features`] sets them), hands
//! the handles to [`Context::from_raw`] — which never destroys them — and has
//! [`Renderer::record`] record the frame into its own command buffer and image, which it
//! submits itself. `examples/embed.rs` is a whole host.
//!
//! ```no_run
//! use std::sync::Arc;
//! use ash::vk;
//! # struct Host { entry: ash::Entry, instance: ash::Instance, physical_device: vk::PhysicalDevice,
//! #     device: ash::Device, queue_family: u32, queue: vk::Queue, cmd: vk::CommandBuffer,
//! #     image: vk::Image, view: vk::ImageView }
//! # fn host() -> Host { unimplemented!() }
//! # fn main() -> gongbi::Result<()> {
//! // The host, when it creates its device, chains these into its VkDeviceCreateInfo:
//! let mut features12 = vk::PhysicalDeviceVulkan12Features::default();
//! let mut features13 = vk::PhysicalDeviceVulkan13Features::default();
//! gongbi::context::enable_required_features(&mut features12, &mut features13);
//! let host: Host = host(); // its instance, device, queue, command buffer, target image
//! // SAFETY: live handles of the host, created with these features; the host destroys its
//! // device only after gongbi's context and renderer are gone, and uses its queue from one
//! // thread.
//! let ctx = Arc::new(unsafe {
//!     gongbi::Context::from_raw(gongbi::context::HostVulkan {
//!         entry: host.entry.clone(),
//!         instance: host.instance.clone(),
//!         instance_api_version: vk::API_VERSION_1_3,
//!         physical_device: host.physical_device,
//!         device: host.device.clone(),
//!         enabled_features12: &features12,
//!         enabled_features13: &features13,
//!         queue_family: host.queue_family,
//!         queue: host.queue,
//!     })
//! }?);
//! let extent = vk::Extent2D { width: 1280, height: 720 };
//! let desc = gongbi::RendererDesc {
//!     extent,
//!     target_format: vk::Format::B8G8R8A8_SRGB,
//!     frames_in_flight: 2,
//!     ..Default::default()
//! };
//! let mut renderer = gongbi::Renderer::new(ctx, &desc)?;
//! let (scene, _report) = gongbi::default_scene::load()?;
//! renderer.set_scene(&scene)?;
//! let camera = gongbi::Camera::framing(&renderer.scene_bounds().unwrap(), 1280.0 / 720.0);
//! let target = gongbi::Target {
//!     image: host.image,
//!     view: host.view,
//!     extent,
//!     format: vk::Format::B8G8R8A8_SRGB,
//!     layout_before: vk::ImageLayout::UNDEFINED,
//!     layout_after: vk::ImageLayout::PRESENT_SRC_KHR,
//!     depth: None, // or the host's depth buffer: gongbi's objects are tested against it
//! };
//! // Each frame, once the host's fence says frame k − 2 is done, with `host.cmd` recording:
//! // SAFETY: a recording primary command buffer of the device, a live colour-attachment image,
//! // frame k − frames_in_flight finished; the host submits `cmd` before any resize or drop.
//! let frame = unsafe { renderer.record(host.cmd, &target, &camera) }?;
//! // … the host records its own passes, ends `cmd`, submits it, presents …
//! if let Some(times) = renderer.timings_of(frame)? {
//!     println!("{:.2} ms", times.frame_ms); // None until the frame has run: never waits
//! }
//! # Ok(()) }
//! ```
//!
//! The camera is perspective or orthographic ([`camera::Projection`]: parallel views, as
//! scrolls and album leaves are drawn); a host hands over its own view and projection matrices
//! with [`Camera::from_matrices`] (Vulkan or y-up clip space, standard or reversed depth, a
//! finite or infinite far plane). A mesh may be drawn at several places from one upload
//! ([`scene::Mesh::instances`]).
//!
//! Drawn among a host's own geometry, gongbi's objects test against the host's depth buffer
//! ([`Target::depth`], a [`HostDepth`]: `D32_SFLOAT`, `D24_UNORM_S8_UINT`,
//! `D32_SFLOAT_S8_UINT` and the other depth formats the device can sample, standard or
//! reversed depth), so that the host's geometry hides them, colour and ink alike, with no
//! silhouette along the host's cut unless `lines.host_cuts`; gongbi writes its own depth back
//! when asked ([`HostDepth::write`]). With `background = "host"` the host's pixels show where
//! neither model nor ink is. [`passes::host_depth`] says what the image must be.
//!
//! Between frames the scene may change without rebuilding pipelines: meshes come and go
//! ([`Renderer::add_mesh`], [`Renderer::remove_mesh`]), materials, lights and the style change,
//! the camera is given to each frame; see [`renderer`] for frames in flight and when what a
//! removed mesh owned is destroyed.
//!
//! Choices this crate makes where SPEC.md says "choose" are documented where they are made:
//! G-buffer formats in [`passes::gbuffer`], curvature in [`geometry`], the `k_v` mapping in
//! [`reference::curvature_weight`], `map_Ka` as linear data with Rec. 709 luminance, point
//! lights without fall-off in [`scene::PointLight`]. A style may carry its own light rig
//! ([`style::StyleLights`]), which then lights the frame in place of the scene's lights.
//!
//! Models are OBJ ([`obj`]) or glTF 2.0 (`gltf`, cargo feature `gltf`, on by default);
//! [`load_model`] picks by the file's name. Both fill the same [`Scene`].
//!
//! Files are untrusted input: every load reads only regular files (checked on the opened file)
//! within the byte, triangle and texture-pixel limits of a [`LoadLimits`]
//! ([`obj::load_obj_with_limits`], [`load_model`]; [`obj::load_obj`] takes the defaults), each
//! refusal one line naming the file and the limit. See [`files`]. A load's peak memory is not bounded yet,
//! nor the smoothing of a huge polygon's slivers (the README's "Untrusted input").
//!
//! The cargo feature `window` (on by default) adds `surface` and `swapchain`: a context
//! that presents to a window (`Context::new_for_window`) and a swapchain with frames in
//! flight, for the winit demo (`examples/demo`). A backend that draws into its own images
//! builds with `default-features = false` and compiles no window code; the feature `cli` (on
//! by default) is the `gongbi` command line's clap and indicatif, the feature `gltf` (on by
//! default) the glTF loader.

#![warn(missing_docs)]

pub mod check;
pub mod color;
pub mod error;
pub mod frame;
pub mod gpu;
pub mod passes;
pub mod scene;
pub mod style;
pub mod vector;
pub mod vk;

// The modules' paths before the layers (and the paths the docs and the tests use): the same
// modules, re-exported.
pub use check::{bands, baseline, ground_truth, reference};
pub use frame::{inputs, renderer};
pub use gpu::{contours, scene as gpu_scene, types as gpu_types};
#[cfg(feature = "gltf")]
pub use scene::gltf;
pub use scene::{camera, default_scene, files, geometry, model, obj, progress, shapes, smoothing};
pub use style::file as style_file;
#[cfg(feature = "test-hooks")]
pub use vk::hooks;
pub use vk::{context, descriptors, memory, pipeline, shaders, sync};
#[cfg(feature = "window")]
pub use vk::{surface, swapchain};

pub use camera::Camera;
pub use context::{Context, ContextDesc, HostVulkan};
pub use error::{Error, Result};
pub use files::LoadLimits;
pub use model::load_model;
pub use progress::{Preparation, Stage};
pub use renderer::{
    FrameId, HostDepth, HostDepthValues, MeshId, Renderer, RendererDesc, Target, View,
};
pub use scene::Scene;
pub use style::Style;

/// The most directional lights a frame shades with.
pub const MAX_DIRECTIONAL_LIGHTS: usize = shaders::shared::MAX_DIRECTIONAL_LIGHTS as usize;
/// The most point lights a scene holds ([`scene::Lights::point`]).
pub const MAX_POINT_LIGHTS: usize = shaders::shared::MAX_POINT_LIGHTS as usize;
