//! One file per pass of the frame, in frame order: G-buffer → stepped shading → edge detection
//! (screen-space lines) → object-space contours (object-space lines) → distance field (when the
//! style needs it) → the composite's classes (screen-space lines) → composite, which also reads
//! the silk ground (made when the size or the silk changes).
//!
//! On a CPU driver a pixel pays for every branch of a shader and a dispatch for every
//! invocation, so the passes after the G-buffer give each pixel only the work it needs: the
//! G-buffer's stencil marks the model (the shading pass draws there only), the edge pass works
//! on the tiles the model covers, and the composite draws its classes of pixels
//! ([`classes`]) with their own pipelines.

pub mod classes;
pub mod composite;
pub mod contours;
pub mod distance;
pub mod edges;
pub mod gbuffer;
pub mod ground;
pub mod host_depth;
pub mod interior;
pub mod shading;
pub mod specks;
pub mod strokes;

/// The buffers every frame's passes read besides their images: the frame uniforms
/// (`FrameUniforms` of `glsl/shared.h`) and the material table (one `MaterialStyle` per
/// material id, the style with each material's overrides).
#[derive(Clone, Copy, Debug)]
pub struct FrameBuffers {
    /// The frame uniforms.
    pub frame_uniforms: ash::vk::Buffer,
    /// The material table.
    pub materials: ash::vk::Buffer,
    /// Its texel view (`R32G32B32A32_SFLOAT`, a `MaterialStyle` every 19 texels), which the
    /// shaders read it through (`glsl/material_table.glsl`).
    pub material_texels: ash::vk::BufferView,
}
