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

use std::sync::Arc;

use ash::vk;
use glam::Mat4;
use gpu_allocator::MemoryLocation;

use crate::camera::Camera;
use crate::context::Context;
use crate::error::{Error, Result, VkContext};
pub use crate::gpu_scene::MeshId;
use crate::gpu_scene::{GpuScene, MeshBuffers, MAX_MATERIALS};
use crate::gpu_types::{bytes_of, slice_bytes, FrameUniforms, MaterialStyle};
use crate::memory::{Buffer, Image, ImageDesc};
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
pub use crate::passes::host_depth::HostDepth;
use crate::passes::host_depth::{HostDepthMap, HostDepthPass};
use crate::passes::shading::{self, ShadingPass};
use crate::passes::FrameBuffers;
use crate::reference::{f16_to_f32, srgb_to_linear, EdgeParams, ShadingInputs};
use crate::scene::{Bounds, Lights, Material, Mesh, Scene};
use crate::shaders::shared;
use crate::style::{LineMethod, Style};
use crate::sync::{self, Access};

/// The image a frame is recorded into: the caller's, described by its handles.
#[derive(Clone, Copy, Debug)]
pub struct Target {
    /// The image.
    pub image: vk::Image,
    /// A 2D colour view of its first mip and layer.
    pub view: vk::ImageView,
    /// Its size; must equal the renderer's extent.
    pub extent: vk::Extent2D,
    /// Its format; must equal the renderer's target format.
    pub format: vk::Format,
    /// Its layout when the frame begins (`UNDEFINED` to discard its contents).
    pub layout_before: vk::ImageLayout,
    /// The layout the frame leaves it in.
    pub layout_after: vk::ImageLayout,
    /// The host's depth buffer, which the frame's objects are tested against (`None`: only
    /// their own); see [`crate::passes::host_depth`].
    pub depth: Option<HostDepth>,
}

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
    /// The distance field: when the wash or the water line is on.
    pub distance: bool,
}

/// GPU milliseconds per pass of the last frame, from timestamp queries.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassTimings {
    /// The G-buffer pass.
    pub gbuffer_ms: f64,
    /// The stepped-shading pass.
    pub shading_ms: f64,
    /// The edge-detection pass (0 when the style needs no edge flags).
    pub edges_ms: f64,
    /// The distance field (0 when the style needs none).
    pub distance_ms: f64,
    /// The object-space contours (0 with the screen-space line method).
    pub contours_ms: f64,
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
    /// rgb `c_d` linear (decoded from the stored square roots), a the ambient texture's
    /// factor `t(uv)`.
    pub albedo: Vec<[f32; 4]>,
    /// Each material's `m.k_a` as the frame's material table held it, by material id: `k_a` is
    /// it times `t(uv)`, clamped.
    pub material_ambient_factors: Vec<f32>,
}

/// Timestamps per frame: before the G-buffer pass, after each of the six passes.
const TIMESTAMPS: u32 = 7;

/// What the renderer keeps of the scene besides its GPU copy.
struct SceneState {
    gpu: GpuScene,
    lights: Lights,
    materials: Vec<Material>,
    bounds: Bounds,
    triangles: usize,
    /// Each drawn mesh's positions and indices, for the object-space contours' edge records.
    geometry: Vec<(MeshId, Geometry)>,
    /// The edge records of the meshes drawn, while the style's line method is `Object`.
    contours: Option<EdgeRecords>,
}

/// A mesh's positions, own shading field (normal and curvature), triangle indices and
/// material, kept on the host.
struct Geometry {
    positions: Vec<[f32; 3]>,
    field: Vec<[f32; 4]>,
    indices: Vec<u32>,
    material: usize,
    /// The mesh's instances ([`Mesh::instances`]): the positions are the mesh's own.
    instances: Vec<Mat4>,
}

impl Geometry {
    fn of(mesh: &Mesh) -> Geometry {
        Geometry {
            positions: mesh.vertices.iter().map(|v| v.position).collect(),
            field: crate::smoothing::own_field(mesh),
            indices: mesh.indices.clone(),
            material: mesh.material,
            instances: mesh.instances.clone(),
        }
    }

    /// The positions and triangles at every placement, in world coordinates (the contour
    /// pass's edges are the world's), the triangles turned over where a placement mirrors.
    fn placed(&self) -> (Vec<[f32; 3]>, Vec<u32>) {
        if self.instances.is_empty() {
            return (self.positions.clone(), self.indices.clone());
        }
        let (mut positions, mut indices) = (Vec::new(), Vec::new());
        for t in &self.instances {
            let base = positions.len() as u32;
            let world = t.as_dmat4();
            positions.extend(self.positions.iter().map(|&p| {
                world.transform_point3(glam::Vec3::from(p).as_dvec3()).as_vec3().to_array()
            }));
            let mirrored = world.determinant() < 0.0;
            for tri in self.indices.chunks_exact(3) {
                let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i + base);
                indices.extend(if mirrored { [a, c, b] } else { [a, b, c] });
            }
        }
        (positions, indices)
    }
}

/// The edge records of `geometry` on the GPU (none without edges).
fn edge_records(ctx: &Context, geometry: &[(MeshId, Geometry)]) -> Result<Option<EdgeRecords>> {
    let placed: Vec<_> = geometry.iter().map(|(_, g)| (g.placed(), g.material)).collect();
    let meshes = placed.iter().map(|((p, i), m)| (p.iter().copied(), &i[..], *m));
    let edges = crate::contours::records(meshes).ok_or_else(|| {
        Error::invalid("scene", "too many distinct positions for the contour pass (2^30)")
    })?;
    EdgeRecords::new(ctx, &edges)
}

/// Warns (the `log` crate) of each `[materials."NAME"]` table of `style` that names none of
/// `materials`: a typo, or a style meant for another model.
fn warn_unknown_materials(style: &Style, materials: &[Material]) {
    let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
    for name in style.unknown_materials(&names) {
        log::warn!(
            "the style's [materials.{}] names no material of the scene",
            crate::style_file::quote_key(name)
        );
    }
}

/// The shading field of every drawn mesh of `scene` smoothed by `smoothing`, uploaded.
fn smoothed_fields(
    ctx: &Context,
    scene: &SceneState,
    smoothing: f32,
) -> Result<crate::gpu_scene::NewShading> {
    let fields: Vec<(MeshId, Vec<[f32; 4]>)> =
        crate::smoothing::parallel_map(&scene.geometry, |(id, g)| {
            let field =
                crate::smoothing::smooth_field(&g.positions, &g.field, &g.indices, smoothing);
            (*id, field)
        });
    let fields: Vec<(MeshId, &[[f32; 4]])> = fields.iter().map(|(id, f)| (*id, &f[..])).collect();
    scene.gpu.upload_shading(ctx, &fields, smoothing)
}

impl SceneState {
    /// Recomputes the bounds and triangle count after meshes came or went (an empty scene
    /// keeps its last bounds, for the depth view's range).
    fn refresh(&mut self) {
        let draws = &self.gpu.draws;
        let instances = |d: &crate::gpu_scene::Draw| {
            d.instances.map_or(1, |i| (i.direct + i.mirrored) as usize)
        };
        self.triangles = draws.iter().map(|d| d.index_count as usize / 3 * instances(d)).sum();
        let union = draws
            .iter()
            .map(|d| d.bounds)
            .reduce(|a, b| Bounds { min: a.min.min(b.min), max: a.max.max(b.max) });
        if let Some(bounds) = union {
            self.bounds = bounds;
        }
    }
}

/// GPU objects no frame recorded from now on uses, destroyed once the frames that may are done.
enum Retired {
    Scene(Box<GpuScene>),
    Mesh(Box<MeshBuffers>),
    Contours(EdgeRecords),
    Buffers(Vec<crate::memory::Buffer>),
}

impl Retired {
    fn destroy(self, ctx: &Context) {
        match self {
            Retired::Scene(scene) => scene.destroy(ctx),
            Retired::Mesh(buffers) => buffers.destroy(ctx),
            Retired::Buffers(buffers) => buffers.into_iter().for_each(|b| ctx.destroy_buffer(b)),
            Retired::Contours(records) => records.destroy(ctx),
        }
    }
}

/// Whether objects retired when `stamp` frames had been recorded (frames `0..stamp` may read
/// them) are free once frame `frame` is being recorded with `in_flight` frames in flight: by
/// the record contract, frames up to `frame − in_flight` have finished.
fn retired_is_free(stamp: u64, frame: u64, in_flight: u64) -> bool {
    stamp == 0 || frame + 1 >= stamp + in_flight
}

/// The style's silk image on the GPU (or one white texel when it names none).
struct SilkImage {
    path: Option<std::path::PathBuf>,
    image: Image,
    sampler: vk::Sampler,
    size: (u32, u32),
    /// The mean colour, linear.
    mean: [f32; 3],
}

impl SilkImage {
    fn load(ctx: &Context, path: Option<&std::path::Path>) -> Result<Self> {
        let (rgba, size) = match path {
            Some(path) => {
                let cannot =
                    |e: String| Error::asset(path, format!("cannot read the silk image: {e}"));
                let limit = crate::files::LoadLimits::default().max_image_bytes;
                let raise = crate::files::IMAGE_LIMIT;
                let bytes =
                    crate::files::read_regular(path, limit, raise).map_err(|e| cannot(e.into()))?;
                let image =
                    image::load_from_memory(&bytes).map_err(|e| cannot(e.to_string()))?.to_rgba8();
                let size = image.dimensions();
                (image.into_raw(), size)
            }
            None => (vec![255; 4], (1, 1)),
        };
        let texels = (size.0 as usize * size.1 as usize).max(1);
        let mut mean = [0f64; 3];
        for texel in rgba.chunks_exact(4) {
            for c in 0..3 {
                mean[c] += srgb_to_linear(texel[c] as f32 / 255.0) as f64 / texels as f64;
            }
        }
        let desc = ImageDesc::new_2d(
            vk::Format::R8G8B8A8_SRGB,
            vk::Extent2D { width: size.0, height: size.1 },
        );
        let image = ctx.upload_image("silk image", desc, &rgba)?;
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::LINEAR)
            .min_filter(vk::Filter::LINEAR)
            .address_mode_u(vk::SamplerAddressMode::REPEAT)
            .address_mode_v(vk::SamplerAddressMode::REPEAT)
            .address_mode_w(vk::SamplerAddressMode::REPEAT)
            .max_lod(0.0);
        // SAFETY: a valid create info.
        match unsafe { ctx.device().create_sampler(&info, None) } {
            Ok(sampler) => Ok(SilkImage {
                path: path.map(|p| p.to_path_buf()),
                image,
                sampler,
                size,
                mean: mean.map(|m| m as f32),
            }),
            Err(result) => {
                ctx.destroy_image(image);
                Err(Error::Vulkan { call: "vkCreateSampler", result })
            }
        }
    }

    fn destroy(self, ctx: &Context) {
        // SAFETY: ours; the GPU is done with it (callers wait first).
        unsafe { ctx.device().destroy_sampler(self.sampler, None) };
        ctx.destroy_image(self.image);
    }
}

