//! The renderer: owns the passes and the uploaded scene, records a whole frame into a command
//! buffer and image of the caller's, or renders offscreen into an [`image::RgbaImage`].
//!
//! ## Frames in flight
//!
//! A host keeps up to [`RendererDesc::frames_in_flight`] (N) frames recorded or running at once:
//! frame k+1 is recorded while frame k runs. Before it records frame k, frame k−N must have
//! finished on the device (the host waits for the fence of the frame slot it reuses, as every
//! frame loop does). What that ring holds, per frame, and what is shared:
//!
//! - per frame: the timestamp queries (a pool of N × 7, frame k in slot k mod N), read without
//!   waiting by [`Renderer::timings_of`]; the frame uniforms, which travel inside the frame's
//!   command buffer (`vkCmdUpdateBuffer`), and the materials' push constants; the descriptor
//!   set that points at the host's depth buffer ([`Target::depth`]), rewritten each frame, so
//!   that a host may hand a different depth image each frame;
//! - shared: the G-buffer, shading and edge images and their descriptor sets. Each frame's first
//!   barriers wait for the previous frame's reads of them, so the GPU runs the passes of
//!   successive frames one after another — on one queue it would anyway — while the CPU records
//!   ahead. A ring of N G-buffers would cost N × the memory for no gain on one queue.
//!
//! ## Changing the scene between frames
//!
//! [`Renderer::add_mesh`], [`Renderer::remove_mesh`], [`Renderer::set_mesh_material`],
//! [`Renderer::set_material`], [`Renderer::set_lights`], [`Renderer::set_style`],
//! [`Renderer::set_view`], [`Renderer::set_scene`] and the camera of each
//! [`Renderer::record`] change what the next recorded frame draws, never a pipeline (a new
//! debug view or a wider ink window builds one pipeline, once) and never a frame already
//! recorded. Uploads happen in these calls (through the context's queue, waiting for their own
//! fence), never in `record`. What a removed mesh or a replaced scene owned is destroyed N
//! frames later, in the first `record` for which no pending frame can still read it (or when
//! the renderer goes). [`Renderer::resize`] recreates only the size-dependent images and
//! waits for the device first (the passes' descriptor sets point at those images).

mod images;
mod offscreen;
mod readback;
mod record;
mod scene_state;
mod settings;
mod uniforms;

pub use images::sized_bytes;
use images::*;
use offscreen::*;
use scene_state::*;
use settings::*;
use uniforms::*;

use std::sync::Arc;

use ash::vk;
use glam::Mat4;
use gpu_allocator::MemoryLocation;

use crate::color::srgb_to_linear;
use crate::error::{Error, Result, VkContext};
use crate::frame::inputs::{EdgeParams, ShadingInputs};
use crate::gpu::interior::{InteriorSet, MeshInterior};
pub use crate::gpu::scene::MeshId;
use crate::gpu::scene::{GpuScene, MeshBuffers, MAX_MATERIALS};
use crate::gpu::types::{bytes_of, slice_bytes, FrameUniforms, MaterialStyle};
use crate::passes::classes::{self, ClassImages, ClassesPass};
use crate::passes::composite::{
    ink_radius, water_radius, CompositeInputs, CompositePass, GroundCopy, Layers, Variant,
};
pub use crate::passes::composite::{line_colors, step_color, View};
use crate::passes::contours::{self, ContourPass, EdgeRecords};
use crate::passes::distance::{self, DistanceImages, DistancePass, Seeds};
use crate::passes::edges::{self, EdgePass};
use crate::passes::gbuffer::{self, GBuffer, GBufferPass};
use crate::passes::ground::{self, GroundPass};
use crate::passes::host_depth::{HostDepthMap, HostDepthPass};
use crate::passes::interior::{self, InteriorPass, InteriorRecords};
use crate::passes::shading::{self, ShadingPass};
use crate::passes::specks::{self, SpeckPass};
use crate::passes::strokes::StrokeStage;
use crate::passes::FrameBuffers;
use crate::scene::camera::Camera;
use crate::scene::progress::{Preparation, Stage};
use crate::scene::{Bounds, Lights, Material, Mesh, Scene};
use crate::style::{LineMethod, Style};
use crate::vk::context::Context;
use crate::vk::memory::{Buffer, Image, ImageDesc};
use crate::vk::shaders::shared;
use crate::vk::sync::{self, Access};
pub use crate::vk::target::{HostDepth, Target};

