//! The stroke stage (SPEC §5, "Brush strokes"): a frame's object-space segments chained end to
//! end into strokes on the GPU, between a line pass's cull stage and its draw, so that each
//! segment is drawn with its stroke's width profile (`lines.profile`) at its arc length and a
//! stroke shorter than `lines.min_length` is not drawn at all. The interior-line pass uses it
//! ([`crate::passes::interior`]).
//!
//! The cull stage writes a stroke input per segment it appends (`glsl/strokes.glsl`): the
//! ends in pixels, a key per end (the mesh edge or vertex it lies on), its type, whether it is
//! seen and how much of it is inked. `glsl/strokes.comp` then, in dispatches sized on the GPU
//! from the draw's instance count:
//! 1. puts every seen segment's ends into a hash table by key;
//! 2. joins each end to the one other end of its type that meets it there and is its
//!    straightest continuation, when that end chooses it too and the turn is within the style's
//!    angle (a junction of three or more lines, or a sharp turn, ends the strokes there);
//! 3. ranks the chains by pointer jumping (Wyllie): each directed end learns its chain's
//!    length beyond it, its chain's last end, and the least segment on the way with the arc
//!    to it, in [`STROKE_ROUNDS`] rounds; a closed loop (its ends never run out of
//!    successors) is one stroke opened at its least segment, each segment placed by its arcs
//!    to that segment either way round;
//! 4. writes each segment's arc length from its stroke's start (the end higher on the page),
//!    its stroke's length and how the stroke ends (free or at a break), or drops it;
//! 5. with `lines.stroke_smoothing`, smooths each stroke's path on screen in
//!    [`STROKE_SMOOTH_ROUNDS`] rounds: each joint moved to 2 B − B B of the joints along the
//!    stroke, B the mean of the seven around it (a ripple from joint to joint smoothed, a bend
//!    not pulled in as B alone would), never further than the tolerance from the true line
//!    (free ends and breaks stay), and writes each segment end's offset for the draw: the ink
//!    does not trace a scan's ripples.
//!
//! Everything stays on the GPU: no readback, no CPU work per frame but the recording.

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::error::Result;
use crate::gpu::types::bytes_of;
use crate::passes::contours::BufferSet;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::Buffer;
use crate::vk::pipeline;
use crate::vk::shaders::shared::{
    MAX_INK_RADIUS, PROFILE_EVEN, PROFILE_IRON, STROKES_ARGS, STROKES_INIT, STROKES_INSERT,
    STROKES_JUMP, STROKES_LINK, STROKES_PARAMS, STROKES_SMOOTH, STROKE_CAPACITY, STROKE_DROPPED,
    STROKE_END_BREAK, STROKE_MATERIAL_SHIFT, STROKE_ROUNDS, STROKE_SMOOTH_ROUNDS,
    STROKE_START_BREAK, STROKE_UNCHAINED, STROKE_VISIBLE,
};
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};

/// The bytes of one stroke input (`StrokeInput`).
const INPUT_BYTES: u64 = 32;
/// The bytes of one segment's place along its stroke (`StrokePlace`).
const PARAM_BYTES: u64 = 32;
/// The bytes of one node's ranks (`StrokeNode`).
const NODE_BYTES: u64 = 32;
/// The bytes of one hash-table slot.
const SLOT_BYTES: u64 = 32;

/// The set: the inputs, the table, the two rank buffers, the links, the slots, the params, the
/// dispatch arguments, the smoothed path, the producer's draw, the table's texel view. What a
/// dispatch reads at a per-invocation index is a texel buffer ([`Context::texel_view`] says why).
const BINDINGS: [descriptors::Binding; 11] = {
    let texels = vk::DescriptorType::STORAGE_TEXEL_BUFFER;
    let mut bindings = descriptors::storage_buffers::<11>(vk::ShaderStageFlags::COMPUTE);
    let mut i = 0;
    while i < TEXEL_BINDINGS.len() {
        bindings[TEXEL_BINDINGS[i]].1 = texels;
        i += 1;
    }
    bindings
};

/// The bindings of [`BINDINGS`] that are texel buffers: the inputs, the ranks, the links, the
/// slots, the path and the table's texel view.
const TEXEL_BINDINGS: [usize; 7] = [0, 2, 3, 4, 5, 8, TABLE_TEXELS as usize];

/// The binding of the table's texel view (LINK reads the table through it).
const TABLE_TEXELS: u32 = 10;