/// The offscreen target of [`Renderer::render`], kept between frames of one size.
struct Offscreen {
    target: Image,
    /// The ground as the composite paints it, copied into `target` before each frame's
    /// composite (see [`GroundCopy`]).
    ground: Image,
    readback: Buffer,
    /// The host depth of [`Renderer::render_with_depth`] (`D32_SFLOAT`) and its upload and
    /// readback buffer, made by its first call.
    depth: Option<(Image, Buffer)>,
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    fence: vk::Fence,
}

/// Renders scenes in the gongbi style: G-buffer → stepped shading → edge detection → composite.
pub struct Renderer {
    ctx: Arc<Context>,
    extent: vk::Extent2D,
    style: Style,
    view: View,
    /// The composite draws in classes (see [`crate::passes::classes`]).
    composite_classes: bool,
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

/// The composite pipeline a frame of `view` with `style` at `extent` needs, `per_material`
/// when the materials differ ([`materials_differ`]).
fn composite_variant(
    view: View,
    style: &Style,
    extent: vk::Extent2D,
    per_material: bool,
) -> Variant {
    let radius = ink_radius([style.widest_line(extent.height), 0.0, 0.0]);
    let object_lines = style.lines.method == LineMethod::Object;
    Variant::new(view, radius, Layers::of(style), object_lines)
        .per_material(per_material)
        .water_radius(water_radius(style, extent.height))
}

impl Renderer {
    /// The composite variant of the renderer's next frames with `style` at `extent`.
    fn composite_variant(
        &self,
        view: View,
        style: &Style,
        extent: vk::Extent2D,
        per_material: bool,
    ) -> Variant {
        composite_variant(view, style, extent, per_material).classes(self.composite_classes)
    }