/// A host's depth buffer as values, for [`Renderer::render_with_depth`].
#[derive(Clone, Copy, Debug)]
pub struct HostDepthValues<'a> {
    /// One depth a pixel, rows top to bottom, in the convention of `view_proj` (1 or 0 where
    /// the host drew nothing: its far end).
    pub values: &'a [f32],
    /// The host's world → clip matrix ([`HostDepth::view_proj`]).
    pub view_proj: Mat4,
    /// Write gongbi's depth back ([`HostDepth::write`]).
    pub write: bool,
}

/// How to create a [`Renderer`].
#[derive(Clone, Debug)]
pub struct RendererDesc {
    /// Output size in pixels.
    pub extent: vk::Extent2D,
    /// The target images' format; `R8G8B8A8_SRGB` for [`Renderer::render`].
    pub target_format: vk::Format,
    /// The look.
    pub style: Style,
    /// How many frames the host keeps recorded or running at once (1 to
    /// [`MAX_FRAMES_IN_FLIGHT`]): frame k is recorded only once frame k − `frames_in_flight`
    /// has finished on the device. See the [module docs](self).
    pub frames_in_flight: u32,
}

/// The default of [`RendererDesc::frames_in_flight`].
pub const DEFAULT_FRAMES_IN_FLIGHT: u32 = 2;

/// The most frames in flight a renderer accepts.
pub const MAX_FRAMES_IN_FLIGHT: u32 = 16;

impl Default for RendererDesc {
    /// 1920×1080 (SPEC §8's default size), `R8G8B8A8_SRGB` (what [`Renderer::render`]
    /// needs), the default style, [`DEFAULT_FRAMES_IN_FLIGHT`].
    fn default() -> Self {
        RendererDesc {
            extent: vk::Extent2D { width: 1920, height: 1080 },
            target_format: vk::Format::R8G8B8A8_SRGB,
            style: Style::default(),
            frames_in_flight: DEFAULT_FRAMES_IN_FLIGHT,
        }
    }
}

/// A frame recorded by [`Renderer::record`]: its number, counting from 0 for the renderer's
/// first frame. [`Renderer::timings_of`] takes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId(u64);

impl FrameId {
    /// The frame's number.
    pub fn number(self) -> u64 {
        self.0
    }
}

/// Which of the optional passes a frame runs ([`Renderer::passes_run`]); a pass that does not
/// run still records its barriers, so its time in [`PassTimings`] is near zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PassesRun {
    /// The edge-detection pass: with the screen-space line method.
    pub edges: bool,
    /// The contour pass: with the object-space line method.
    pub contours: bool,
    /// The interior-line pass: when the style draws any interior line type.
    pub interior: bool,
    /// The distance field: when the wash or the water line is on.
    pub distance: bool,
}

/// GPU milliseconds per pass of the last frame, from timestamp queries.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassTimings {
    /// The G-buffer pass.
    pub gbuffer_ms: f64,
    /// Between the G-buffer and the edge pass: where the stepped-shading pass ran before the
    /// composite computed the shading; now no pass, about 0 (the field stays for comparisons
    /// with earlier figures, and a frame's shading is in `composite_ms`).
    pub shading_ms: f64,
    /// The edge-detection pass (0 when the style needs no edge flags).
    pub edges_ms: f64,
    /// The distance field (0 when the style needs none).
    pub distance_ms: f64,
    /// The object-space contours (0 with the screen-space line method).
    pub contours_ms: f64,
    /// The interior lines: suggestive contours, ridges and valleys (near 0 when the style
    /// draws none).
    pub interior_ms: f64,
    /// The speck filter (`lines.min_length`; near 0 when off).
    pub specks_ms: f64,
    /// The stroke stages (`crate::passes::strokes`) of the contours and the interior lines,
    /// within their passes' times; 0 unless [`Renderer::set_stroke_timings`] is on.
    pub strokes_ms: f64,
    /// The composite.
    pub composite_ms: f64,
    /// The whole frame, from the first pass's start to the composite's end.
    pub frame_ms: f64,
}

