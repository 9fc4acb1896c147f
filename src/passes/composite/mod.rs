//! The composite (graphics, one full-screen triangle): the shaded colour over the paper ground
//! with the ink lines over it, or a debug view, into the caller's target image, whatever its
//! colour-attachment format. Line coverage comes from the distance to the nearest pixel that
//! carries the line (`ceil(w/2 + 0.5) - 1` pixels around, a specialization constant).

use ash::vk;

use crate::error::Result;
use crate::gpu::types::FrameUniforms;
use crate::passes::{
    classes::ClassesPass, contours::ContourPass, distance::DistancePass, edges::EdgePass,
    gbuffer::GBuffer, ground::GroundPass, interior::InteriorPass, shading,
};
use crate::style::StepInput;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Image, ImageDesc};
use crate::vk::pipeline;
use crate::vk::shaders::{shared, spirv};
use crate::vk::sync::{self, Access};
use std::cell::Cell;

mod view;
pub use view::{line_colors, step_color, View};

/// The silk ground a composite pipeline draws.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SilkLayer {
    /// The plain paper colour.
    None,
    /// The procedural weave.
    #[default]
    Weave,
    /// The style's silk image.
    Image,
}

/// The layers of the painting a composite pipeline draws: those a style has off are compiled
/// out (lavapipe, like other CPU drivers, would run a branch on a uniform anyway).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layers {
    /// The silk ground.
    pub silk: SilkLayer,
    /// The 分染 wash.
    pub wash: bool,
    /// The wash reaches in proportion to the form ([`crate::style::Wash::share`]): the
    /// composite reads the distance pass's form widths.
    pub wash_form: bool,
    /// The 留水线 water line.
    pub water_line: bool,
    /// A transparent ground in place of the silk around the model.
    pub transparent: bool,
    /// The host's pixels around the model ([`crate::style::Background::Host`]): a transparent
    /// ground blended over the target's contents, which are loaded.
    pub host: bool,
}

impl Default for Layers {
    /// Every layer, the weave for the silk, on the silk ground.
    fn default() -> Self {
        Layers {
            silk: SilkLayer::Weave,
            wash: true,
            wash_form: true,
            water_line: true,
            transparent: false,
            host: false,
        }
    }
}

impl Layers {
    /// The layers `style` has on.
    pub fn of(style: &crate::style::Style) -> Layers {
        let silk = match (style.silk.enabled, style.silk.image.is_some()) {
            (false, _) => SilkLayer::None,
            (true, false) => SilkLayer::Weave,
            (true, true) => SilkLayer::Image,
        };
        let wash = style.washes().next().is_some();
        Layers {
            silk,
            wash,
            wash_form: style.washes_by_form(),
            water_line: style.water_line.enabled,
            transparent: style.background != crate::style::Background::Silk,
            host: style.background == crate::style::Background::Host,
        }
    }
}

/// The pixels one composite pipeline draws (see [`crate::passes::classes`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Class {
    /// Every pixel, computing everything, without a stencil test.
    #[default]
    All,
    /// The pixels with a line within reach (the stencil's `STENCIL_NEAR`), computing
    /// everything.
    Near,
    /// The model's pixels with none: no ink, the distance from the seeds alone.
    Geometry,
    /// The ground's pixels with none: the silk alone.
    Ground,
    /// The ground's colour on every pixel, without tests: the ground a composite that copies
    /// it paints once ([`GroundCopy`]).
    Silk,
}

impl Class {
    /// The classes a classified composite draws, in order.
    pub const DRAWN: [Class; 3] = [Class::Near, Class::Geometry, Class::Ground];

    /// The `CLASS_*` constant of `glsl/shared.h`.
    fn shader_value(self) -> u32 {
        match self {
            Class::All | Class::Near => shared::CLASS_ALL,
            Class::Geometry => shared::CLASS_GEOMETRY,
            Class::Ground | Class::Silk => shared::CLASS_GROUND,
        }
    }
}