    /// Whether the composite draws in classes (the default: see [`crate::passes::classes`]),
    /// or every pixel with one pipeline that computes everything. The picture is the same bit
    /// for bit (`tests/classes.rs`); off is for checking that, and for measuring what the
    /// classes save (`gongbi bench --no-classes`). The first frame after a change builds the
    /// pipelines it needs.
    pub fn set_composite_classes(&mut self, classes: bool) -> Result<()> {
        let previous = std::mem::replace(&mut self.composite_classes, classes);
        if let Err(e) = self.prepare_composite(self.view, &self.style.clone(), self.extent) {
            self.composite_classes = previous;
            return Err(e);
        }
        Ok(())
    }
}

/// The entries of the material table for `materials` as `style` paints them on an output
/// `height` pixels high: each material's style (the style with its overrides) and `m.k_a`.
fn material_table_of(style: &Style, materials: &[Material], height: u32) -> Vec<MaterialStyle> {
    materials
        .iter()
        .take(MAX_MATERIALS)
        .map(|material| {
            let mut entry = material_style(&style.resolve(&material.name), height);
            entry.factors[0] = style.ambient_factor(material).clamp(0.0, 1.0);
            entry
        })
        .collect()
}

/// Whether `materials` are painted differently by `style` (their entries of the material
/// table differ, compared at 1080 p): the passes then read each pixel's entry, a gather per
/// vec4 on a CPU driver, instead of the frame's one entry.
fn materials_differ(style: &Style, materials: &[Material]) -> bool {
    let table = material_table_of(style, materials, 1080);
    table.first().is_some_and(|first| table.iter().any(|e| e != first))
}

/// The most levels of the step function of `style` and of any of `materials`' overrides.
fn step_levels(style: &Style, materials: &[Material]) -> usize {
    let levels = materials.iter().map(|m| style.resolve(&m.name).steps.levels.len());
    levels.fold(style.steps.levels.len(), usize::max)
}

fn check_extent(ctx: &Context, extent: vk::Extent2D) -> Result<()> {
    let max = ctx.info().max_image_dimension_2d;
    if extent.width == 0 || extent.height == 0 || extent.width > max || extent.height > max {
        return Err(Error::invalid(
            "output size",
            format!("{}x{} (each side 1 to {max})", extent.width, extent.height),
        ));
    }
    // Before anything is allocated: the images of this size must fit the device's memory.
    let needed = sized_bytes(extent);
    let available = ctx.info().device_memory_bytes;
    if available > 0 && needed > available {
        return Err(Error::invalid(
            "output size",
            format!(
                "{}x{} needs {:.1} GB of images, the device has {:.1} GB",
                extent.width,
                extent.height,
                needed as f64 / 1e9,
                available as f64 / 1e9
            ),
        ));
    }
    Ok(())
}

/// The bytes of a texel of the formats the renderer's images use.
fn texel_bytes(format: vk::Format) -> u64 {
    match format {
        vk::Format::R8_UNORM => 1,
        vk::Format::R16G16B16A16_SFLOAT
        | vk::Format::R32G32_SFLOAT
        | vk::Format::D32_SFLOAT_S8_UINT => 8,
        _ => 4,
    }
}

/// The bytes of every image and buffer whose size follows the output's, at `extent`: the
/// passes' images and [`Renderer::render`]'s target and readback.
pub fn sized_bytes(extent: vk::Extent2D) -> u64 {
    let formats = gbuffer::COLOR_FORMATS.into_iter().chain([
        vk::Format::D32_SFLOAT_S8_UINT,
        shading::SHADED_FORMAT,
        edges::EDGES_FORMAT,
        ground::GROUND_FORMAT,
        contours::CONTOURS_FORMAT,
        contours::CENTRES_FORMAT,
        vk::Format::R8G8B8A8_SRGB,
    ]);
    // The readback buffer of `render`: 4 bytes a pixel.
    let per_pixel: u64 = formats.map(texel_bytes).sum::<u64>() + 4;
    // The distance field: two quarter-resolution seed images and the line mask, 4 bytes a
    // texel each.
    let quarter = distance::seeds_extent(extent);
    let mask = distance::mask_extent(extent);
    let field = 4
        * (2 * u64::from(quarter.width) * u64::from(quarter.height)
            + u64::from(mask.width) * u64::from(mask.height));
    per_pixel * u64::from(extent.width) * u64::from(extent.height) + field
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
            frame_uniforms: None,
            materials: None,
            gbuffer: None,
            shading: None,
            edges: None,
            ground: None,
            distance: None,
            classes: None,
            contours: None,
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
        let materials = ctx.create_buffer(
            "material table",
            (MAX_MATERIALS * std::mem::size_of::<MaterialStyle>()) as u64,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
        )?;
        let buffers = FrameBuffers { frame_uniforms: uniforms_raw, materials: materials.raw };
        renderer.materials = Some(materials);
        let gbuffer = renderer.gbuffer.insert(GBufferPass::new(&ctx, desc.extent, uniforms_raw)?);
        let step_input = desc.style.step_input;
        let shading =
            renderer.shading.insert(ShadingPass::new(&ctx, &gbuffer.images, buffers, step_input)?);
        let edges = renderer.edges.insert(EdgePass::new(&ctx, &gbuffer.images, buffers)?);
        let contours =
            renderer.contours.insert(ContourPass::new(&ctx, &gbuffer.images, uniforms_raw)?);
        let distance = renderer.distance.insert(DistancePass::new(
            &ctx,
            edges,
            &contours.centres,
            uniforms_raw,
        )?);
        let classes = renderer.classes.insert(ClassesPass::new(&ctx, edges)?);
        let silk = renderer.silk.insert(SilkImage::load(&ctx, desc.style.silk.image.as_deref())?);
        let ground = renderer.ground.insert(GroundPass::new(&ctx, desc.extent, uniforms_raw)?);
        let inputs = CompositeInputs {
            gbuffer: &gbuffer.images,
            shading,
            edges,
            distance,
            contours,
            silk: (silk.image.view, silk.sampler),
            ground,
            classes,
            buffers,
        };
        let variant = composite_variant(View::Final, &desc.style, desc.extent, false);
        renderer.composite = Some(CompositePass::new(&ctx, desc.target_format, &inputs, variant)?);
        let query_info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(TIMESTAMPS * desc.frames_in_flight);
        // SAFETY: a valid create info.
        renderer.timestamps =
            unsafe { ctx.device().create_query_pool(&query_info, None) }.vk("vkCreateQueryPool")?;
        Ok(renderer)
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

    /// Uploads a scene, replacing the previous one (and every mesh added to it). Frames
    /// recorded before still draw the old scene; it is destroyed once they are done (see the
    /// [module docs](self)). The scene's meshes with triangles get new [`MeshId`]s, in scene
    /// order: [`Renderer::mesh_ids`].
    ///
    /// The renderer keeps a host copy of each mesh's positions and indices (12 bytes a vertex
    /// and 12 a triangle), whatever the style, so that object-space lines
    /// ([`crate::style::LineMethod::Object`]) can be switched on at any time; with them on,
    /// this also builds and uploads the scene's edge records.
    pub fn set_scene(&mut self, scene: &Scene) -> Result<()> {
        let bounds = scene.bounds().ok_or_else(|| Error::invalid("scene", "no vertices"))?;
        self.prepare_shading(&self.style.clone(), Some(&scene.lights), &scene.materials)?;
        self.prepare_composite_for(self.view, &self.style.clone(), self.extent, &scene.materials)?;
        let layout = self.gbuffer.as_ref().map(|g| g.material_layout).unwrap_or_default();
        let gpu = GpuScene::new(&self.ctx, scene, &self.style, layout, MeshId(self.next_mesh))?;
        let features: Vec<_> = gpu.draws.iter().map(|d| gpu.features(d)).collect();
        if let Err(e) = self.prepare_gbuffer(&features) {
            gpu.destroy(&self.ctx);
            return Err(e);
        }
        // The drawn meshes, in the order GpuScene gave them ids.
        let drawn = scene.meshes.iter().filter(|m| !m.indices.is_empty() && !m.vertices.is_empty());
        let geometry: Vec<_> =
            gpu.draws.iter().zip(drawn).map(|(d, m)| (d.mesh, Geometry::of(m))).collect();
        let contours = match self.style.lines.method {
            LineMethod::Object => match edge_records(&self.ctx, &geometry) {
                Ok(records) => records,
                Err(e) => {
                    gpu.destroy(&self.ctx);
                    return Err(e);
                }
            },
            LineMethod::Screen => None,
        };
        self.next_mesh += gpu.draws.len() as u64;
        if let Some(old) = self.scene.take() {
            self.retire_scene(old);
        }
        warn_unknown_materials(&self.style, &scene.materials);
        self.scene = Some(SceneState {
            gpu,
            lights: scene.lights.clone(),
            materials: scene.materials.clone(),
            bounds,
            triangles: scene.triangle_count(),
            geometry,
            contours,
        });
        Ok(())
    }

    /// The meshes drawn, in drawing order: those of [`Renderer::set_scene`] that have
    /// triangles, then those added since.
    pub fn mesh_ids(&self) -> Vec<MeshId> {
        self.scene.as_ref().map_or_else(Vec::new, |s| s.gpu.draws.iter().map(|d| d.mesh).collect())
    }

    /// Adds a mesh to the scene from the next recorded frame on: uploads its vertices and
    /// indices into buffers of its own (waiting for the upload) and returns its id.
    /// `mesh.material` indexes the materials of the scene given to [`Renderer::set_scene`].
    ///
    /// Errors: [`Error::Invalid`] without a scene, or for a mesh without triangles, with an
    /// index out of range, a material that does not exist or a non-finite vertex.
    pub fn add_mesh(&mut self, mesh: &Mesh) -> Result<MeshId> {
        let Some(scene) = self.scene.as_mut() else {
            return Err(Error::invalid("add_mesh", "no scene yet (call set_scene first)"));
        };
        let what = format!("mesh {}", mesh.name);
        crate::gpu_scene::validate_mesh(mesh, &what, scene.materials.len())?;
        let id = MeshId(self.next_mesh);
        scene.gpu.add_mesh(&self.ctx, mesh, id)?;
        self.next_mesh += 1;
        scene.geometry.push((id, Geometry::of(mesh)));
        scene.refresh();
        let features = scene.gpu.draws.last().map(|d| scene.gpu.features(d));
        let prepared = self.prepare_gbuffer(features.as_slice());
        if let Err(e) = prepared.and_then(|()| self.refresh_contours()) {
            // Back to the scene as it was: the mesh's buffers go once no frame reads them.
            self.remove_mesh(id)?;
            return Err(e);
        }
        Ok(id)
    }

    /// Builds the G-buffer pipelines for draws of `features`, those not built before.
    fn prepare_gbuffer(&mut self, features: &[crate::passes::gbuffer::DrawFeatures]) -> Result<()> {
        let Some(gbuffer) = self.gbuffer.as_mut() else { return Ok(()) };
        for &f in features {
            gbuffer.prepare(self.ctx.device(), f)?;
        }
        Ok(())
    }

    /// Removes a mesh from the scene from the next recorded frame on. Its buffers (if it was
    /// added by [`Renderer::add_mesh`]) are destroyed once no recorded frame can still read
    /// them; a mesh of [`Renderer::set_scene`] shares the scene's buffers, which go with the
    /// scene. Errors: [`Error::Invalid`] for a mesh not in the scene (never added, already
    /// removed, or of a replaced scene).
    pub fn remove_mesh(&mut self, id: MeshId) -> Result<()> {
        let removed = self.scene.as_mut().and_then(|scene| {
            let removed = scene.gpu.remove_mesh(id)?;
            scene.geometry.retain(|(mesh, _)| *mesh != id);
            scene.refresh();
            Some(removed)
        });
        match removed {
            None => return Err(Error::invalid("mesh", format!("{id:?} is not in the scene"))),
            Some(None) => {}
            Some(Some(buffers)) => self.retire(Retired::Mesh(Box::new(buffers))),
        }
        // The mesh is gone whatever happens here; without new records the old ones would
        // still draw its lines, so they go too.
        self.refresh_contours()
    }

    /// Rebuilds the contour records from the scene's meshes when the line method is `Object`
    /// (and drops them otherwise), retiring the old ones. On failure there are none: the
    /// frames draw no object-space lines until the next successful call.
    fn refresh_contours(&mut self) -> Result<()> {
        let Some(scene) = self.scene.as_mut() else { return Ok(()) };
        let old = scene.contours.take();
        let new = match self.style.lines.method {
            LineMethod::Object => edge_records(&self.ctx, &scene.geometry),
            LineMethod::Screen => Ok(None),
        };
        if let Some(old) = old {
            self.retire(Retired::Contours(old));
        }
        if let Some(scene) = self.scene.as_mut() {
            scene.contours = new?;
        }
        Ok(())
    }

    /// Retires everything a replaced scene owns on the GPU.
    fn retire_scene(&mut self, old: SceneState) {
        self.retire(Retired::Scene(Box::new(old.gpu)));
        if let Some(records) = old.contours {
            self.retire(Retired::Contours(records));
        }
    }

    /// Draws mesh `id` with material `material` (an index into the scene's materials) from
    /// the next recorded frame on. With object-space lines this rebuilds the edge records (the
    /// material boundaries move), an upload; on its failure the mesh keeps its material.
    pub fn set_mesh_material(&mut self, id: MeshId, material: usize) -> Result<()> {
        let scene = self.scene.as_mut().ok_or_else(|| Error::invalid("mesh", "no scene yet"))?;
        if material >= scene.materials.len() {
            return Err(Error::invalid("material", format!("{material} does not exist")));
        }
        let draw = scene
            .gpu
            .draws
            .iter_mut()
            .find(|d| d.mesh == id)
            .ok_or_else(|| Error::invalid("mesh", format!("{id:?} is not in the scene")))?;
        let previous = std::mem::replace(&mut draw.material, material);
        if let Some((_, geometry)) = scene.geometry.iter_mut().find(|(mesh, _)| *mesh == id) {
            geometry.material = material;
        }
        if previous == material {
            return Ok(());
        }
        // The object-space material boundaries move with it.
        match self.refresh_contours() {
            Ok(()) => Ok(()),
            Err(e) => {
                // Back to the previous material (and its records: the rebuild made none).
                self.set_mesh_material(id, previous)?;
                Err(e)
            }
        }
    }

    /// Changes material `index` of the scene (its colour, ambient factor and name) from the
    /// next recorded frame on, with no upload (and a pipeline built only the first time the
    /// scene's materials come to be painted differently). Its textures cannot change this way (they are
    /// bound when the scene is uploaded): a `material` whose `diffuse_texture` or
    /// `ambient_texture` differs from the scene's is an [`Error::Invalid`]; use
    /// [`Renderer::set_scene`] for that.
    pub fn set_material(&mut self, index: usize, material: &Material) -> Result<()> {
        let scene =
            self.scene.as_mut().ok_or_else(|| Error::invalid("material", "no scene yet"))?;
        let Some(current) = scene.materials.get(index) else {
            return Err(Error::invalid("material", format!("{index} does not exist")));
        };
        if (current.diffuse_texture, current.ambient_texture)
            != (material.diffuse_texture, material.ambient_texture)
        {
            return Err(Error::invalid(
                format!("material {index} ({})", material.name),
                "its textures change only with set_scene",
            ));
        }
        // The pipelines that read each pixel's material, if the materials now differ and none
        // were built before (once).
        let mut materials = scene.materials.clone();
        materials[index] = material.clone();
        let lights = scene.lights.clone();
        self.prepare_shading(&self.style.clone(), Some(&lights), &materials)?;
        self.prepare_composite_for(self.view, &self.style.clone(), self.extent, &materials)?;
        let scene =
            self.scene.as_mut().ok_or_else(|| Error::invalid("material", "no scene yet"))?;
        scene.gpu.set_material(index, material)?;
        scene.materials[index] = material.clone();
        Ok(())
    }

    /// Hands `retired` over for destruction once the frames recorded so far are done.
    fn retire(&mut self, retired: Retired) {
        if self.next_frame == 0 {
            retired.destroy(&self.ctx);
        } else {
            self.retired.push((self.next_frame, retired));
        }
    }

    /// Destroys what no pending frame can read while frame `frame` is being recorded (all of
    /// it with `None`: the device is idle).
    fn free_retired(&mut self, frame: Option<u64>) {
        let in_flight = self.frames_in_flight as u64;
        let (free, keep): (Vec<_>, Vec<_>) = std::mem::take(&mut self.retired)
            .into_iter()
            .partition(|(stamp, _)| frame.map_or(true, |f| retired_is_free(*stamp, f, in_flight)));
        self.retired = keep;
        for (_, retired) in free {
            retired.destroy(&self.ctx);
        }
    }

    /// Replaces the scene's lights (no upload). While the style has its own rig
    /// ([`Style::lights`](crate::style::Style::lights)), frames are lit by that instead.
    pub fn set_lights(&mut self, lights: &Lights) -> Result<()> {
        crate::gpu_scene::validate_lights(lights)?;
        let materials = self.materials().to_vec();
        self.prepare_shading(&self.style.clone(), Some(lights), &materials)?;
        if let Some(scene) = &mut self.scene {
            scene.lights = lights.clone();
        }
        Ok(())
    }

    /// The scene's materials (none without a scene).
    fn materials(&self) -> &[Material] {
        self.scene.as_ref().map_or(&[], |s| &s.materials[..])
    }

    /// The shading variant a frame of `style` lit by `scene_lights` (the scene's, unless the
    /// style has its own rig) with `materials` needs.
    fn shading_variant(
        style: &Style,
        scene_lights: Option<&Lights>,
        materials: &[Material],
    ) -> shading::Variant {
        // The point and directional intensities, in slot order.
        let (points, directional): (Vec<f32>, Vec<f32>) = match (&style.lights, scene_lights) {
            (Some(rig), _) => (
                rig.point.iter().map(|l| l.intensity).collect(),
                rig.directional.iter().map(|l| l.intensity).collect(),
            ),
            (None, Some(lights)) => (
                lights.point.iter().map(|l| l.intensity).collect(),
                lights.directional.iter().map(|l| l.intensity).collect(),
            ),
            (None, None) => (Vec::new(), Vec::new()),
        };
        // The slots up to the last lit one (as the frame uniforms fill them).
        let used = |intensities: Vec<f32>, max: u32| {
            let lit = &intensities[..intensities.len().min(max as usize)];
            lit.iter().rposition(|&i| i > 0.0).map_or(0, |j| j + 1)
        };
        shading::Variant {
            step_input: style.step_input,
            points: used(points, shared::MAX_POINT_LIGHTS),
            directional: used(directional, shared::MAX_DIRECTIONAL_LIGHTS),
            levels: step_levels(style, materials),
            per_material: materials_differ(style, materials),
        }
    }

    /// Builds the shading pipeline a frame of `style` lit by `scene_lights` with `materials`
    /// needs, if it is new.
    fn prepare_shading(
        &mut self,
        style: &Style,
        scene_lights: Option<&Lights>,
        materials: &[Material],
    ) -> Result<()> {
        let variant = Self::shading_variant(style, scene_lights, materials);
        match &mut self.shading {
            Some(shading) => shading.prepare(self.ctx.device(), variant),
            None => Ok(()),
        }
    }

    /// Changes the style for the next frame. Only a pipeline not built before is built (once):
    /// a composite for line widths that need a wider ink window than any used before or for
    /// other layers, a shading pass for another step input or more point lights.
    ///
    /// A new silk image is loaded here (an unreadable one is an error naming it, and the style
    /// in use is kept), and then the device is waited for while the composite is pointed at it.
    pub fn set_style(&mut self, style: Style) -> Result<()> {
        style.validate()?;
        self.prepare_composite(self.view, &style, self.extent)?;
        let lights = self.scene.as_ref().map(|s| s.lights.clone());
        let materials = self.materials().to_vec();
        self.prepare_shading(&style, lights.as_ref(), &materials)?;
        // A change to the object-space method makes the scene's contour records first.
        let method_changed = style.lines.method != self.style.lines.method;
        let records = match (&self.scene, method_changed, style.lines.method) {
            (Some(scene), true, LineMethod::Object) => edge_records(&self.ctx, &scene.geometry)?,
            _ => None,
        };
        // A smoothing the shading fields do not hold makes them anew (a style without
        // smoothing does not read them).
        let smoothing = style.shading.smoothing;
        let shading = match &self.scene {
            Some(scene) if smoothing > 0.0 && smoothing != scene.gpu.smoothing => {
                match smoothed_fields(&self.ctx, scene, style.shading.smoothing) {
                    Ok(shading) => Some(shading),
                    Err(e) => {
                        if let Some(records) = records {
                            records.destroy(&self.ctx);
                        }
                        return Err(e);
                    }
                }
            }
            _ => None,
        };
        let current = self.silk.as_ref().and_then(|s| s.path.clone());
        if style.silk.image != current {
            let silk =
                SilkImage::load(&self.ctx, style.silk.image.as_deref()).and_then(|silk| match self
                    .wait_idle()
                {
                    Ok(()) => Ok(silk),
                    Err(e) => {
                        silk.destroy(&self.ctx);
                        Err(e)
                    }
                });
            let silk = match silk {
                Ok(silk) => silk,
                Err(e) => {
                    if let Some(records) = records {
                        records.destroy(&self.ctx);
                    }
                    if let Some(shading) = shading {
                        shading.destroy(&self.ctx);
                    }
                    return Err(e);
                }
            };
            if let Some(old) = self.silk.replace(silk) {
                old.destroy(&self.ctx);
            }
            self.write_composite_set();
        }
        if let Some(scene) = &mut self.scene {
            warn_unknown_materials(&style, &scene.materials);
            if let Some(shading) = shading {
                let old = scene.gpu.use_shading(shading);
                self.retire(Retired::Buffers(old));
            }
        }
        if method_changed {
            let old = self
                .scene
                .as_mut()
                .and_then(|scene| std::mem::replace(&mut scene.contours, records));
            if let Some(old) = old {
                self.retire(Retired::Contours(old));
            }
        }
        self.style = style;
        Ok(())
    }

    /// Points the composite at the passes' current images and the silk image.
    fn write_composite_set(&self) {
        let buffers = self.frame_buffers();
        if let (
            Some(g),
            Some(s),
            Some(e),
            Some(d),
            Some(k),
            Some(c),
            Some(silk),
            Some(ground),
            Some(classes),
        ) = (
            &self.gbuffer,
            &self.shading,
            &self.edges,
            &self.distance,
            &self.contours,
            &self.composite,
            &self.silk,
            &self.ground,
            &self.classes,
        ) {
            let inputs = CompositeInputs {
                gbuffer: &g.images,
                shading: s,
                edges: e,
                distance: d,
                contours: k,
                silk: (silk.image.view, silk.sampler),
                ground,
                classes,
                buffers,
            };
            c.write_set(self.ctx.device(), &inputs);
        }
    }

    /// The frame uniforms and the material table.
    fn frame_buffers(&self) -> FrameBuffers {
        FrameBuffers {
            frame_uniforms: self.frame_uniforms.as_ref().map(|b| b.raw).unwrap_or_default(),
            materials: self.materials.as_ref().map(|b| b.raw).unwrap_or_default(),
        }
    }

    /// Chooses what the next frames show. The first use of a debug view builds its pipeline.
    pub fn set_view(&mut self, view: View) -> Result<()> {
        self.prepare_composite(view, &self.style.clone(), self.extent)?;
        self.view = view;
        Ok(())
    }

    /// Builds the composite pipeline a frame with these settings needs, if it is new.
    fn prepare_composite(&mut self, view: View, style: &Style, extent: vk::Extent2D) -> Result<()> {
        let materials = self.materials().to_vec();
        self.prepare_composite_for(view, style, extent, &materials)
    }

    /// [`Renderer::prepare_composite`] for a scene of `materials`.
    fn prepare_composite_for(
        &mut self,
        view: View,
        style: &Style,
        extent: vk::Extent2D,
        materials: &[Material],
    ) -> Result<()> {
        let per_material = materials_differ(style, materials);
        let variant = self.composite_variant(view, style, extent, per_material);
        match &mut self.composite {
            Some(composite) => composite.prepare(self.ctx.device(), variant),
            None => Ok(()),
        }
    }

    /// Recreates the size-dependent images for a new output size. Waits for the GPU.
    pub fn resize(&mut self, extent: vk::Extent2D) -> Result<()> {
        check_extent(&self.ctx, extent)?;
        if extent == self.extent {
            return Ok(());
        }
        self.prepare_composite(self.view, &self.style.clone(), extent)?;
        self.wait_idle()?;
        self.free_retired(None);
        let ctx = &self.ctx;
        let buffers = self.frame_buffers();
        let uniforms = buffers.frame_uniforms;
        // Every new image first, so that a failure changes nothing.
        let images = SizedImages::create(ctx, extent)?;
        if let (Some(g), Some(s), Some(e), Some(d), Some(k), Some(ground), Some(classes)) = (
            &mut self.gbuffer,
            &mut self.shading,
            &mut self.edges,
            &mut self.distance,
            &mut self.contours,
            &mut self.ground,
            &mut self.classes,
        ) {
            g.replace_images(ctx, images.gbuffer);
            s.replace_image(ctx, images.shaded, &g.images, buffers);
            e.replace_images(ctx, images.edges, &g.images, buffers);
            k.replace_images(ctx, images.contours, &g.images, uniforms);
            d.replace_images(ctx, images.distance, e, &k.centres, uniforms);
            classes.replace_images(ctx, images.classes, e);
            ground.replace_image(ctx, images.ground, uniforms);
            self.write_composite_set();
        } else {
            images.destroy(ctx);
        }
        if let Some(offscreen) = self.offscreen.take() {
            destroy_offscreen(ctx, offscreen);
        }
        self.extent = extent;
        Ok(())
    }

    /// The shading inputs of a frame seen by `camera`: what the shading pass computes with. The
    /// lights are the style's rig where it has one, else the scene's.
    pub fn shading_inputs(&self, camera: &Camera) -> ShadingInputs {
        let view = camera.view();
        let lights = match &self.style.lights {
            Some(rig) => rig.to_lights(camera),
            None => self.scene.as_ref().map(|s| s.lights.clone()).unwrap_or_default(),
        };
        let mut inputs = ShadingInputs::new(&lights, view, &self.style);
        if let Some(scene) = &self.scene {
            inputs.material_steps =
                scene.materials.iter().map(|m| self.style.resolve(&m.name).steps).collect();
        }
        inputs
    }

    /// The edge-detection inputs of a frame seen by `camera`.
    pub fn edge_params(&self, camera: &Camera) -> EdgeParams {
        EdgeParams::new(&self.style.lines, camera, self.extent)
    }

    /// Each material's line widths in pixels at this output size (silhouette, crease,
    /// material boundary; 0 when off), by material id: what the composite draws the
    /// screen-space ink with ([`crate::reference::ink_coverage`]'s `widths`).
    pub fn ink_widths(&self) -> Vec<[f32; 3]> {
        self.material_table().iter().map(|m| m.ink.map(|ink| ink[3])).collect()
    }

    /// Each material's inks, linear RGB (silhouette, crease, material boundary), by material
    /// id.
    pub fn inks(&self) -> Vec<[[f32; 3]; 3]> {
        self.material_table().iter().map(|m| m.ink.map(|ink| [ink[0], ink[1], ink[2]])).collect()
    }

    fn frame_uniforms(&self, camera: &Camera) -> FrameUniforms {
        let aspect = self.extent.width as f32 / self.extent.height as f32;
        let view = camera.view();
        let inputs = self.shading_inputs(camera);
        let mut u = FrameUniforms {
            view: view.to_cols_array_2d(),
            proj: camera.proj(aspect).to_cols_array_2d(),
            ambient: [
                inputs.ambient_color.x,
                inputs.ambient_color.y,
                inputs.ambient_color.z,
                inputs.ambient_intensity,
            ],
            extent: [self.extent.width as f32, self.extent.height as f32],
            curvature_strength: self.style.curvature_strength,
            smoothed: f32::from(self.style.shading.smoothing > 0.0),
            ..Default::default()
        };
        let lens = camera.lens(aspect);
        u.tan_half_fov = lens.half;
        u.orthographic = f32::from(lens.orthographic);
        u.host_cuts = f32::from(self.style.lines.host_cuts);
        for (j, light) in
            inputs.lights.iter().take(shared::MAX_DIRECTIONAL_LIGHTS as usize).enumerate()
        {
            u.light_dir[j] = light.direction.extend(0.0).to_array();
            u.light_color[j] = light.color.extend(light.intensity).to_array();
        }
        for (j, light) in inputs.points.iter().take(shared::MAX_POINT_LIGHTS as usize).enumerate() {
            u.point_position[j] = light.position.extend(1.0).to_array();
            u.point_color[j] = light.color.extend(light.intensity).to_array();
        }
        u.mean_light = inputs.mean_light_color().extend(1.0).to_array();
        let lines = &self.style.lines;
        u.ink = inks(&[lines.silhouette, lines.crease, lines.material], self.extent.height);
        let edges = self.edge_params(camera);
        u.edge_params =
            [edges.convex_limit, edges.concave_limit, edges.depth_threshold, edges.pixel_angle];
        let paper = self.style.paper_color.map(srgb_to_linear);
        u.paper = [paper[0], paper[1], paper[2], 1.0];
        let scale = self.extent.height as f32 / 1080.0;
        let water = &self.style.water_line;
        u.water_line = [
            if water.enabled { water.width * scale } else { 0.0 },
            0.5 * self.style.widest_line(self.extent.height),
            water.variation,
            0.0,
        ];
        // The distance view: white at twice the longest wash (32 px without one).
        let reach = self.style.distance_reach(self.extent.height);
        let washes = self.style.wash.enabled
            || self.style.materials.iter().any(|(n, _)| self.style.resolve(n).wash.enabled);
        u.distance_view = [if washes { 2.0 * reach } else { 32.0 }, 0.0, 0.0, 0.0];
        let silk = &self.style.silk;
        if let (true, Some(image)) = (silk.enabled, self.silk.as_ref().filter(|s| s.path.is_some()))
        {
            let scale = self.extent.height as f32 / 1080.0;
            u.silk_image = [image.size.0 as f32 * scale, image.size.1 as f32 * scale, 1.0, 0.0];
            u.silk_mean = [image.mean[0], image.mean[1], image.mean[2], 1.0];
        }
        if silk.enabled {
            u.silk =
                [silk.threads / self.extent.height as f32, silk.contrast, silk.slub, silk.ageing];
        }
        let (near, far) = self.scene.as_ref().map_or((0.0, 1.0), |s| depth_range(&s.bounds, view));
        u.depth_range = [near, far.max(near * (1.0 + 1e-6) + f32::MIN_POSITIVE), 0.0, 0.0];
        u
    }

    /// The material table of the current style and scene: per material of the scene (at
    /// least one entry, for a renderer without a scene), its resolved style in pixels of this
    /// output size.
    fn material_table(&self) -> Vec<MaterialStyle> {
        let fallback = [Material::default()];
        let materials = match &self.scene {
            Some(scene) if !scene.materials.is_empty() => &scene.materials[..],
            _ => &fallback[..],
        };
        material_table_of(&self.style, materials, self.extent.height)
    }

    /// Each material's ambient factor `m.k_a` as the shading pass multiplies the G-buffer's
    /// texture factor by it (the style's overrides applied, clamped to [0, 1]), by material id.
    pub fn ambient_factors(&self) -> Vec<f32> {
        self.material_table().iter().map(|m| m.factors[0]).collect()
    }

    /// Checks the host's depth of a frame seen by `camera` and makes what drawing it needs
    /// (once: the host depth's pipelines and sets, a write-back pipeline per format, the
    /// composite that reads it); returns its depth map.
    fn prepare_host_depth(&mut self, host: &HostDepth, camera: &Camera) -> Result<HostDepthMap> {
        let aspect = self.extent.width as f32 / self.extent.height as f32;
        let map = HostDepthMap::new(host.view_proj, camera, aspect)?;
        if self.host_depth.is_none() {
            let depth_format = self
                .gbuffer
                .as_ref()
                .map(|g| g.images.depth.desc.format)
                .ok_or_else(|| Error::invalid("renderer", "not fully created"))?;
            self.host_depth =
                Some(HostDepthPass::new(&self.ctx, self.frames_in_flight, depth_format)?);
        }
        if let Some(pass) = self.host_depth.as_mut() {
            pass.prepare(&self.ctx, host)?;
        }
        let per_material = materials_differ(&self.style, self.materials());
        let variant = self
            .composite_variant(self.view, &self.style.clone(), self.extent, per_material)
            .host_depth(true);
        if let Some(composite) = self.composite.as_mut() {
            composite.prepare(self.ctx.device(), variant)?;
        }
        Ok(map)
    }

    /// Records a whole frame into `cmd`, drawing into `target`, and returns its number;
    /// submits nothing and waits for nothing.
    ///
    /// The frame's uniforms travel inside the command buffer (`vkCmdUpdateBuffer`), so several
    /// recorded frames may be pending on the queue at once (see the [module docs](self)).
    /// Timestamps go to the frame's slot of the query ring, for [`Renderer::timings_of`]; the
    /// slot is reset from the host here (`vkResetQueryPool`), so a read of this frame never
    /// sees an older frame's times. The commands leave `target` in `target.layout_after`, its
    /// writes made available to any later command (`ALL_COMMANDS`, memory read and write), so
    /// the host may record its own work on the image right after; the host's depth the same
    /// way, in its `layout_after`.
    ///
    /// The first frame with a host depth builds the pipelines it needs (once, and once per new
    /// depth format with write-back). Errors besides the target's: a host depth of an unknown
    /// format, with `layout_before` `UNDEFINED`, that the device cannot sample (or write back
    /// into), or whose `view_proj` is not the camera's view ([`Error::Invalid`] or
    /// [`Error::Unsupported`], one line).
    ///
    /// # Safety
    /// - `cmd` is a primary command buffer of this renderer's device, in the recording state,
    ///   outside a render pass, for a queue of [`Context::queue_family`];
    /// - `target.image`/`target.view` are a live 2D colour image and view of this device with
    ///   `COLOR_ATTACHMENT` usage, in `target.layout_before` when the commands execute;
    /// - `target.depth`, if any, is a live depth image and depth-aspect view of this device of
    ///   the renderer's size, as [`crate::passes::host_depth`] describes, in its
    ///   `layout_before` when the commands execute;
    /// - the frame recorded [`Renderer::frames_in_flight`] frames before this one (if any)
    ///   has finished executing on the device;
    /// - the command buffer is submitted (or reset) before [`Renderer::resize`] is called or
    ///   the renderer is dropped, and the renderer outlives its execution.
    pub unsafe fn record(
        &mut self,
        cmd: vk::CommandBuffer,
        target: &Target,
        camera: &Camera,
    ) -> Result<FrameId> {
        // SAFETY: the caller's contract.
        unsafe { self.record_into(cmd, target, camera, None) }
    }

    /// [`Renderer::record`], with the ground copied from `ground` into `target` (which then
    /// has `TRANSFER_DST` usage) instead of drawn, where the style paints one (the offscreen
    /// target of [`Renderer::render`]).
    ///
    /// # Safety
    /// As [`Renderer::record`].
    unsafe fn record_into(
        &mut self,
        cmd: vk::CommandBuffer,
        target: &Target,
        camera: &Camera,
        painted_ground: Option<GroundCopy>,
    ) -> Result<FrameId> {
        camera.validate()?;
        let host = self.style.background == crate::style::Background::Host;
        if host && target.layout_before == vk::ImageLayout::UNDEFINED {
            return Err(Error::invalid(
                "target",
                "the host ground keeps the target's pixels: its layout_before cannot be UNDEFINED",
            ));
        }
        if target.extent != self.extent {
            return Err(Error::invalid(
                "target",
                format!(
                    "extent {}x{} differs from the renderer's {}x{} (call resize first)",
                    target.extent.width,
                    target.extent.height,
                    self.extent.width,
                    self.extent.height
                ),
            ));
        }
        let target_format = self.composite.as_ref().map(|c| c.target_format);
        if target_format != Some(target.format) {
            return Err(Error::invalid(
                "target",
                format!("format {:?} differs from the renderer's {target_format:?}", target.format),
            ));
        }
        let host_map = match &target.depth {
            Some(host) => Some(self.prepare_host_depth(host, camera)?),
            None => None,
        };
        let frame_id = FrameId(self.next_frame);
        // Frames up to this one − N are done (the caller's contract): what they alone read
        // can go, and this frame's query slot is free.
        self.free_retired(Some(frame_id.0));
        let (
            Some(uniforms),
            Some(materials),
            Some(gbuffer),
            Some(shading),
            Some(edges),
            Some(distance),
            Some(contours),
            Some(ground),
            Some(composite),
            Some(classes),
        ) = (
            &self.frame_uniforms,
            &self.materials,
            &self.gbuffer,
            &self.shading,
            &self.edges,
            &self.distance,
            &self.contours,
            &self.ground,
            &self.composite,
            &self.classes,
        )
        else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        let device = self.ctx.device();
        let mut frame = self.frame_uniforms(camera);
        let material_table = self.material_table();
        frame.material = material_table[0];
        let first_query = self.first_query(frame_id.0);
        let timestamps = self.ctx.info().timestamps;
        let timestamp = |index: u32| {
            if timestamps {
                // SAFETY: the slot's TIMESTAMPS queries were reset from the host below, and
                // no earlier submitted frame still uses them (the caller's contract).
                unsafe {
                    device.cmd_write_timestamp2(
                        cmd,
                        vk::PipelineStageFlags2::ALL_COMMANDS,
                        self.timestamps,
                        first_query + index,
                    )
                }
            }
        };
        // SAFETY: the caller's contract covers `cmd` and says the frame that last used this
        // query slot (frame − N) has finished; the buffer and pool are ours.
        unsafe {
            device.reset_query_pool(self.timestamps, first_query, TIMESTAMPS);
            // The previous frame's uniform and table reads finish before the updates overwrite
            // them.
            let reads = Access::UNIFORM_READ.and(Access::COMPUTE_READ).and(Access::FRAGMENT_READ);
            sync::memory_barrier(device, cmd, reads, Access::TRANSFER_WRITE);
            device.cmd_update_buffer(cmd, uniforms.raw, 0, bytes_of(&frame));
            // vkCmdUpdateBuffer takes at most 65536 bytes (a multiple of 4) at a time.
            let table = slice_bytes(&material_table);
            for (k, chunk) in table.chunks(65536).enumerate() {
                device.cmd_update_buffer(cmd, materials.raw, (k * 65536) as u64, chunk);
            }
            sync::memory_barrier(device, cmd, Access::TRANSFER_WRITE, reads);
        }
        // Only when the size or the silk changed: not part of a frame's timings.
        ground.record(device, cmd, &frame);
        timestamp(0);
        // The host's depth is drawn in first, and written back after, inside the G-buffer's
        // time.
        let host = match (&target.depth, &self.host_depth, host_map) {
            (Some(host), Some(pass), Some(map)) => {
                let slot = (frame_id.0 % u64::from(self.frames_in_flight)) as usize;
                let view_depth = gbuffer.images.view_depth.view;
                let clip_from_world =
                    Mat4::from_cols_array_2d(&frame.proj) * Mat4::from_cols_array_2d(&frame.view);
                let area = match self.scene.as_ref() {
                    Some(s) => crate::passes::host_depth::area(
                        clip_from_world,
                        crate::camera::corners(&s.bounds),
                        self.extent,
                    ),
                    None => vk::Rect2D::default(),
                };
                Some((host, pass, pass.begin(device, cmd, host, slot, view_depth, (map, area))))
            }
            _ => None,
        };
        gbuffer.record(
            device,
            cmd,
            self.scene.as_ref().map(|s| &s.gpu),
            host.as_ref().map(|h| &h.2),
        );
        if let Some((host, pass, import)) = &host {
            pass.finish(device, cmd, host, import, self.extent);
        }
        timestamp(1);
        // The slots up to the last lit one are summed: a light of zero intensity (and a slot
        // past the frame's) adds nothing.
        // As the pipelines were prepared (the table at 1080 p: capped widths may meet at
        // other heights).
        let per_material = materials_differ(&self.style, self.materials());
        let variant = shading::Variant {
            step_input: self.style.step_input,
            points: point_slots(&frame),
            directional: directional_slots(&frame),
            levels: step_levels(&self.style, self.materials()),
            per_material,
        };
        shading.record(device, cmd, variant, gbuffer.images.depth.view);
        timestamp(2);
        let run = self.passes_run();
        edges.record(device, cmd, run.edges, camera.is_orthographic());
        timestamp(3);
        let records = self.scene.as_ref().and_then(|s| s.contours.as_ref());
        let (lines, seeds) = match run.contours {
            true => (contours::Lines::Draw(records), Seeds::Centres),
            false => (contours::Lines::Off, Seeds::Flags),
        };
        contours.record(device, cmd, lines);
        timestamp(4);
        let steps = distance::steps(self.style.distance_reach(self.extent.height));
        distance.record(device, cmd, edges, seeds, &steps);
        timestamp(5);
        let range = crate::memory::full_range(vk::ImageAspectFlags::COLOR);
        sync::image_barrier(
            device,
            cmd,
            target.image,
            range,
            Access::ANY,
            Access::COLOR_ATTACHMENT,
            target.layout_before,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        );
        let variant = self
            .composite_variant(self.view, &self.style, self.extent, per_material)
            .host_depth(target.depth.is_some());
        // The composite's classes are part of its time.
        if variant.classified() {
            classes.record(device, cmd, edges, variant.reach());
        }
        let depth = &gbuffer.images.depth;
        let runs = classes.runs();
        let target_view = (target.view, target.extent);
        let painted = painted_ground.map(|g| (g, target.image));
        composite.record(device, cmd, target_view, variant, (depth, runs), &frame, painted);
        sync::image_barrier(
            device,
            cmd,
            target.image,
            range,
            Access::COLOR_ATTACHMENT_WRITE,
            Access::ANY,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            target.layout_after,
        );
        timestamp(6);
        self.next_frame += 1;
        Ok(frame_id)
    }

    /// Renders one frame offscreen and returns it as 8-bit sRGB RGBA. Needs a renderer created
    /// with `target_format = R8G8B8A8_SRGB`. Keeps its target between calls of the same size.
    /// With [`crate::style::Background::Host`] the frame is painted over transparent black.
    pub fn render(&mut self, camera: &Camera) -> Result<image::RgbaImage> {
        self.render_onto(camera, None, None).map(|(image, _)| image)
    }

    /// [`Renderer::render`] over `under` (8-bit sRGB RGBA of the renderer's size), as a host's
    /// own image: with [`crate::style::Background::Host`] its pixels show where neither model
    /// nor ink is and under the ink's anti-aliased edges; the other grounds cover it.
    ///
    /// Errors: [`Error::Invalid`] when `under` is not the renderer's size; those of `render`.
    pub fn render_over(
        &mut self,
        camera: &Camera,
        under: &image::RgbaImage,
    ) -> Result<image::RgbaImage> {
        let vk::Extent2D { width, height } = self.extent;
        if under.dimensions() != (width, height) {
            return Err(Error::invalid(
                "render_over",
                format!(
                    "a {}x{} image under a {width}x{height} renderer",
                    under.width(),
                    under.height()
                ),
            ));
        }
        self.render_onto(camera, Some(under), None).map(|(image, _)| image)
    }

    /// [`Renderer::render_over`] (or [`Renderer::render`] where `under` is `None`) in a host's
    /// frame with its depth buffer: `depth` is tested against as a host's [`HostDepth`] would
    /// be (its image is `D32_SFLOAT`). Returns the frame and the depth buffer after it: the
    /// host's, with gongbi's own written back where its objects show if `depth.write`.
    ///
    /// Errors: [`Error::Invalid`] when `under` or `depth.values` is not the renderer's size,
    /// or for what [`Renderer::record`] refuses of a host depth; those of `render`.
    pub fn render_with_depth(
        &mut self,
        camera: &Camera,
        under: Option<&image::RgbaImage>,
        depth: &HostDepthValues<'_>,
    ) -> Result<(image::RgbaImage, Vec<f32>)> {
        let vk::Extent2D { width, height } = self.extent;
        if depth.values.len() != width as usize * height as usize {
            return Err(Error::invalid(
                "render_with_depth",
                format!("{} depth values for a {width}x{height} renderer", depth.values.len()),
            ));
        }
        if let Some(under) = under {
            if under.dimensions() != (width, height) {
                return Err(Error::invalid(
                    "render_with_depth",
                    format!(
                        "a {}x{} image under a {width}x{height} renderer",
                        under.width(),
                        under.height()
                    ),
                ));
            }
        }
        self.render_onto(camera, under, Some(depth))
    }

    /// [`Renderer::render`] onto `under`, or for a host ground onto transparent black, with the
    /// host's `depth` if given; returns the frame and the depth after it (empty without).
    fn render_onto(
        &mut self,
        camera: &Camera,
        under: Option<&image::RgbaImage>,
        depth: Option<&HostDepthValues<'_>>,
    ) -> Result<(image::RgbaImage, Vec<f32>)> {
        let format = self.composite.as_ref().map(|c| c.target_format);
        if format != Some(vk::Format::R8G8B8A8_SRGB) {
            return Err(Error::invalid("renderer", "render() needs target_format R8G8B8A8_SRGB"));
        }
        if self.offscreen.is_none() {
            self.offscreen = Some(create_offscreen(&self.ctx, self.extent)?);
            // A new image, maybe with an old one's handle: not painted yet.
            if let Some(composite) = &self.composite {
                composite.forget_ground();
            }
        }
        if let (Some(_), Some(offscreen)) = (depth, self.offscreen.as_mut()) {
            if offscreen.depth.is_none() {
                offscreen.depth = Some(create_offscreen_depth(&self.ctx, self.extent)?);
            }
        }
        let host = self.style.background == crate::style::Background::Host;
        if let (Some(values), Some((_, buffer))) =
            (depth, self.offscreen.as_mut().and_then(|o| o.depth.as_mut()))
        {
            let mapped = buffer.mapped_mut();
            let mapped =
                mapped.ok_or_else(|| Error::unsupported("host-visible readback memory"))?;
            mapped.copy_from_slice(slice_bytes(values.values));
        }
        if let (Some(under), Some(offscreen)) = (under, self.offscreen.as_mut()) {
            let mapped = offscreen.readback.mapped_mut();
            let mapped =
                mapped.ok_or_else(|| Error::unsupported("host-visible readback memory"))?;
            mapped.copy_from_slice(under.as_raw());
        }
        let Some(offscreen) = &self.offscreen else {
            return Err(Error::invalid("renderer", "no offscreen target"));
        };
        let (image, view, readback, cmd, fence) = (
            offscreen.target.raw,
            offscreen.target.view,
            offscreen.readback.raw,
            offscreen.cmd,
            offscreen.fence,
        );
        let ground = GroundCopy { image: offscreen.ground.raw, view: offscreen.ground.view };
        let host_depth = depth.zip(offscreen.depth.as_ref()).map(|(values, (image, buffer))| {
            let host = HostDepth {
                image: image.raw,
                view: image.view,
                format: vk::Format::D32_SFLOAT,
                layout_before: vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                layout_after: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                view_proj: values.view_proj,
                write: values.write,
            };
            (host, buffer.raw)
        });
        let ctx = self.ctx.clone();
        let device = ctx.device();
        let vk::Extent2D { width, height } = self.extent;
        let target = Target {
            image,
            view,
            extent: self.extent,
            format: vk::Format::R8G8B8A8_SRGB,
            layout_before: if under.is_some() || host {
                vk::ImageLayout::TRANSFER_DST_OPTIMAL
            } else {
                vk::ImageLayout::UNDEFINED
            },
            layout_after: vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            depth: host_depth.map(|(host, _)| host),
        };
        // SAFETY: our own command buffer, fence and images; the fence wait below makes the
        // command buffer idle before it is reset next time, and makes every frame recorded
        // before this one finished (each was waited for the same way), as `record` requires.
        unsafe {
            device
                .reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty())
                .vk("vkResetCommandBuffer")?;
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            device.begin_command_buffer(cmd, &begin).vk("vkBeginCommandBuffer")?;
            let whole = vk::ImageSubresourceLayers::default()
                .aspect_mask(vk::ImageAspectFlags::COLOR)
                .layer_count(1);
            if target.layout_before == vk::ImageLayout::TRANSFER_DST_OPTIMAL {
                // The image the frame paints over: `under`, or transparent black.
                let range = crate::memory::full_range(vk::ImageAspectFlags::COLOR);
                sync::image_barrier(
                    device,
                    cmd,
                    image,
                    range,
                    Access::TRANSFER_READ,
                    Access::TRANSFER_WRITE,
                    vk::ImageLayout::UNDEFINED,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                );
                if under.is_some() {
                    // The host's writes to the buffer are visible to the submission.
                    let region = vk::BufferImageCopy::default()
                        .image_subresource(whole)
                        .image_extent(vk::Extent3D { width, height, depth: 1 });
                    let layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
                    device.cmd_copy_buffer_to_image(cmd, readback, image, layout, &[region]);
                } else {
                    let clear = vk::ClearColorValue { float32: [0.0; 4] };
                    let layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
                    device.cmd_clear_color_image(cmd, image, layout, &clear, &[range]);
                }
                // Its reads finish before the frame's readback copy overwrites the buffer.
                sync::memory_barrier(device, cmd, Access::TRANSFER_READ, Access::TRANSFER_WRITE);
            }
            let depth_layers = vk::ImageSubresourceLayers::default()
                .aspect_mask(vk::ImageAspectFlags::DEPTH)
                .layer_count(1);
            let depth_region = vk::BufferImageCopy::default()
                .image_subresource(depth_layers)
                .image_extent(vk::Extent3D { width, height, depth: 1 });
            if let Some((host, buffer)) = host_depth {
                // The host's depth: the values the host's writes to the buffer made visible.
                let range = crate::memory::full_range(vk::ImageAspectFlags::DEPTH);
                sync::image_barrier(
                    device,
                    cmd,
                    host.image,
                    range,
                    Access::TRANSFER_READ,
                    Access::TRANSFER_WRITE,
                    vk::ImageLayout::UNDEFINED,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                );
                let layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
                device.cmd_copy_buffer_to_image(cmd, buffer, host.image, layout, &[depth_region]);
                // Its reads finish before the readback copy overwrites the buffer.
                sync::memory_barrier(device, cmd, Access::TRANSFER_READ, Access::TRANSFER_WRITE);
            }
            let recorded = self.record_into(cmd, &target, camera, Some(ground));
            if let (true, Some((host, buffer))) = (recorded.is_ok(), host_depth) {
                let layout = vk::ImageLayout::TRANSFER_SRC_OPTIMAL;
                device.cmd_copy_image_to_buffer(cmd, host.image, layout, buffer, &[depth_region]);
            }
            if recorded.is_ok() {
                let region = vk::BufferImageCopy::default()
                    .image_subresource(
                        vk::ImageSubresourceLayers::default()
                            .aspect_mask(vk::ImageAspectFlags::COLOR)
                            .layer_count(1),
                    )
                    .image_extent(vk::Extent3D { width, height, depth: 1 });
                device.cmd_copy_image_to_buffer(
                    cmd,
                    image,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    readback,
                    &[region],
                );
                sync::memory_barrier(device, cmd, Access::TRANSFER_WRITE, Access::HOST_READ);
            }
            device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
            recorded?;
            device.reset_fences(&[fence]).vk("vkResetFences")?;
            let buffers = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            let submit = vk::SubmitInfo2::default().command_buffer_infos(&buffers);
            device.queue_submit2(ctx.queue(), &[submit], fence).vk("vkQueueSubmit2")?;
            device.wait_for_fences(&[fence], true, u64::MAX).vk("vkWaitForFences")?;
        }
        let bytes = self
            .offscreen
            .as_ref()
            .and_then(|o| o.readback.mapped())
            .map(|m| m.to_vec())
            .unwrap_or_default();
        let depth_after = match (depth, self.offscreen.as_ref().and_then(|o| o.depth.as_ref())) {
            (Some(_), Some((_, buffer))) => buffer
                .mapped()
                .map(|m| {
                    m.chunks_exact(4)
                        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                        .collect()
                })
                .unwrap_or_default(),
            _ => Vec::new(),
        };
        let image = image::RgbaImage::from_raw(width, height, bytes)
            .ok_or_else(|| Error::unsupported("host-visible readback memory"))?;
        Ok((image, depth_after))
    }