/// Indices into [`StrokeBuffers::buffers`], their bindings (the producer's draw, binding 9,
/// is not one).
const INPUTS: usize = 0;
const TABLE: usize = 1;
const PARAMS: usize = 6;
const ARGS: usize = 7;

/// The dispatch kinds in pipeline order.
const MODES: [u32; 7] = [
    STROKES_ARGS,
    STROKES_INSERT,
    STROKES_LINK,
    STROKES_INIT,
    STROKES_JUMP,
    STROKES_PARAMS,
    STROKES_SMOOTH,
];

/// The push constants of `glsl/strokes.comp`.
#[repr(C)]
#[derive(Clone, Copy, Default)]
struct Push {
    capacity: u32,
    table_mask: u32,
    parity: u32,
    min_length: f32,
    turn_cos: f32,
    alone_only: u32,
    tolerance: f32,
    last: u32,
}

/// What a frame's strokes are made with: the shortest stroke drawn and the sharpest turn a
/// stroke runs through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokeRules {
    /// Strokes whose inked length is shorter, in pixels, are dropped.
    pub min_length_px: f32,
    /// The cosine of the largest turn, between one segment and the next, within a stroke.
    pub turn_cos: f32,
    /// Only a short stroke free at both ends is dropped, not one that meets another line (the
    /// outlines': a mesh's contour breaks at its junctions into pieces that are still the
    /// outline); else every short stroke is (the interior lines', drawn alone).
    pub alone_only: bool,
    /// How far the smoothing may move a stroke's path from the true line, in pixels; 0 does
    /// not smooth.
    pub smoothing_px: f32,
}

/// What a frame's line pass chains its segments with: the renderer's stroke stage and the
/// rules.
#[derive(Clone, Copy)]
pub struct Strokes<'a> {
    /// The stage (one per renderer, for both line passes; made when a style first draws
    /// object-space lines). None: the segments are drawn unchained, of even widths.
    pub stage: Option<&'a StrokeStage>,
    /// The rules.
    pub rules: StrokeRules,
    /// Called where the stage's recording starts (`false`) and ends (`true`), whether or not
    /// there is a stage: the frame's timestamps of the strokes.
    pub clock: Option<&'a dyn Fn(bool)>,
}

impl Strokes<'_> {
    /// Records the stage over `buffers` with these rules (see [`StrokeStage::record`]),
    /// between the clock's two calls.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        buffers: &StrokeBuffers,
        readers: Access,
    ) {
        if let Some(clock) = self.clock {
            clock(false);
        }
        if let Some(stage) = self.stage {
            stage.record(device, cmd, buffers, self.rules, readers);
        }
        if let Some(clock) = self.clock {
            clock(true);
        }
    }
}

/// One producer's stroke buffers: the inputs its cull stage writes and the params its draw
/// reads (both bound in the producer's own set too), with the stage's working buffers and
/// their set. Made with the producer's records, never per frame.
pub struct StrokeBuffers {
    /// By binding, without the producer's draw (binding 9): the inputs, the table, the ranks A
    /// and B, the links, the slots, the params, the arguments, the smoothed path.
    buffers: BufferSet,
    capacity: u32,
    table_mask: u32,
}