/// The G-buffer of the last frame read back to the host, decoded to f32 (one `[f32; 4]` per
/// pixel, rows top to bottom), for tests and pixel checks.
#[derive(Clone, Debug)]
pub struct GBufferReadback {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// xyz shading normal (smoothed by the style's `shading.smoothing`), unit, w `k_v`: as the
    /// passes decode them.
    pub normal: Vec<[f32; 4]>,
    /// xyz facet normal, unit, w material id (−1 background).
    pub facet: Vec<[f32; 4]>,
    /// The sign of n·v for the silhouette test, from the mesh's own (unsmoothed) normal: −1
    /// where it faces away from the eye, else 1 (0 on the ground).
    pub facing: Vec<f32>,
    /// x linear depth (0 background), y `k_a` as the shading pass makes it (the material
    /// table's `m.k_a` times the stored texture factor, clamped; 0 on the ground).
    pub surface: Vec<[f32; 2]>,
    /// rgb `c_d` linear as the shading pass takes it (decoded from the stored square roots, or
    /// the style's pigment on a material the model leaves unpainted), a the ambient texture's
    /// factor `t(uv)`.
    pub albedo: Vec<[f32; 4]>,
    /// Each material's `m.k_a` as the frame's material table held it, by material id: `k_a` is
    /// it times `t(uv)`, clamped.
    pub material_ambient_factors: Vec<f32>,
}

/// Timestamps per frame: before the G-buffer pass, after each of the eight passes.
const TIMESTAMPS: u32 = 13;

/// Renders scenes in the gongbi style: G-buffer → stepped shading → edge detection → composite.
pub struct Renderer {
    ctx: Arc<Context>,
    extent: vk::Extent2D,
    style: Style,
    view: View,
    /// The composite draws in classes (see [`crate::passes::classes`]).
    composite_classes: bool,
    /// Whether the G-buffer culls the back faces a view cannot see ([`Renderer::set_cull_hidden_backs`]).
    cull_hidden_backs: bool,
    /// Timestamps around the stroke stages ([`Renderer::set_stroke_timings`]).
    stroke_timings: bool,
    /// The shading the last frame's composite computed, and the model's area then: what
    /// [`Renderer::read_shaded`] has the shading pass write for it.
    shaded_from: std::cell::Cell<Option<(crate::passes::shading::Variant, Option<vk::Rect2D>)>>,
    /// The CPU time the last [`Renderer::record`] took, ms.
    last_record_ms: f64,
    frame_uniforms: Option<Buffer>,
    /// The material table: one `MaterialStyle` per material id, updated in each frame's
    /// commands.
    materials: Option<Buffer>,
    gbuffer: Option<GBufferPass>,
    shading: Option<ShadingPass>,
    edges: Option<EdgePass>,
    ground: Option<GroundPass>,
    distance: Option<DistancePass>,
    classes: Option<ClassesPass>,
    contours: Option<ContourPass>,
    interior: Option<InteriorPass>,
    /// The stroke stage both object-space line passes run (one set of pipelines).
    strokes: Option<StrokeStage>,
    specks: Option<SpeckPass>,
    silk: Option<SilkImage>,
    composite: Option<CompositePass>,
    scene: Option<SceneState>,
    /// [`TIMESTAMPS`] queries per frame in flight.
    timestamps: vk::QueryPool,
    frames_in_flight: u32,
    /// The number of the next frame [`Renderer::record`] records.
    next_frame: u64,
    /// The id the next mesh gets.
    next_mesh: u64,
    /// What the scene no longer uses, with the frame count when it was retired.
    retired: Vec<(u64, Retired)>,
    offscreen: Option<Offscreen>,
    /// The host depth's pipelines and sets, made by the first frame with a host depth.
    host_depth: Option<HostDepthPass>,
}