    /// GPU time per pass of the last recorded frame, waiting for its timestamps (so the frame
    /// must have been submitted: [`Renderer::render`] does it); `None` before the first frame
    /// or where the queue has no timestamps. For frames in flight, [`Renderer::timings_of`]
    /// does not wait.
    pub fn timings(&self) -> Result<Option<PassTimings>> {
        let Some(last) = self.next_frame.checked_sub(1) else {
            return Ok(None);
        };
        if !self.ctx.info().timestamps {
            return Ok(None);
        }
        let mut ticks = [0u64; TIMESTAMPS as usize];
        // SAFETY: our own pool; the slot holds the last recorded frame's queries (reset when
        // it was recorded); WAIT blocks until that frame wrote them.
        unsafe {
            self.ctx
                .device()
                .get_query_pool_results(
                    self.timestamps,
                    self.first_query(last),
                    &mut ticks,
                    vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
                )
                .vk("vkGetQueryPoolResults")?;
        }
        Ok(Some(self.pass_timings(ticks)))
    }

    /// GPU time per pass of frame `frame`, without waiting: `None` until the frame has run
    /// (its timestamps are all available), and `None` once its query slot has gone to a newer
    /// frame (more than [`Renderer::frames_in_flight`] frames later) or where the queue has
    /// no timestamps. Read a frame after its fence has signalled and before recording the
    /// frame that reuses its slot, or poll it: every answer is this frame's or `None`.
    pub fn timings_of(&self, frame: FrameId) -> Result<Option<PassTimings>> {
        let in_flight = self.frames_in_flight as u64;
        let reused = frame.0 + in_flight < self.next_frame;
        if !self.ctx.info().timestamps || frame.0 >= self.next_frame || reused {
            return Ok(None);
        }
        // (value, availability) per query.
        let mut results = [[0u64; 2]; TIMESTAMPS as usize];
        // SAFETY: our own pool and the frame's slot; no WAIT, so this never blocks.
        let read = unsafe {
            self.ctx.device().get_query_pool_results(
                self.timestamps,
                self.first_query(frame.0),
                &mut results,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WITH_AVAILABILITY,
            )
        };
        match read {
            Ok(()) if results.iter().all(|[_, available]| *available != 0) => {
                Ok(Some(self.pass_timings(results.map(|[ticks, _]| ticks))))
            }
            Ok(()) | Err(vk::Result::NOT_READY) => Ok(None),
            Err(result) => Err(result).vk("vkGetQueryPoolResults"),
        }
    }