impl StrokeBuffers {
    /// The buffers for up to `segments` segments of a producer (at most [`STROKE_CAPACITY`]
    /// are chained) whose indirect draw is `draw`, the table zeroed.
    pub fn new(ctx: &Context, segments: u32, draw: vk::Buffer) -> Result<StrokeBuffers> {
        let capacity = segments.clamp(1, STROKE_CAPACITY);
        // Two ends a segment, the table at most half full.
        let slots = (4 * u64::from(capacity)).next_power_of_two();
        let nodes = 2 * u64::from(capacity);
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let none = vk::BufferUsageFlags::empty();
        let located = |name: &str, bytes: u64, usage| {
            ctx.create_buffer(name, bytes, usage, MemoryLocation::GpuOnly)
        };
        let (uint, uint2, uint4) =
            (vk::Format::R32_UINT, vk::Format::R32G32_UINT, vk::Format::R32G32B32A32_UINT);
        let made = BufferSet::new(ctx, &BINDINGS, |buffers| {
            let table_usage = storage | vk::BufferUsageFlags::TRANSFER_DST;
            // The inputs, the params and the count are read back for the vector ink.
            let read = vk::BufferUsageFlags::TRANSFER_SRC;
            let args_usage = storage | vk::BufferUsageFlags::INDIRECT_BUFFER | read;
            let capacity = u64::from(capacity);
            // The producer's cull stage writes the inputs as a storage buffer.
            let inputs = capacity * INPUT_BYTES;
            buffers.push(ctx.create_texels("stroke inputs", inputs, storage | read, uint4)?);
            let table = slots * SLOT_BYTES;
            buffers.push(ctx.create_texels("stroke table", table, table_usage, uint)?);
            buffers.push(ctx.create_texels("stroke ranks", nodes * NODE_BYTES, none, uint4)?);
            let swap = nodes * NODE_BYTES;
            buffers.push(ctx.create_texels("stroke ranks (swap)", swap, none, uint4)?);
            buffers.push(ctx.create_texels("stroke links", nodes * 8, none, uint2)?);
            buffers.push(ctx.create_texels("stroke slots", nodes * 4, none, uint)?);
            // Written here, read by the producer's draw through its texel view.
            let params_usage = storage | vk::BufferUsageFlags::TRANSFER_DST | read;
            let params = capacity * PARAM_BYTES;
            buffers.push(ctx.create_texels("stroke params", params, params_usage, uint4)?);
            buffers.push(located("stroke arguments", 32, args_usage)?);
            // The smoothed path: two halves of a position per node.
            let path = 2 * nodes * 8;
            buffers.push(ctx.create_texels(
                "stroke path",
                path,
                none,
                vk::Format::R32G32_SFLOAT,
            )?);
            Ok(())
        });
        let buffers = made?;
        // The producer's draw, which the stage only reads, and the table's texel view.
        let table_texels = buffers.buffers[TABLE].texels;
        descriptors::write(
            ctx.device(),
            buffers.set.set,
            &[
                (9, Resource::StorageBuffer(draw)),
                (TABLE_TEXELS, Resource::TexelBuffer(table_texels)),
            ],
        );
        let table = buffers.buffers[TABLE].raw;
        let params = buffers.buffers[PARAMS].raw;
        let zeroed = ctx.submit_once(|cmd| {
            // SAFETY: a command buffer in the recording state; the buffers are ours. The table
            // empty; every segment unchained until a stroke stage places it (its flags, and
            // its place's bits, STROKE_UNCHAINED).
            unsafe {
                ctx.device().cmd_fill_buffer(cmd, table, 0, vk::WHOLE_SIZE, 0);
                ctx.device().cmd_fill_buffer(cmd, params, 0, vk::WHOLE_SIZE, STROKE_UNCHAINED);
            }
            sync::memory_barrier(ctx.device(), cmd, Access::TRANSFER_WRITE, STAGE);
        });
        let strokes = StrokeBuffers { buffers, capacity, table_mask: (slots - 1) as u32 };
        match zeroed {
            Ok(()) => Ok(strokes),
            Err(e) => {
                strokes.destroy(ctx);
                Err(e)
            }
        }
    }

    /// The stroke buffers of a producer whose buffers and set are `producer`, its indirect
    /// draw at index `draw`, for up to `segments` segments; the inputs and the params are
    /// bound in the producer's set at `bindings`. On a failure `producer` is destroyed too.
    pub fn attach(
        ctx: &Context,
        segments: u32,
        producer: BufferSet,
        draw: usize,
        bindings: [u32; 2],
    ) -> Result<(BufferSet, StrokeBuffers)> {
        let strokes = match StrokeBuffers::new(ctx, segments, producer.buffers[draw].raw) {
            Ok(strokes) => strokes,
            Err(e) => {
                producer.destroy(ctx);
                return Err(e);
            }
        };
        // The producer's cull writes the inputs (a storage buffer); its draw reads the params
        // through their texel view.
        let resources = [
            (bindings[0], Resource::StorageBuffer(strokes.inputs().raw)),
            (bindings[1], Resource::TexelBuffer(strokes.params().texels)),
        ];
        descriptors::write(ctx.device(), producer.set.set, &resources);
        Ok((producer, strokes))
    }

    /// The stroke inputs, which the producer's cull stage writes.
    pub fn inputs(&self) -> &Buffer {
        &self.buffers.buffers[INPUTS]
    }

    /// Each segment's place along its stroke, which the producer's draw reads.
    pub fn params(&self) -> &Buffer {
        &self.buffers.buffers[PARAMS]
    }