/// What one composite pipeline is specialised for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Variant {
    view: View,
    ink_radius: u32,
    layers: Layers,
    object_lines: bool,
    per_material: bool,
    per_material_lines: bool,
    water_radius: u32,
    class: Class,
    /// Drawn in classes where it can be.
    classes: bool,
    /// The frame has the host's depth ([`crate::frame::renderer::HostDepth`]): the screen-space ink
    /// is hidden on the pixels where the host's surface lies in front of its line.
    host_depth: bool,
    /// The style draws interior lines: the final and lines views ink their coverage.
    interior: bool,
    /// The stepped shading the final and steps views compute on the model's pixels (its
    /// `per_material` is this variant's), `None` in the views that show none.
    shade: Option<shading::Variant>,
}

impl Variant {
    /// The pipeline that shows `view` with an ink window of `ink_radius` and `layers`, with
    /// silhouettes and creases from the contour pass when `object_lines`; what a view does not
    /// draw (the ink outside the final and lines views, the layers outside the final one) does
    /// not tell variants apart.
    pub fn new(view: View, ink_radius: u32, layers: Layers, object_lines: bool) -> Variant {
        let inked = matches!(view, View::Final | View::Lines);
        let window = inked && !object_lines;
        Variant {
            view,
            ink_radius: if window { ink_radius.clamp(1, shared::MAX_INK_RADIUS) } else { 1 },
            layers: if view == View::Final { layers } else { Layers::default() },
            object_lines: inked && object_lines,
            per_material: false,
            per_material_lines: false,
            water_radius: 1,
            class: Class::All,
            classes: true,
            host_depth: false,
            interior: false,
            shade: None,
        }
    }

    /// The same, computing the stepped shading of `shade` where the view shows it (the final
    /// and steps views): the composite shades the pixels it paints, so that no pass writes a
    /// texel per model pixel for it to read back (SPEC §2 lets a pass be computed where it is
    /// used; [`shading::ShadingPass`] still writes them for the readbacks).
    pub fn shading(self, shade: shading::Variant) -> Variant {
        let shades = matches!(self.view, View::Final | View::Steps);
        // The materials' entries are read as the composite's own `per_material` says.
        let key = shading::Variant { per_material: false, ..shade.key() };
        Variant { shade: shades.then_some(key), ..self }
    }

    /// Whether this variant's pipeline draws what `other`'s does: the same but for a shading
    /// that covers `other`'s ([`shading::Variant::covers`]).
    fn covers(self, other: Variant) -> bool {
        let shade = match (self.shade, other.shade) {
            (Some(a), Some(b)) => a.covers(b),
            (a, b) => a == b,
        };
        shade && Variant { shade: other.shade, ..self } == other
    }

    /// The same, inking the interior lines' coverage (`interior`: the style draws some) in
    /// the views that ink.
    pub fn interior(self, interior: bool) -> Variant {
        let inked = matches!(self.view, View::Final | View::Lines);
        Variant { interior: interior && inked, ..self }
    }

    /// Whether the composite draws this variant in classes: the final and lines views.
    pub fn classified(self) -> bool {
        self.classes && matches!(self.view, View::Final | View::Lines)
    }

    /// Whether its lines are the object-space ones (the contour pass's coverage).
    pub fn object_lines(self) -> bool {
        self.object_lines
    }

    /// The same, drawn in classes where it can be (`true`, the default) or in one draw.
    pub fn classes(self, classes: bool) -> Variant {
        Variant { classes, ..self }
    }

    /// How far from a line a pixel's ink window or exact distance window reaches, in pixels
    /// (at most `LINE_MASK_HEIGHT`): the near class's reach.
    pub fn reach(self) -> u32 {
        self.ink_radius.max(self.water_radius)
    }

    /// The same, drawing `class`.
    pub fn class(self, class: Class) -> Variant {
        Variant { class, ..self }
    }