    /// [`Renderer::timings_of`] the last recorded frame: `None` while it is in flight.
    pub fn try_timings(&self) -> Result<Option<PassTimings>> {
        match self.next_frame.checked_sub(1) {
            Some(last) => self.timings_of(FrameId(last)),
            None => Ok(None),
        }
    }

    /// The first query of frame `frame`'s slot in the ring.
    fn first_query(&self, frame: u64) -> u32 {
        (frame % self.frames_in_flight as u64) as u32 * TIMESTAMPS
    }

    fn pass_timings(&self, ticks: [u64; TIMESTAMPS as usize]) -> PassTimings {
        let period = self.ctx.info().timestamp_period_ns as f64 * 1e-6;
        let ms = |a: usize, b: usize| ticks[b].saturating_sub(ticks[a]) as f64 * period;
        PassTimings {
            gbuffer_ms: ms(0, 1),
            shading_ms: ms(1, 2),
            edges_ms: ms(2, 3),
            contours_ms: ms(3, 4),
            distance_ms: ms(4, 5),
            composite_ms: ms(5, 6),
            frame_ms: ms(0, 6),
        }
    }

    /// Reads back the G-buffer of the last completed frame.
    pub fn read_gbuffer(&self) -> Result<GBufferReadback> {
        let Some(gbuffer) = &self.gbuffer else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        let images = &gbuffer.images;
        let read = |image: &Image, bytes: u32| {
            self.ctx.read_image(
                image,
                bytes,
                Access::COMPUTE_READ.and(Access::FRAGMENT_READ),
                vk::ImageLayout::GENERAL,
            )
        };
        let words = |bytes: Vec<u8>| -> Vec<u32> {
            bytes.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()
        };
        let depth: Vec<f32> =
            words(read(&images.view_depth, 4)?).into_iter().map(f32::from_bits).collect();
        let lines = words(read(&images.lines, 4)?);
        let shading = words(read(&images.shading, 4)?);
        let paint = read(&images.paint, 4)?;
        let factors = self.ambient_factors();
        let n = depth.len();
        let (mut normal, mut facet, mut facing) =
            (vec![[0.0; 4]; n], vec![[0.0; 4]; n], vec![0.0; n]);
        let (mut surface, mut albedo) = (vec![[0.0; 2]; n], vec![[0.0; 4]; n]);
        for i in 0..n {
            let geometry = depth[i] > 0.0;
            let (n_shading, k_v) = gbuffer::decode_shading(shading[i]);
            let (n_facet, material, away) = gbuffer::decode_lines(lines[i]);
            let p = &paint[i * 4..i * 4 + 4];
            let unorm = |b: u8| f32::from(b) / 255.0;
            let root = [unorm(p[0]), unorm(p[1]), unorm(p[2])];
            let t = unorm(p[3]);
            let m_k_a = factors.get(material as usize).copied().unwrap_or(1.0);
            normal[i] = [n_shading[0], n_shading[1], n_shading[2], k_v];
            facet[i] =
                [n_facet[0], n_facet[1], n_facet[2], if geometry { material as f32 } else { -1.0 }];
            facing[i] = if geometry {
                if away {
                    -1.0
                } else {
                    1.0
                }
            } else {
                0.0
            };
            surface[i] = [depth[i], if geometry { (m_k_a * t).clamp(0.0, 1.0) } else { 0.0 }];
            albedo[i] = [root[0] * root[0], root[1] * root[1], root[2] * root[2], t];
        }
        Ok(GBufferReadback {
            width: self.extent.width,
            height: self.extent.height,
            normal,
            facet,
            facing,
            surface,
            albedo,
            material_ambient_factors: factors,
        })
    }