    /// The last frame's segments as its stroke stage left them (the frames before must be
    /// done: read after the frame's fence, as every readback is).
    pub fn read(&self, ctx: &Context) -> Result<Vec<PlacedSegment>> {
        let any = Access::ANY;
        // The arguments' seventh word: the segment count (glsl/strokes.comp, ARGS).
        let args = ctx.read_buffer(&self.buffers.buffers[ARGS], 24, 4, any)?;
        let count = u32::from_le_bytes([args[0], args[1], args[2], args[3]]).min(self.capacity);
        let bytes = u64::from(count) * INPUT_BYTES;
        let inputs = ctx.read_buffer(self.inputs(), 0, bytes, any)?;
        let params = ctx.read_buffer(self.params(), 0, u64::from(count) * PARAM_BYTES, any)?;
        let word = |b: &[u8], i: usize| {
            u32::from_le_bytes([b[4 * i], b[4 * i + 1], b[4 * i + 2], b[4 * i + 3]])
        };
        let half = |h: u32| -> [f32; 2] {
            [crate::color::f16_to_f32(h as u16), crate::color::f16_to_f32((h >> 16) as u16)]
        };
        Ok(inputs
            .chunks_exact(INPUT_BYTES as usize)
            .zip(params.chunks_exact(PARAM_BYTES as usize))
            .map(|(input, param)| {
                let f = |b: &[u8], i: usize| f32::from_bits(word(b, i));
                let (o0, o1) = (half(word(param, 5)), half(word(param, 6)));
                PlacedSegment {
                    ends: [
                        [f(input, 0) + o0[0], f(input, 1) + o0[1]],
                        [f(input, 2) + o1[0], f(input, 3) + o1[1]],
                    ],
                    like: word(input, 6),
                    place: [f(param, 0), f(param, 1), f(param, 2), f(param, 3)],
                    flags: word(param, 4),
                    name: word(param, 7),
                }
            })
            .collect())
    }

    /// Destroys the buffers and the set. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        self.buffers.destroy(ctx);
    }
}

/// One segment of a frame's strokes as the stroke stage left it, read back
/// ([`StrokeBuffers::read`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedSegment {
    /// Its ends in pixels, where the stroke's smoothed path has them.
    pub ends: [[f32; 2]; 2],
    /// The cull stage's `StrokeInput.info.z`: the line type in the low byte, `STROKE_VISIBLE`,
    /// `STROKE_OUTER`, the material `<< STROKE_MATERIAL_SHIFT`.
    pub like: u32,
    /// The arc length from the stroke's start to ends 0 and 1, the stroke's length (px), and
    /// its ink load.
    pub place: [f32; 4],
    /// `STROKE_*` flags.
    pub flags: u32,
    /// The stroke's name, the same on all its segments (0: none).
    pub name: u32,
}

/// A brush stroke of a frame, as the raster frame draws it: the segments the stroke stage
/// chained, in order along it ([`strokes_of`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    /// The segments' `like` (type, `STROKE_OUTER`, material; without `STROKE_VISIBLE`).
    pub like: u32,
    /// The joints along the stroke from its start, pixels (on the smoothed path).
    pub points: Vec<[f32; 2]>,
    /// The stroke's full width at each joint, pixels, as the draw stage widens it.
    pub widths: Vec<f32>,
    /// Its ink load (the mean inked share of its length).
    pub load: f32,
}

impl Stroke {
    /// The stroke's line type, as its producer numbers them.
    pub fn kind(&self) -> u32 {
        self.like & 0xFF
    }

    /// The stroke's material.
    pub fn material(&self) -> usize {
        (self.like >> STROKE_MATERIAL_SHIFT) as usize
    }
}

/// A frame's brush strokes, read back ([`crate::frame::renderer::Renderer::read_strokes`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStrokes {
    /// The outlines' (with `lines.method = "object"`; none with the screen-space method, whose
    /// outlines are pixels, not strokes). [`Stroke::kind`]: 0 silhouette, 1 convex crease,
    /// 2 concave crease, 3 material boundary.
    pub contours: Vec<Stroke>,
    /// The interior lines'. [`Stroke::kind`]: `INTERIOR_SUGGESTIVE`, `INTERIOR_RIDGE`,
    /// `INTERIOR_VALLEY`.
    pub interior: Vec<Stroke>,
}