impl Renderer {
    /// Creates the passes for outputs of `desc.extent` in `desc.target_format`.
    pub fn new(ctx: Arc<Context>, desc: &RendererDesc) -> Result<Self> {
        check_extent(&ctx, desc.extent)?;
        desc.style.validate()?;
        if !(1..=MAX_FRAMES_IN_FLIGHT).contains(&desc.frames_in_flight) {
            return Err(Error::invalid(
                "frames_in_flight",
                format!("{} (1 to {MAX_FRAMES_IN_FLIGHT})", desc.frames_in_flight),
            ));
        }
        let mut renderer = Renderer {
            ctx: ctx.clone(),
            extent: desc.extent,
            style: desc.style.clone(),
            view: View::Final,
            composite_classes: true,
            shaded_from: std::cell::Cell::new(None),
            last_record_ms: 0.0,
            cull_hidden_backs: true,
            stroke_timings: false,
            frame_uniforms: None,
            materials: None,
            gbuffer: None,
            shading: None,
            edges: None,
            ground: None,
            distance: None,
            classes: None,
            contours: None,
            interior: None,
            strokes: None,
            specks: None,
            silk: None,
            composite: None,
            scene: None,
            timestamps: vk::QueryPool::null(),
            frames_in_flight: desc.frames_in_flight,
            next_frame: 0,
            next_mesh: 0,
            retired: Vec::new(),
            offscreen: None,
            host_depth: None,
        };
        // On failure, Drop destroys whatever was made.
        let uniforms = ctx.create_buffer(
            "frame uniforms",
            std::mem::size_of::<FrameUniforms>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
        )?;
        let uniforms_raw = uniforms.raw;
        renderer.frame_uniforms = Some(uniforms);
        let materials = ctx.create_texels(
            "material table",
            (MAX_MATERIALS * std::mem::size_of::<MaterialStyle>()) as u64,
            vk::BufferUsageFlags::TRANSFER_DST,
            vk::Format::R32G32B32A32_SFLOAT,
        )?;
        let buffers = FrameBuffers {
            frame_uniforms: uniforms_raw,
            materials: materials.raw,
            material_texels: materials.texels,
        };
        renderer.materials = Some(materials);
        let gbuffer = renderer.gbuffer.insert(GBufferPass::new(&ctx, desc.extent, uniforms_raw)?);
        let step_input = desc.style.step_input;
        renderer.shading = Some(ShadingPass::new(&ctx, &gbuffer.images, buffers, step_input)?);
        let edges = renderer.edges.insert(EdgePass::new(&ctx, &gbuffer.images, buffers)?);
        let contours = renderer.contours.insert(ContourPass::new(&ctx, &gbuffer.images, buffers)?);
        let distance = renderer.distance.insert(DistancePass::new(
            &ctx,
            edges,
            (&contours.centres, &gbuffer.images.view_depth),
            uniforms_raw,
        )?);
        let interior = renderer.interior.insert(InteriorPass::new(&ctx, &gbuffer.images, buffers)?);
        // Its pipelines only for a style that chains strokes (set_style makes them later).
        if crate::passes::strokes::needed(&desc.style) {
            renderer.strokes = Some(StrokeStage::new(&ctx)?);
        }
        let lines = specks::Lines {
            edges: edges.edges(),
            tiles: edges.tiles(),
            contours: &contours.contours,
            interior: &interior.coverage,
            centres: &contours.centres,
        };
        renderer.specks = Some(SpeckPass::new(&ctx, desc.extent, lines)?);
        let coverage = crate::passes::classes::Coverage {
            interior: &interior.coverage,
            contours: &contours.contours,
        };
        let classes = renderer.classes.insert(ClassesPass::new(&ctx, edges, coverage)?);
        let silk = renderer.silk.insert(SilkImage::load(&ctx, desc.style.silk.image.as_deref())?);
        let ground = renderer.ground.insert(GroundPass::new(&ctx, desc.extent, uniforms_raw)?);
        let inputs = CompositeInputs {
            gbuffer: &gbuffer.images,
            edges,
            distance,
            contours,
            interior,
            silk: (silk.image.view, silk.sampler),
            ground,
            classes,
            buffers,
        };
        let shade = crate::passes::shading::Variant::new(step_input);
        let variant = composite_variant(View::Final, &desc.style, desc.extent, Default::default())
            .shading(shade);
        renderer.composite = Some(CompositePass::new(&ctx, desc.target_format, &inputs, variant)?);
        let query_info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(TIMESTAMPS * desc.frames_in_flight);
        // SAFETY: a valid create info.
        renderer.timestamps =
            unsafe { ctx.device().create_query_pool(&query_info, None) }.vk("vkCreateQueryPool")?;
        Ok(renderer)
    }