    /// Reads back the shading pass's output of the last completed frame: rgb `L_o` linear,
    /// a the step level index (−1 background).
    pub fn read_shaded(&self) -> Result<Vec<[f32; 4]>> {
        let Some(shading) = &self.shading else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        let bytes = self.ctx.read_image(
            &shading.shaded,
            8,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
        )?;
        Ok(decode_rgba16f(&bytes))
    }

    /// Reads back one of the distance field's `R32_UINT` images (`which`) as it is.
    fn read_distance_image(&self, which: fn(&DistancePass) -> &Image) -> Result<Vec<u32>> {
        let Some(pass) = &self.distance else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        let access = Access::FRAGMENT_READ.and(Access::TRANSFER_READ);
        let bytes = self.ctx.read_image(which(pass), 4, access, vk::ImageLayout::GENERAL)?;
        Ok(decode_u32(&bytes))
    }

    /// Reads back the distance field of the last completed frame: per pixel the line pixel
    /// the wash measures its distance to, `(x, y)` — the seed of the pixel's 4 × 4 block (the
    /// line pixel nearest the block's centre, see [`crate::passes::distance`]) — or `None`
    /// beyond the field's reach (or when the style needs no field and the pass did not run).
    pub fn read_nearest_lines(&self) -> Result<Vec<Option<(u32, u32)>>> {
        let seeds = self.read_distance_image(DistancePass::seeds)?;
        let quarter = distance::seeds_extent(self.extent);
        let block = shared::SEED_BLOCK;
        let vk::Extent2D { width, height } = self.extent;
        Ok((0..width * height)
            .map(|i| {
                let (x, y) = (i % width / block, i / width / block);
                let seed = seeds[(y * quarter.width + x) as usize];
                (seed != distance::NO_SEED).then_some((seed & 0xFFFF, seed >> 16))
            })
            .collect())
    }