/// The width profile `glsl/strokes.glsl`'s `stroke_width` gives: the share of a line's width at
/// arc length `u` px along a stroke of `length` px with `flags` (`STROKE_*`), in profile
/// `profile` (`PROFILE_*`) with a taper of `taper` px. The same formula, so that the vector ink
/// draws the raster frame's strokes.
pub fn stroke_width(u: f32, length: f32, flags: u32, profile: u32, taper: f32) -> f32 {
    let taper = taper.min(0.4 * length);
    // (A NaN taper draws even, as the shader's `!(taper > 0.0)`.)
    if profile == PROFILE_EVEN || taper.is_nan() || taper <= 0.0 {
        return 1.0;
    }
    let smoothstep = |x: f32| {
        let t = (x / taper).clamp(0.0, 1.0);
        t * t * (3.0 - 2.0 * t)
    };
    let mix = |a: f32, b: f32, t: f32| a + (b - a) * t;
    let from_start = u.clamp(0.0, length);
    let to_end = (length - u).clamp(0.0, length);
    let start_break = flags & STROKE_START_BREAK != 0;
    let end_break = flags & STROKE_END_BREAK != 0;
    if profile == PROFILE_IRON {
        let lift = if end_break { 0.7 } else { 0.3 };
        return mix(lift, 1.0, smoothstep(to_end));
    }
    let a = if start_break { 0.6 } else { 0.15 };
    let b = if end_break { 0.6 } else { 0.15 };
    let ends = mix(a, 1.0, smoothstep(from_start)).min(mix(b, 1.0, smoothstep(to_end)));
    let s = if length > 0.0 { from_start / length } else { 0.5 };
    ends * (1.0 + 0.25 * (std::f32::consts::PI * s).sin())
}

/// The strokes `segments` make: the seen segments of each named stroke in order along it,
/// dropped strokes (specks) left out; `style_of(like)` is a segment's line width (px) and
/// profile (`PROFILE_*`), `taper` the style's taper in px. A stroke's joints widen as the draw
/// stage widens them: the profile, but no thinner than 1.25 px where the line is wider, and
/// no wider than the ink window. Segments beyond the stage's capacity are not in a stroke,
/// and not here.
pub fn strokes_of(
    segments: &[PlacedSegment],
    style_of: impl Fn(u32) -> (f32, u32),
    taper: f32,
) -> Vec<Stroke> {
    let chained = |s: &&PlacedSegment| {
        s.name != 0
            && s.flags & (STROKE_UNCHAINED | STROKE_DROPPED) == 0
            && s.like & STROKE_VISIBLE != 0
    };
    let mut named: Vec<&PlacedSegment> = segments.iter().filter(chained).collect();
    let at = |s: &PlacedSegment| s.place[0].min(s.place[1]);
    named.sort_by(|a, b| a.name.cmp(&b.name).then(at(a).total_cmp(&at(b))));
    let widest = (MAX_INK_RADIUS * 2 + 1) as f32;
    let mut strokes: Vec<Stroke> = Vec::new();
    for run in named.chunk_by(|a, b| a.name == b.name) {
        let first = run[0];
        let like = first.like & !STROKE_VISIBLE;
        let (width, profile) = style_of(like);
        let [_, _, length, load] = first.place;
        let widen = |u: f32| {
            (width * stroke_width(u, length, first.flags, profile, taper))
                .clamp(width.min(1.25), widest)
        };
        let mut points: Vec<[f32; 2]> = Vec::with_capacity(run.len() + 1);
        let mut widths = Vec::with_capacity(run.len() + 1);
        for s in run {
            // From its end nearer the stroke's start.
            let (near, far) = if s.place[0] <= s.place[1] { (0, 1) } else { (1, 0) };
            if points.is_empty() {
                points.push(s.ends[near]);
                widths.push(widen(s.place[near]));
            }
            points.push(s.ends[far]);
            widths.push(widen(s.place[far]));
        }
        strokes.push(Stroke { like, points, widths, load });
    }
    strokes
}

/// The stage's accesses: compute reads and writes of storage buffers.
const STAGE: Access = Access::COMPUTE_READ.and(Access::COMPUTE_WRITE);

/// Whether frames of `style` chain strokes: it draws object-space lines (the outlines with
/// the object-space method, or any interior line).
pub fn needed(style: &crate::style::Style) -> bool {
    style.lines.method == crate::style::LineMethod::Object || style.lines.any_interior()
}

/// The stroke stage's pipelines.
pub struct StrokeStage {
    set_layout: vk::DescriptorSetLayout,
    layout: vk::PipelineLayout,
    /// One per [`MODES`].
    pipelines: Vec<vk::Pipeline>,
}

