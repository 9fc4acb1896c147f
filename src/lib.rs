//! # gongbi
//!
//! Real-time rendering of 3D meshes in the style of Chinese meticulous painting (工笔): layered
//! flat colour washes, fine uniform ink outlines and a silk ground, on raw Vulkan 1.3.
//!
//! The frame: a G-buffer pass ([`passes::gbuffer`]) → the stepped-shading pass
//! ([`passes::shading`], the paper's formula 15) → the composite ([`passes::composite`]) into
//! the caller's image. [`reference`](mod@reference) is the CPU reference of the same formulas.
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
//! Choices this crate makes where SPEC.md says "choose" are documented where they are made:
//! G-buffer formats in [`passes::gbuffer`], curvature in [`geometry`], the `k_v` mapping in
//! [`reference::curvature_weight`], `map_Ka` as linear data with Rec. 709 luminance.
//!
//! The cargo feature `window` (on by default) adds `surface` and `swapchain`: a context
//! that presents to a window (`Context::new_for_window`) and a swapchain with frames in
//! flight, for the winit demo (`examples/demo`). A backend that draws into its own images
//! builds with `default-features = false` and compiles no window code.

#![warn(missing_docs)]

pub mod camera;
pub mod context;
pub mod default_scene;
pub mod descriptors;
pub mod error;
pub mod geometry;
pub mod gpu_scene;
pub mod gpu_types;
pub mod ground_truth;
pub mod memory;
pub mod obj;
pub mod passes;
pub mod pipeline;
pub mod reference;
pub mod renderer;
pub mod scene;
pub mod shaders;
pub mod shapes;
pub mod style;
#[cfg(feature = "window")]
pub mod surface;
#[cfg(feature = "window")]
pub mod swapchain;
pub mod sync;

pub use camera::Camera;
pub use context::{Context, ContextDesc};
pub use error::{Error, Result};
pub use renderer::{FrameId, MeshId, Renderer, RendererDesc, Target, View};
pub use scene::Scene;
pub use style::Style;

/// The most directional lights a frame shades with.
pub const MAX_DIRECTIONAL_LIGHTS: usize = shaders::shared::MAX_DIRECTIONAL_LIGHTS as usize;