    /// Reads back the line mask of the last completed frame: per pixel whether it carries a
    /// line the wash and the water line follow (an outline, a material boundary or a valley;
    /// false everywhere when the style needs no field and the pass did not run).
    pub fn read_line_mask(&self) -> Result<Vec<bool>> {
        let words = self.read_distance_image(DistancePass::mask)?;
        let mask = distance::mask_extent(self.extent);
        let (bw, bh) = (shared::LINE_MASK_WIDTH, shared::LINE_MASK_HEIGHT);
        let vk::Extent2D { width, height } = self.extent;
        Ok((0..width * height)
            .map(|i| {
                let (x, y) = (i % width, i / width);
                let word = words[(y / bh * mask.width + x / bw) as usize];
                word >> ((y % bh) * bw + x % bw) & 1 != 0
            })
            .collect())
    }

    /// Which of the optional passes a frame in the current style runs.
    pub fn passes_run(&self) -> PassesRun {
        let screen = self.style.lines.method == LineMethod::Screen;
        PassesRun {
            edges: screen,
            contours: !screen,
            distance: !distance::steps(self.style.distance_reach(self.extent.height)).is_empty(),
        }
    }

    /// Reads back the edge-detection pass's flags of the last completed frame (the `EDGE_*`
    /// bits of `glsl/shared.h`, one `u32` per pixel). Zero everywhere with object-space lines
    /// (the pass does not run then).
    pub fn read_edges(&self) -> Result<Vec<u32>> {
        let Some(edges) = &self.edges else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        if !self.passes_run().edges {
            let e = self.extent;
            return Ok(vec![0; e.width as usize * e.height as usize]);
        }
        let bytes = self.ctx.read_image(
            edges.edges(),
            4,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
        )?;
        Ok(decode_u32(&bytes))
    }