impl StrokeStage {
    /// Creates the layouts and pipelines.
    pub fn new(ctx: &Context) -> Result<StrokeStage> {
        let device = ctx.device();
        let mut stage = StrokeStage {
            set_layout: vk::DescriptorSetLayout::null(),
            layout: vk::PipelineLayout::null(),
            pipelines: Vec::new(),
        };
        let built = (|| {
            stage.set_layout = descriptors::set_layout(device, &BINDINGS)?;
            let push = vk::PushConstantRange::default()
                .stage_flags(vk::ShaderStageFlags::COMPUTE)
                .size(std::mem::size_of::<Push>() as u32);
            stage.layout = pipeline::pipeline_layout(device, &[stage.set_layout], &[push])?;
            for mode in MODES {
                let spirv = spirv::STROKES_COMP;
                stage.pipelines.push(pipeline::compute_pipeline(
                    device,
                    spirv,
                    stage.layout,
                    mode,
                )?);
            }
            Ok(())
        })();
        match built {
            Ok(()) => Ok(stage),
            Err(e) => {
                stage.destroy(ctx);
                Err(e)
            }
        }
    }

    /// Records the stage over `strokes`, after the producer's cull stage (its writes of the
    /// inputs and the draw visible to compute reads) and before its draw, which may read the
    /// params once the barrier to `readers` this records is passed.
    pub fn record(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        strokes: &StrokeBuffers,
        rules: StrokeRules,
        readers: Access,
    ) {
        let mut push = Push {
            capacity: strokes.capacity,
            table_mask: strokes.table_mask,
            parity: 0,
            min_length: rules.min_length_px,
            turn_cos: rules.turn_cos,
            alone_only: u32::from(rules.alone_only),
            tolerance: rules.smoothing_px,
            last: 0,
        };
        let args = strokes.buffers.buffers[ARGS].raw;
        let point = vk::PipelineBindPoint::COMPUTE;
        let mode = |m: u32| MODES.iter().position(|&k| k == m).unwrap_or(0);
        // SAFETY: a command buffer in the recording state; the handles are this stage's and
        // the buffers', which outlive the frame.
        unsafe {
            device.cmd_bind_descriptor_sets(
                cmd,
                point,
                self.layout,
                0,
                &[strokes.buffers.set.set],
                &[],
            );
        }
        let dispatch = |m: u32, push: &Push, per_node: bool| {
            // SAFETY: as above; the arguments were written before a barrier to indirect reads.
            unsafe {
                device.cmd_bind_pipeline(cmd, point, self.pipelines[mode(m)]);
                let stage = vk::ShaderStageFlags::COMPUTE;
                device.cmd_push_constants(cmd, self.layout, stage, 0, bytes_of(push));
                if m == STROKES_ARGS {
                    device.cmd_dispatch(cmd, 1, 1, 1);
                } else {
                    device.cmd_dispatch_indirect(cmd, args, if per_node { 12 } else { 0 });
                }
            }
            sync::memory_barrier(device, cmd, STAGE, STAGE.and(Access::INDIRECT_READ));
        };
        // The last frame's indirect reads of the arguments are done before they are written.
        sync::memory_barrier(device, cmd, Access::INDIRECT_READ.and(STAGE), STAGE);
        dispatch(STROKES_ARGS, &push, false);
        dispatch(STROKES_INSERT, &push, false);
        dispatch(STROKES_LINK, &push, true);
        dispatch(STROKES_INIT, &push, true);
        for round in 0..STROKE_ROUNDS {
            push.parity = round % 2;
            dispatch(STROKES_JUMP, &push, true);
        }
        dispatch(STROKES_PARAMS, &push, false);
        if rules.smoothing_px > 0.0 {
            for round in 0..STROKE_SMOOTH_ROUNDS {
                push.parity = round % 2;
                push.last = u32::from(round + 1 == STROKE_SMOOTH_ROUNDS);
                dispatch(STROKES_SMOOTH, &push, true);
            }
        }
        sync::memory_barrier(device, cmd, STAGE, readers);
    }

    /// Destroys the pipelines and layouts. The GPU must be done with them.
    pub fn destroy(&self, ctx: &Context) {
        let device = ctx.device();
        // SAFETY: created by `new` on this device; null handles are ignored.
        unsafe {
            for &pipeline in &self.pipelines {
                device.destroy_pipeline(pipeline, None);
            }
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}