    /// The same, with the distance to the nearest line exact up to `radius` pixels (see
    /// [`water_radius`]); only the final view with a water line and the distance view use it.
    pub fn water_radius(self, radius: u32) -> Variant {
        let used =
            (self.view == View::Final && self.layers.water_line) || self.view == View::Distance;
        let water_radius = if used { radius.clamp(1, shared::MAX_WATER_RADIUS) } else { 1 };
        Variant { water_radius, ..self }
    }

    /// The same, for a frame with the host's depth (`host_depth`): only the screen-space ink
    /// of the final and lines views reads it.
    pub fn host_depth(self, host_depth: bool) -> Variant {
        let inked = matches!(self.view, View::Final | View::Lines) && !self.object_lines;
        Variant { host_depth: host_depth && inked, ..self }
    }

    /// The same, reading each pixel's material's entry of the material table instead of the
    /// frame's one entry where the materials' painting differs (`paint`: steps, wash, `k_a`),
    /// and their inks where their lines differ (`lines`).
    pub fn per_material(self, paint: bool, lines: bool) -> Variant {
        Variant { per_material: paint, per_material_lines: lines, ..self }
    }
}

/// The ink window radius for lines of `widths` pixels: the composite looks
/// `ceil(width / 2 + 0.5) - 1` pixels around for the widest, at least 1, at most
/// `MAX_INK_RADIUS`.
pub fn ink_radius(widths: [f32; 3]) -> u32 {
    let widest = widths.iter().copied().fold(0.0, f32::max);
    ((widest * 0.5 + 0.5).ceil() as u32).saturating_sub(1).clamp(1, shared::MAX_INK_RADIUS)
}

/// How far around a pixel the composite's distance to the nearest line must be exact for the
/// water line of `style` on an output `height` pixels high: the pixel overlaps the gap
/// `[h, h + width]` beyond the widest ink's half width `h` while its distance is under
/// `h + width + 0.5`, with the width at its widest (`1 + variation` times); at least 1, at most
/// `MAX_WATER_RADIUS` (beyond it the seeds measure the distance, within a pixel or two).
pub fn water_radius(style: &crate::style::Style, height: u32) -> u32 {
    let water = &style.water_line;
    if !water.enabled {
        return 1;
    }
    let scale = height as f32 / 1080.0;
    let outer = 0.5 * style.widest_line(height) + water.width * (1.0 + water.variation) * scale;
    ((outer + 0.5).ceil() as u32).saturating_sub(1).clamp(1, shared::MAX_WATER_RADIUS)
}