    /// Reads back the contour pass's coverage of the last completed frame, one `[u8; 4]` per
    /// pixel: silhouette, convex crease, concave crease coverage (255 = full), 0. Zero
    /// everywhere with the screen-space line method (the pass does not draw then).
    pub fn read_contours(&self) -> Result<Vec<[u8; 4]>> {
        let Some(pass) = &self.contours else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        if !self.passes_run().contours {
            let e = self.extent;
            return Ok(vec![[0; 4]; e.width as usize * e.height as usize]);
        }
        let bytes = self.ctx.read_image(
            &pass.contours,
            4,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
        )?;
        Ok(bytes.chunks_exact(4).map(|t| [t[0], t[1], t[2], t[3]]).collect())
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

/// The point-light slots a frame sums: up to its last lit one (a point light of zero
/// intensity, and a slot past the scene's, adds nothing).
fn point_slots(frame: &FrameUniforms) -> usize {
    frame.point_color.iter().rposition(|c| c[3] > 0.0).map_or(0, |j| j + 1)
}

/// The directional-light slots a frame uses: up to its last lit one.
fn directional_slots(frame: &FrameUniforms) -> usize {
    frame.light_color.iter().rposition(|c| c[3] > 0.0).map_or(0, |j| j + 1)
}

/// Each line type's ink (linear) and width in pixels on an output `height` pixels high (0
/// when off), as the shaders take them.
fn inks(lines: &[crate::style::LineType; 3], height: u32) -> [[f32; 4]; 3] {
    let scale = height as f32 / 1080.0;
    lines.map(|line| {
        let ink = line.ink.map(srgb_to_linear);
        let width = (line.width * scale).min(crate::style::MAX_LINE_WIDTH_PX);
        [ink[0], ink[1], ink[2], if line.enabled { width } else { 0.0 }]
    })
}

/// A material's entry of the material table on an output `height` pixels high.
fn material_style(resolved: &crate::style::ResolvedMaterial, height: u32) -> MaterialStyle {
    let mut m = MaterialStyle { ink: inks(&resolved.lines, height), ..Default::default() };
    // Unused thresholds are +inf: the shader compares against all of them.
    m.thresholds = [[f32::INFINITY; 4]; shared::MAX_STEP_LEVELS as usize / 4];
    for (i, t) in resolved.steps.thresholds.iter().enumerate() {
        m.thresholds[i / 4][i % 4] = *t;
    }
    for (i, l) in resolved.steps.levels.iter().enumerate() {
        m.levels[i / 4][i % 4] = *l;
    }
    let wash = &resolved.wash;
    let scale = height as f32 / 1080.0;
    m.wash = [
        if wash.enabled { wash.distance * scale } else { 0.0 },
        wash.strength,
        wash.curve,
        resolved.steps.feather,
    ];
    m
}

/// Read-back `R16G16B16A16_SFLOAT` texels as f32.
fn decode_rgba16f(bytes: &[u8]) -> Vec<[f32; 4]> {
    bytes
        .chunks_exact(8)
        .map(|t| std::array::from_fn(|i| f16_to_f32(u16::from_le_bytes([t[2 * i], t[2 * i + 1]]))))
        .collect()
}

/// Read-back `R32_UINT` texels.
fn decode_u32(bytes: &[u8]) -> Vec<u32> {
    bytes.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()
}

/// The nearest and farthest view depth of a box's corners.
fn depth_range(bounds: &Bounds, view: Mat4) -> (f32, f32) {
    let mut range = (f32::MAX, f32::MIN);
    for corner in crate::camera::corners(bounds) {
        let depth = -view.transform_point3(corner).z;
        range = (range.0.min(depth), range.1.max(depth));
    }
    (range.0.max(0.0), range.1)
}

/// The images whose size is the output's, made together: a resize gets all of them or, on a
/// failure, changes nothing.
struct SizedImages {
    gbuffer: GBuffer,
    shaded: Image,
    edges: edges::EdgeImages,
    ground: Image,
    distance: DistanceImages,
    contours: contours::ContourImages,
    classes: ClassImages,
}

/// [`SizedImages`] as they are made, for the cleanup of a failed [`SizedImages::create`].
#[derive(Default)]
struct PartialImages {
    gbuffer: Option<GBuffer>,
    shaded: Option<Image>,
    edges: Option<edges::EdgeImages>,
    ground: Option<Image>,
    distance: Option<DistanceImages>,
    contours: Option<contours::ContourImages>,
    classes: Option<ClassImages>,
}

impl PartialImages {
    fn destroy(self, ctx: &Context) {
        if let Some(gbuffer) = self.gbuffer {
            gbuffer::destroy_images(ctx, gbuffer);
        }
        for image in [self.shaded, self.ground].into_iter().flatten() {
            ctx.destroy_image(image);
        }
        if let Some(edges) = self.edges {
            edges.destroy(ctx);
        }
        if let Some(distance) = self.distance {
            distance.destroy(ctx);
        }
        if let Some(contours) = self.contours {
            contours.destroy(ctx);
        }
        if let Some(classes) = self.classes {
            classes.destroy(ctx);
        }
    }
}

impl SizedImages {
    fn create(ctx: &Context, extent: vk::Extent2D) -> Result<Self> {
        let mut made = PartialImages::default();
        let result = (|| {
            made.gbuffer = Some(gbuffer::create_images(ctx, extent)?);
            made.shaded = Some(shading::create_image(ctx, extent)?);
            made.edges = Some(edges::create_images(ctx, extent)?);
            made.ground = Some(ground::create_image(ctx, extent)?);
            made.distance = Some(distance::create_images(ctx, extent)?);
            made.contours = Some(contours::create_images(ctx, extent)?);
            made.classes = Some(classes::create_images(ctx, extent)?);
            Ok(())
        })();
        match (result, made) {
            (
                Ok(()),
                PartialImages {
                    gbuffer: Some(gbuffer),
                    shaded: Some(shaded),
                    edges: Some(edges),
                    ground: Some(ground),
                    distance: Some(distance),
                    contours: Some(contours),
                    classes: Some(classes),
                },
            ) => Ok(SizedImages { gbuffer, shaded, edges, ground, distance, contours, classes }),
            (result, made) => {
                made.destroy(ctx);
                Err(result.err().unwrap_or_else(|| Error::invalid("images", "not all made")))
            }
        }
    }

    fn destroy(self, ctx: &Context) {
        let SizedImages { gbuffer, shaded, edges, ground, distance, contours, classes } = self;
        PartialImages {
            gbuffer: Some(gbuffer),
            shaded: Some(shaded),
            edges: Some(edges),
            ground: Some(ground),
            distance: Some(distance),
            contours: Some(contours),
            classes: Some(classes),
        }
        .destroy(ctx);
    }
}

fn create_offscreen(ctx: &Context, extent: vk::Extent2D) -> Result<Offscreen> {
    ctx.require_format(
        vk::Format::R8G8B8A8_SRGB,
        vk::FormatFeatureFlags::COLOR_ATTACHMENT | vk::FormatFeatureFlags::TRANSFER_SRC,
        "the offscreen target",
    )?;
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT
        | vk::ImageUsageFlags::TRANSFER_SRC
        | vk::ImageUsageFlags::TRANSFER_DST;
    let desc = ImageDesc::new_2d(vk::Format::R8G8B8A8_SRGB, extent).usage(usage);
    let target = ctx.create_image("offscreen target", desc)?;
    let ground =
        match crate::passes::composite::create_ground(ctx, vk::Format::R8G8B8A8_SRGB, extent) {
            Ok(ground) => ground,
            Err(e) => {
                ctx.destroy_image(target);
                return Err(e);
            }
        };
    let size = extent.width as u64 * extent.height as u64 * 4;
    let readback = match ctx.create_buffer(
        "offscreen readback",
        size,
        // Also the image a render paints over (Renderer::render_over).
        vk::BufferUsageFlags::TRANSFER_DST | vk::BufferUsageFlags::TRANSFER_SRC,
        MemoryLocation::GpuToCpu,
    ) {
        Ok(b) => b,
        Err(e) => {
            ctx.destroy_image(target);
            ctx.destroy_image(ground);
            return Err(e);
        }
    };
    let device = ctx.device();
    // SAFETY: plain object creation; partial results are destroyed on failure.
    unsafe {
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(ctx.queue_family())
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        let made = device.create_command_pool(&pool_info, None).and_then(|pool| {
            let allocate = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let cmd = device.allocate_command_buffers(&allocate).map(|b| b[0]);
            let fence = cmd.and_then(|cmd| {
                device.create_fence(&vk::FenceCreateInfo::default(), None).map(|f| (cmd, f))
            });
            match fence {
                Ok((cmd, fence)) => Ok((pool, cmd, fence)),
                Err(e) => {
                    device.destroy_command_pool(pool, None);
                    Err(e)
                }
            }
        });
        match made {
            Ok((pool, cmd, fence)) => {
                Ok(Offscreen { target, ground, readback, depth: None, pool, cmd, fence })
            }
            Err(result) => {
                ctx.destroy_buffer(readback);
                ctx.destroy_image(target);
                ctx.destroy_image(ground);
                Err(Error::Vulkan { call: "offscreen command buffer", result })
            }
        }
    }
}

fn destroy_offscreen(ctx: &Context, offscreen: Offscreen) {
    // SAFETY: ours and idle (callers wait for the device first).
    unsafe {
        ctx.device().destroy_fence(offscreen.fence, None);
        ctx.device().destroy_command_pool(offscreen.pool, None);
    }
    ctx.destroy_buffer(offscreen.readback);
    if let Some((image, buffer)) = offscreen.depth {
        ctx.destroy_image(image);
        ctx.destroy_buffer(buffer);
    }
    ctx.destroy_image(offscreen.target);
    ctx.destroy_image(offscreen.ground);
}

/// The host depth of [`Renderer::render_with_depth`] (`D32_SFLOAT`, sampled, an attachment, a
/// copy's source and destination) and its upload and readback buffer.
fn create_offscreen_depth(ctx: &Context, extent: vk::Extent2D) -> Result<(Image, Buffer)> {
    let format = vk::Format::D32_SFLOAT;
    let usage = vk::ImageUsageFlags::SAMPLED
        | vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
        | vk::ImageUsageFlags::TRANSFER_SRC
        | vk::ImageUsageFlags::TRANSFER_DST;
    let features = vk::FormatFeatureFlags::SAMPLED_IMAGE
        | vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT
        | vk::FormatFeatureFlags::TRANSFER_SRC
        | vk::FormatFeatureFlags::TRANSFER_DST;
    ctx.require_format(format, features, "the offscreen host depth")?;
    let desc = ImageDesc::new_2d(format, extent).usage(usage).aspect(vk::ImageAspectFlags::DEPTH);
    let image = ctx.create_image("offscreen host depth", desc)?;
    let size = extent.width as u64 * extent.height as u64 * 4;
    let usage = vk::BufferUsageFlags::TRANSFER_DST | vk::BufferUsageFlags::TRANSFER_SRC;
    match ctx.create_buffer("offscreen host depth", size, usage, MemoryLocation::GpuToCpu) {
        Ok(buffer) => Ok((image, buffer)),
        Err(e) => {
            ctx.destroy_image(image);
            Err(e)
        }
    }
}