    /// The CPU milliseconds the last frame's [`Renderer::record`] took (its commands recorded
    /// on the caller's thread; the submit and the wait are the caller's): what a frame costs
    /// the render thread besides them. 0 before the first frame.
    pub fn last_record_ms(&self) -> f64 {
        self.last_record_ms
    }

    /// The context the renderer draws with.
    pub fn context(&self) -> &Arc<Context> {
        &self.ctx
    }

    /// The output size.
    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// The current style.
    pub fn style(&self) -> &Style {
        &self.style
    }

    /// The bounds of the current scene.
    pub fn scene_bounds(&self) -> Option<Bounds> {
        self.scene.as_ref().map(|s| s.bounds)
    }

    /// The number of triangles of the current scene.
    pub fn triangle_count(&self) -> usize {
        self.scene.as_ref().map_or(0, |s| s.triangles)
    }

    /// How many frames may be in flight ([`RendererDesc::frames_in_flight`]).
    pub fn frames_in_flight(&self) -> u32 {
        self.frames_in_flight
    }

    fn wait_idle(&self) -> Result<()> {
        // SAFETY: a valid device.
        unsafe { self.ctx.device().device_wait_idle() }.vk("vkDeviceWaitIdle")
    }
}

impl Drop for Renderer {
    fn drop(&mut self) {
        let ctx = self.ctx.clone();
        // Whatever the result, the objects must go; a lost device destroys fine.
        let _ = self.wait_idle();
        self.free_retired(None);
        if let Some(offscreen) = self.offscreen.take() {
            destroy_offscreen(&ctx, offscreen);
        }
        if let Some(pass) = self.host_depth.take() {
            pass.destroy(&ctx);
        }
        if let Some(scene) = self.scene.take() {
            scene.gpu.destroy(&ctx);
            if let Some(records) = scene.contours {
                records.destroy(&ctx);
            }
            if let Some(records) = scene.interior {
                records.destroy(&ctx);
            }
        }
        if let Some(pass) = self.composite.take() {
            pass.destroy(&ctx);
        }
        if let Some(pass) = self.distance.take() {
            pass.destroy(&ctx);
        }
        if let Some(pass) = self.classes.take() {
            pass.destroy(&ctx);
        }
        if let Some(pass) = self.contours.take() {
            pass.destroy(&ctx);
        }
        if let Some(pass) = self.interior.take() {
            pass.destroy(&ctx);
        }
        if let Some(stage) = self.strokes.take() {
            stage.destroy(&ctx);
        }
        if let Some(pass) = self.specks.take() {
            pass.destroy(&ctx);
        }
        if let Some(silk) = self.silk.take() {
            silk.destroy(&ctx);
        }
        if let Some(pass) = self.ground.take() {
            pass.destroy(&ctx);
        }
        if let Some(pass) = self.edges.take() {
            pass.destroy(&ctx);
        }
        if let Some(pass) = self.shading.take() {
            pass.destroy(&ctx);
        }
        if let Some(pass) = self.gbuffer.take() {
            pass.destroy(&ctx);
        }
        // SAFETY: our own pool, idle.
        unsafe { ctx.device().destroy_query_pool(self.timestamps, None) };
        for buffer in [self.frame_uniforms.take(), self.materials.take()].into_iter().flatten() {
            ctx.destroy_buffer(buffer);
        }
    }
}