const BINDINGS: [descriptors::Binding; 16] = [
    (
        0,
        vk::DescriptorType::UNIFORM_BUFFER,
        vk::ShaderStageFlags::from_raw(
            vk::ShaderStageFlags::VERTEX.as_raw() | vk::ShaderStageFlags::FRAGMENT.as_raw(),
        ),
    ),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (5, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (6, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (7, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::FRAGMENT),
    (8, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (9, vk::DescriptorType::STORAGE_TEXEL_BUFFER, vk::ShaderStageFlags::FRAGMENT),
    (10, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (11, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (12, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (13, vk::DescriptorType::STORAGE_BUFFER, vk::ShaderStageFlags::VERTEX),
    (14, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (15, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
    (16, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
];

/// An image of the target's format and size that the composite paints the ground into (the
/// ground's class on every pixel), once for the style and size, and copies into targets that
/// take copies, instead of drawing it every frame: its handles ([`create_ground`] makes it).
/// It is in `TRANSFER_SRC_OPTIMAL` between frames.
#[derive(Clone, Copy, Debug)]
pub struct GroundCopy {
    /// The image.
    pub image: vk::Image,
    /// Its colour view.
    pub view: vk::ImageView,
}

/// Creates the image of a [`GroundCopy`] for targets of `format` and `extent`.
pub fn create_ground(ctx: &Context, format: vk::Format, extent: vk::Extent2D) -> Result<Image> {
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC;
    ctx.create_image("painted ground", ImageDesc::new_2d(format, extent).usage(usage))
}

/// What a painted ground is painted from: the variant, the frame's size, paper and silk, and
/// the silk image.
#[derive(Clone, Copy, Debug, PartialEq)]
struct GroundKey {
    variant: Variant,
    frame: [u32; 18],
    silk: vk::ImageView,
}

impl GroundKey {
    fn of(variant: Variant, frame: &FrameUniforms, silk: vk::ImageView) -> GroundKey {
        let mut bits = [0u32; 18];
        let values = frame.extent.iter().chain(&frame.paper).chain(&frame.silk);
        let values = values.chain(&frame.silk_image).chain(&frame.silk_mean);
        for (bit, value) in bits.iter_mut().zip(values) {
            *bit = value.to_bits();
        }
        GroundKey { variant, frame: bits, silk }
    }
}

/// Whether a format stores sRGB-encoded values (the hardware encodes on write).
pub fn is_srgb(format: vk::Format) -> bool {
    matches!(
        format,
        vk::Format::R8G8B8A8_SRGB
            | vk::Format::B8G8R8A8_SRGB
            | vk::Format::A8B8G8R8_SRGB_PACK32
            | vk::Format::R8G8B8_SRGB
            | vk::Format::B8G8R8_SRGB
    )
}

/// What the composite reads.
pub struct CompositeInputs<'a> {
    /// The G-buffer.
    pub gbuffer: &'a GBuffer,
    /// The edge flags.
    pub edges: &'a EdgePass,
    /// The distance field.
    pub distance: &'a DistancePass,
    /// The object-space contours' coverage.
    pub contours: &'a ContourPass,
    /// The interior lines' coverage.
    pub interior: &'a InteriorPass,
    /// The silk image (or a white texel) and its sampler.
    pub silk: (vk::ImageView, vk::Sampler),
    /// The silk ground.
    pub ground: &'a GroundPass,
    /// The near runs.
    pub classes: &'a ClassesPass,
    /// The frame uniforms and the material table.
    pub buffers: crate::passes::FrameBuffers,
}

/// The composite pass, built for one target format.
pub struct CompositePass {
    set: Option<descriptors::OwnedSet>,
    layout: vk::PipelineLayout,
    /// The variants built so far, each when first needed.
    pipelines: Vec<(Variant, vk::Pipeline)>,
    /// Draws the near runs into the stencil.
    mark: vk::Pipeline,
    /// The G-buffer's depth format (the classes' stencil tests).
    depth_format: vk::Format,
    /// The silk image the set binds (a ground painted from another is stale).
    silk_view: Cell<vk::ImageView>,
    /// The ground image last painted for a [`GroundCopy`], and what from.
    ground_made: Cell<Option<(vk::Image, GroundKey)>>,
    /// The target format the pipeline was built for.
    pub target_format: vk::Format,
}

impl CompositePass {
    /// Creates the pass for targets of `target_format`.
    pub fn new(
        ctx: &Context,
        target_format: vk::Format,
        inputs: &CompositeInputs<'_>,
        variant: Variant,
    ) -> Result<Self> {
        ctx.require_format(
            target_format,
            vk::FormatFeatureFlags::COLOR_ATTACHMENT,
            "the target image",
        )?;
        let device = ctx.device();
        let mut pass = CompositePass {
            set: None,
            layout: vk::PipelineLayout::null(),
            pipelines: Vec::new(),
            mark: vk::Pipeline::null(),
            depth_format: inputs.gbuffer.depth.desc.format,
            silk_view: Cell::new(vk::ImageView::null()),
            ground_made: Cell::new(None),
            target_format,
        };
        let built = (|| {
            let set = pass.set.insert(descriptors::OwnedSet::new(device, &BINDINGS)?);
            pass.layout = pipeline::pipeline_layout(device, &[set.layout], &[])?;
            pass.mark = pipeline::graphics_pipeline(
                device,
                &pipeline::GraphicsDesc {
                    vertex: spirv::CLASSES_VERT,
                    fragment: spirv::STENCIL_FRAG,
                    fragment_specialization: None,
                    vertex_bindings: &[],
                    vertex_attributes: &[],
                    color_formats: &[target_format],
                    depth: Some(pipeline::DepthStencil {
                        format: pass.depth_format,
                        depth_test: pipeline::DepthTest::Off,
                        depth_only: false,
                        stencil: Some(pipeline::StencilTest {
                            compare_mask: 0,
                            write_mask: shared::STENCIL_NEAR,
                            reference: shared::STENCIL_NEAR,
                        }),
                    }),
                    write_color: false,
                    blend_max: false,
                    blend_over: false,
                    layout: pass.layout,
                    dynamic_front_face: false,
                    dynamic_cull_mode: false,
                },
            )?;
            pass.prepare(device, variant)?;
            pass.write_set(device, inputs);
            Ok(())
        })();
        match built {
            Ok(()) => Ok(pass),
            Err(e) => {
                pass.destroy(ctx);
                Err(e)
            }
        }
    }

    /// Builds the pipelines of `variant` if they do not exist yet: its classes' if it is
    /// drawn in classes.
    pub fn prepare(&mut self, device: &ash::Device, variant: Variant) -> Result<()> {
        if variant.classified() {
            for class in Class::DRAWN.into_iter().chain([Class::Silk]) {
                self.prepare_one(device, variant.class(class))?;
            }
            return Ok(());
        }
        self.prepare_one(device, variant)
    }

    fn prepare_one(&mut self, device: &ash::Device, variant: Variant) -> Result<()> {
        if self.pipelines.iter().any(|(v, _)| *v == variant) {
            return Ok(());
        }
        let silk = match variant.layers.silk {
            SilkLayer::None => shared::SILK_NONE,
            SilkLayer::Weave => shared::SILK_WEAVE,
            SilkLayer::Image => shared::SILK_IMAGE,
        };
        // The stepped shading's constants (`glsl/stepped_shading.glsl`), in its pass's order;
        // unused where the variant shades nothing.
        let shade = variant.shade.unwrap_or(shading::Variant::new(StepInput::Lit)).constants();
        let constants = [
            vk::Bool32::from(is_srgb(self.target_format)),
            variant.view.shader_value(),
            variant.ink_radius,
            silk,
            vk::Bool32::from(variant.layers.wash),
            vk::Bool32::from(variant.layers.water_line),
            vk::Bool32::from(variant.object_lines),
            if variant.layers.transparent {
                shared::GROUND_TRANSPARENT
            } else {
                shared::GROUND_SILK
            },
            vk::Bool32::from(variant.per_material),
            variant.water_radius,
            variant.class.shader_value(),
            vk::Bool32::from(variant.host_depth),
            vk::Bool32::from(variant.interior),
            vk::Bool32::from(variant.per_material_lines),
            vk::Bool32::from(variant.layers.wash && variant.layers.wash_form),
            shade[0],
            shade[1],
            shade[3],
            shade[4],
        ];
        let entries: Vec<_> = (0..constants.len() as u32)
            .map(|i| vk::SpecializationMapEntry { constant_id: i, offset: i * 4, size: 4 })
            .collect();
        let data = crate::gpu::types::slice_bytes(&constants);
        let specialization = vk::SpecializationInfo::default().map_entries(&entries).data(data);
        let pipeline = pipeline::graphics_pipeline(
            device,
            &pipeline::GraphicsDesc {
                vertex: spirv::FULLSCREEN_VERT,
                fragment: spirv::COMPOSITE_FRAG,
                fragment_specialization: Some(&specialization),
                vertex_bindings: &[],
                vertex_attributes: &[],
                color_formats: &[self.target_format],
                depth: (!matches!(variant.class, Class::All | Class::Silk)).then(|| {
                    let (compare_mask, reference) =
                        crate::passes::classes::stencil_of(variant.class);
                    pipeline::DepthStencil {
                        format: self.depth_format,
                        depth_test: pipeline::DepthTest::Off,
                        depth_only: false,
                        stencil: Some(pipeline::StencilTest {
                            compare_mask,
                            write_mask: 0,
                            reference,
                        }),
                    }
                }),
                write_color: true,
                blend_max: false,
                blend_over: variant.layers.host,
                layout: self.layout,
                dynamic_front_face: false,
                dynamic_cull_mode: false,
            },
        )?;
        self.pipelines.push((variant, pipeline));
        Ok(())
    }

    /// Points the pass at (resized) inputs. The GPU must be done with the old ones.
    pub fn write_set(&self, device: &ash::Device, inputs: &CompositeInputs<'_>) {
        let Some(set) = &self.set else { return };
        descriptors::write(
            device,
            set.set,
            &[
                (0, Resource::UniformBuffer(inputs.buffers.frame_uniforms)),
                (1, Resource::StorageImage(inputs.gbuffer.shading.view)),
                (2, Resource::StorageImage(inputs.gbuffer.lines.view)),
                (3, Resource::StorageImage(inputs.gbuffer.view_depth.view)),
                (5, Resource::StorageImage(inputs.edges.edges().view)),
                (6, Resource::StorageImage(inputs.distance.seeds().view)),
                (7, Resource::SampledImage(inputs.silk.0, inputs.silk.1)),
                (8, Resource::StorageImage(inputs.contours.contours.view)),
                (9, Resource::TexelBuffer(inputs.buffers.material_texels)),
                (10, Resource::StorageImage(inputs.gbuffer.paint.view)),
                (11, Resource::StorageImage(inputs.distance.mask().view)),
                (12, Resource::StorageImage(inputs.ground.ground.view)),
                (13, Resource::StorageBuffer(inputs.classes.runs())),
                (14, Resource::StorageImage(inputs.interior.coverage.view)),
                (15, Resource::StorageImage(inputs.contours.inks.view)),
                (16, Resource::StorageImage(inputs.distance.widths().view)),
            ],
        );
        self.silk_view.set(inputs.silk.0);
    }

    /// Records the pass into `target_view` (in `COLOR_ATTACHMENT_OPTIMAL`) of `extent` with the
    /// pipelines of `variant` (prepared with [`CompositePass::prepare`]; an unprepared one falls
    /// back to the first prepared). A classified variant draws `runs` (the classes pass's, ready
    /// for the draw) into the stencil of `depth` (the G-buffer's, read-only after the shading
    /// pass's test), then each class where the stencil says (the model's class only within
    /// `area`, the projection of its bounds, where given); where the ground is one colour
    /// (`paper`, linear, for the paper colour: see [`CompositePass::flat_ground`]), the
    /// target is cleared to it instead of drawing the ground's class.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        (target_view, extent): (vk::ImageView, vk::Extent2D),
        variant: Variant,
        (depth, runs, area): (&Image, vk::Buffer, Option<vk::Rect2D>),
        frame: &FrameUniforms,
        ground: Option<(GroundCopy, vk::Image)>,
    ) {
        let paper = [frame.paper[0], frame.paper[1], frame.paper[2]];
        let set = self.set.as_ref().map(|s| s.set).unwrap_or_default();
        let host = variant.layers.host && variant.view == View::Final;
        if !variant.classified() {
            let pipeline = self.pipeline_of(variant);
            // A host ground blends over the host's pixels.
            let contents =
                if host { pipeline::Contents::Keep } else { pipeline::Contents::Discard };
            let target = (target_view, extent, contents, None);
            pipeline::draw_fullscreen(device, cmd, target, None, pipeline, (self.layout, set));
            return;
        }
        let layout = vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        let read_only = vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL;
        // The stencil, between the frame's read-only layout and the classes' attachment.
        let stencil_layout = |from, to| {
            let access = Access::DEPTH_ATTACHMENT;
            sync::image_barrier(device, cmd, depth.raw, depth.range(), access, access, from, to);
        };
        stencil_layout(read_only, layout);
        let flat = self.flat_ground(variant, paper).filter(|_| !host);
        let copied = match ground {
            Some((ground, target)) if flat.is_none() && !host => {
                self.copy_ground(device, cmd, (ground, target, extent), variant, frame, set);
                true
            }
            _ => false,
        };
        let load = match (flat, copied || host) {
            (Some(_), _) => vk::AttachmentLoadOp::CLEAR,
            (None, true) => vk::AttachmentLoadOp::LOAD,
            (None, false) => vk::AttachmentLoadOp::DONT_CARE,
        };
        let color = vk::RenderingAttachmentInfo::default()
            .image_view(target_view)
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(load)
            .clear_value(vk::ClearValue { color: flat.unwrap_or_default() })
            .store_op(vk::AttachmentStoreOp::STORE);
        let stencil = vk::RenderingAttachmentInfo::default()
            .image_view(depth.view)
            .image_layout(layout)
            .load_op(vk::AttachmentLoadOp::LOAD)
            .store_op(vk::AttachmentStoreOp::STORE);
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .color_attachments(std::slice::from_ref(&color))
            .depth_attachment(&stencil)
            .stencil_attachment(&stencil);
        let point = vk::PipelineBindPoint::GRAPHICS;
        let near_margin = (variant.reach() + shared::MAX_INK_RADIUS + 16) as i32;
        // SAFETY: a command buffer in the recording state; every handle is this pass's or the
        // caller's and lives until the frame completes.
        unsafe {
            device.cmd_begin_rendering(cmd, &rendering);
            pipeline::set_viewport(device, cmd, extent);
            device.cmd_bind_descriptor_sets(cmd, point, self.layout, 0, &[set], &[]);
            device.cmd_bind_pipeline(cmd, point, self.mark);
            device.cmd_draw_indirect(cmd, runs, 0, 1, 16);
            for class in Class::DRAWN {
                // The host's pixels are the ground: nothing to draw on them.
                if class == Class::Ground && (flat.is_some() || copied || host) {
                    continue;
                }
                device.cmd_bind_pipeline(cmd, point, self.pipeline_of(variant.class(class)));
                // The model's pixels lie within `area`, the near pixels within it grown by the
                // classes' reach and a mask block (and a line's ink beyond the model's edge): a
                // CPU driver bins and stencil-tests no tile outside.
                let whole = vk::Rect2D { offset: vk::Offset2D::default(), extent };
                let scissor = match class {
                    Class::Geometry => area.unwrap_or(whole),
                    Class::Near => area.map_or(whole, |a| grow(a, near_margin, extent)),
                    _ => whole,
                };
                device.cmd_set_scissor(cmd, 0, &[scissor]);
                device.cmd_draw(cmd, 3, 1, 0, 0);
            }
            device.cmd_end_rendering(cmd);
        }
        // The stencil is left read-only, as the frame's other passes had it (the shading pass
        // a readback runs tests it).
        stencil_layout(layout, read_only);
    }

    /// Paints the ground of `variant` into `ground` if it is not painted from the same inputs
    /// yet (the ground's class on every pixel), and copies it into `target` (in
    /// `COLOR_ATTACHMENT_OPTIMAL` before and after).
    fn copy_ground(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        (ground, target, extent): (GroundCopy, vk::Image, vk::Extent2D),
        variant: Variant,
        frame: &FrameUniforms,
        set: vk::DescriptorSet,
    ) {
        let range = crate::vk::memory::full_range(vk::ImageAspectFlags::COLOR);
        let key = GroundKey::of(variant, frame, self.silk_view.get());
        if self.ground_made.get() != Some((ground.image, key)) {
            let silk = self.pipeline_of(variant.class(Class::Silk));
            sync::image_barrier(
                device,
                cmd,
                ground.image,
                range,
                Access::TRANSFER_READ,
                Access::COLOR_ATTACHMENT_WRITE,
                vk::ImageLayout::UNDEFINED,
                vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            );
            let painted = (ground.view, extent, pipeline::Contents::Discard, None);
            pipeline::draw_fullscreen(device, cmd, painted, None, silk, (self.layout, set));
            sync::image_barrier(
                device,
                cmd,
                ground.image,
                range,
                Access::COLOR_ATTACHMENT_WRITE,
                Access::TRANSFER_READ,
                vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            );
            self.ground_made.set(Some((ground.image, key)));
        }
        sync::image_barrier(
            device,
            cmd,
            target,
            range,
            Access::COLOR_ATTACHMENT_WRITE,
            Access::TRANSFER_WRITE,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
        );
        let layers = vk::ImageSubresourceLayers::default()
            .aspect_mask(vk::ImageAspectFlags::COLOR)
            .layer_count(1);
        let region = vk::ImageCopy::default()
            .src_subresource(layers)
            .dst_subresource(layers)
            .extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 });
        // SAFETY: a command buffer in the recording state; both images live, of `extent`, in
        // the layouts named.
        unsafe {
            device.cmd_copy_image(
                cmd,
                ground.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                target,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[region],
            );
        }
        // The classes' draws load what the copy wrote.
        let attachment = Access {
            stage: vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
            access: vk::AccessFlags2::from_raw(
                vk::AccessFlags2::COLOR_ATTACHMENT_READ.as_raw()
                    | vk::AccessFlags2::COLOR_ATTACHMENT_WRITE.as_raw(),
            ),
        };
        sync::image_barrier(
            device,
            cmd,
            target,
            range,
            Access::TRANSFER_WRITE,
            attachment,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        );
    }

    /// The pipeline of `variant`, or (unprepared: a caller's mistake) one that covers it, or
    /// failing that the first prepared.
    fn pipeline_of(&self, variant: Variant) -> vk::Pipeline {
        let own = self.pipelines.iter().find(|(v, _)| *v == variant);
        let covering = || self.pipelines.iter().find(|(v, _)| v.covers(variant));
        own.or_else(covering).or(self.pipelines.first()).map_or(vk::Pipeline::null(), |(_, p)| *p)
    }

    /// Forgets the ground last painted (its image is about to be replaced).
    pub fn forget_ground(&self) {
        self.ground_made.set(None);
    }

    /// The colour the ground's class of `variant` draws when it is one colour: the paper
    /// (`paper`, linear) without silk or in the lines view, nothing on a transparent ground.
    /// Only for sRGB targets, which encode a clear value as they encode the shader's output;
    /// `None` otherwise (the class is drawn).
    pub fn flat_ground(&self, variant: Variant, paper: [f32; 3]) -> Option<vk::ClearColorValue> {
        let [r, g, b] = paper;
        let flat = match variant.view {
            View::Lines => Some([r, g, b, 1.0]),
            View::Final if variant.layers.transparent => Some([0.0; 4]),
            View::Final if variant.layers.silk == SilkLayer::None => Some([r, g, b, 1.0]),
            _ => None,
        };
        flat.filter(|_| is_srgb(self.target_format)).map(|float32| vk::ClearColorValue { float32 })
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        let device = ctx.device();
        // SAFETY: created by this pass; null handles are ignored.
        unsafe {
            for (_, pipeline) in self.pipelines {
                device.destroy_pipeline(pipeline, None);
            }
            device.destroy_pipeline(self.mark, None);
            device.destroy_pipeline_layout(self.layout, None);
        }
        if let Some(set) = &self.set {
            set.destroy(device);
        }
    }
}

/// `area` grown by `by` pixels each side, within `extent`.
fn grow(area: vk::Rect2D, by: i32, extent: vk::Extent2D) -> vk::Rect2D {
    let x0 = (area.offset.x - by).max(0);
    let y0 = (area.offset.y - by).max(0);
    let x1 = (area.offset.x + area.extent.width as i32 + by).min(extent.width as i32);
    let y1 = (area.offset.y + area.extent.height as i32 + by).min(extent.height as i32);
    vk::Rect2D {
        offset: vk::Offset2D { x: x0, y: y0 },
        extent: vk::Extent2D { width: (x1 - x0).max(0) as u32, height: (y1 - y0).max(0) as u32 },
    }
}
