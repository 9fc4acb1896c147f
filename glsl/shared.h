// Constants and struct layouts shared by the GLSL and the Rust (src/gpu/types.rs mirrors every
// struct here with #[repr(C)], and a test checks that the sizes agree).

#ifndef GONGBI_SHARED_H
#define GONGBI_SHARED_H

#define MAX_STEP_LEVELS 16

// The G-buffer's packed texels (src/passes/gbuffer.rs has the table):
// shading (r32ui): the shading normal, octahedral, 12 + 12 bits; k_v in the top 8 bits.
#define GBUFFER_NORMAL_BITS 12
#define GBUFFER_KV_SHIFT 24
// lines (r32ui): the facet normal, octahedral, 10 + 10 bits; the material id in 11 bits from
// bit 20; bit 31 set where the mesh's own normal faces away from the eye (n.v < 0).
#define GBUFFER_FACET_BITS 10
#define GBUFFER_MATERIAL_SHIFT 20
#define GBUFFER_MATERIAL_MASK 2047u
#define GBUFFER_FACING_AWAY 2147483648u

// The shaded texel (r32ui; src/passes/shading.rs): each channel of L_o as
// sqrt(L / SHADED_RANGE) in SHADED_CHANNEL_BITS bits (r from bit 0, then g, then b), and the
// step level + 1 from bit SHADED_LEVEL_SHIFT (0: background).
#define SHADED_RANGE 4.0
#define SHADED_CHANNEL_BITS 9
#define SHADED_LEVEL_SHIFT 27
// Every slot is evaluated for every pixel (a constant loop unrolls; a dynamic one costs more
// on SIMD CPU drivers), so the cap is small: key, fill and rim light, plus one.
#define MAX_DIRECTIONAL_LIGHTS 4
// Point lights: as many slots, summed only by the shading variant for scenes that have any.
#define MAX_POINT_LIGHTS 4

// Scale-free mean curvature (H times the bounding-box diagonal) at which the curvature
// weight k_v reaches its floor 1 - curvature_strength.
#define CURVATURE_SATURATION 8.0

// The shading pass's specialization constant: both variants are built, chosen per frame.
#define STEP_INPUT_REFLECTANCE 0u
#define STEP_INPUT_LIT 1u

// The composite's views (a specialization constant).
#define VIEW_FINAL 0u
#define VIEW_NORMAL 1u
#define VIEW_FACET_NORMAL 2u
#define VIEW_DEPTH 3u
#define VIEW_AMBIENT 4u
#define VIEW_CURVATURE 5u
#define VIEW_STEPS 6u
#define VIEW_LINES 7u
#define VIEW_DISTANCE 8u

// The composite's ground (a specialization constant): the style's, or transparent.
#define GROUND_SILK 0u
#define GROUND_TRANSPARENT 1u

// The composite's silk ground (a specialization constant, like the wash and the water line:
// a layer the style has off costs nothing).
#define SILK_NONE 0u
#define SILK_WEAVE 1u
#define SILK_IMAGE 2u

// The edge-detection pass's per-pixel flags (r32ui): which lines this pixel carries. A pixel
// carries a line when it is the nearer side of a line-making pair with a 4-neighbour and its
// material draws that line type. The pixel's material id is in the bits from EDGE_MATERIAL_SHIFT
// up (the ink's width and colour are its material's).
#define EDGE_SILHOUETTE 1u
#define EDGE_CREASE 2u
#define EDGE_MATERIAL 4u
#define EDGE_CONCAVE 8u
#define EDGE_LINES 7u
#define EDGE_MATERIAL_SHIFT 16
// The lines the wash and the water line measure their distance to: outlines, material
// boundaries and valleys (concave creases) — where a painter deepens the colour. Ridges
// (convex creases) stay light; they carry ink only.
#define EDGE_WASH_LINES 5u  // EDGE_SILHOUETTE | EDGE_MATERIAL
#define EDGE_GROUP_SIZE 8
// The edge pass's tile list (src/passes/edges.rs): the flags' VkDispatchIndirectCommand (its x
// the tiles listed) and a pad, the line masks' (one workgroup per EDGE_TILES_PER_MASK_GROUP
// tiles, two mask texels a tile) and a pad, then the tiles, x | y << 16.
#define EDGE_TILES_HEADER 8
#define EDGE_TILES_PER_MASK_GROUP 32
#define DISTANCE_GROUP_SIZE 8
// The silk ground (glsl/ground.comp), one R32_UINT a pixel: bits 0-11 the weave's brightness
// over GROUND_BRIGHTNESS_MAX, 12-21 the ageing's depth (0 to 1: the tint from white to
// GROUND_AGED_TINT), 22-31 the water line's wander (-1 to 1).
#define GROUND_GROUP_SIZE 8
#define GROUND_BRIGHTNESS_MAX 2.0
#define GROUND_AGED_TINT vec3(0.88, 0.80, 0.66)
// The distance field's kinds of dispatch (glsl/distance.comp), in bits 0-3 of its
// specialization constant, and where its line mask comes from in bits 4-7: the edge flags or
// the contour pass's centre-line mask.
#define DISTANCE_MASK 0u
#define DISTANCE_SEED 1u
#define DISTANCE_FLOOD 2u
#define DISTANCE_WIDTH 3u
#define DISTANCE_WIDTH_BLUR 4u
#define DISTANCE_SOURCE_SHIFT 4u
#define SEED_FLAGS 0u
#define SEED_CENTRES 1u
#define SEED_BOTH 2u
// The line mask's texel: a block of pixels this wide and high (32 bits).
#define LINE_MASK_WIDTH 8
#define LINE_MASK_HEIGHT 4
// The quarter-resolution seeds: one texel per block of pixels this wide and high.
#define SEED_BLOCK 4
// The composite finds the exact distance to the nearest line up to this many pixels away from
// the line mask (a specialization constant from 1 up): a window of 2 x 3 mask texels at most.
#define MAX_WATER_RADIUS 4

// The composite's classes of pixels (src/passes/classes.rs): each class has its own pipeline
// (a specialization constant), drawn where the stencil says. CLASS_ALL computes everything and
// draws the pixels with a line within reach (STENCIL_NEAR); CLASS_GEOMETRY the model's pixels
// with none (no ink, the distance from the seeds alone); CLASS_GROUND the ground's with none.
#define CLASS_ALL 0u
#define CLASS_GEOMETRY 1u
#define CLASS_GROUND 2u
// The stencil bits: the G-buffer pass sets STENCIL_GEOMETRY where a mesh covers the pixel; the
// composite sets STENCIL_NEAR on the runs of line-mask blocks within reach of a line.
#define STENCIL_GEOMETRY 1u
#define STENCIL_NEAR 2u
// glsl/classes.comp's kinds of dispatch: the mask of every inked pixel, then its runs.
#define CLASSES_MASK 0u
#define CLASSES_RUNS 1u
// CLASSES_MASK that also counts the interior lines' coverage (src/passes/interior.rs) as ink.
#define CLASSES_MASK_INTERIOR 2u
// The mask of every texel from the object-space lines' coverage (the contour pass's and the
// interior lines'): the edge pass does not run then, and lists no tiles.
#define CLASSES_MASK_OBJECT 3u
#define CLASSES_GROUP_SIZE 8
// A runs dispatch's workgroup scans this many rows of the mask, one an invocation.
#define CLASSES_ROWS_PER_GROUP 64

// The composite's ink window: coverage looks this many pixels around (a specialization
// constant from 1 up to this), so lines are at most 2 * MAX_INK_RADIUS + 1 px wide.
#define MAX_INK_RADIUS 3

// The lines view, sRGB: silhouette, convex crease, concave crease, material boundary.
#define LINE_COLOR_SILHOUETTE 0x1F3A93u
#define LINE_COLOR_CONVEX 0xC0392Bu
#define LINE_COLOR_CONCAVE 0xE67E22u
#define LINE_COLOR_MATERIAL 0x27AE60u
// ... and the interior lines: suggestive contour, ridge, valley.
#define LINE_COLOR_SUGGESTIVE 0x7D3C98u
#define LINE_COLOR_RIDGE 0x00838Fu
#define LINE_COLOR_VALLEY 0xC2185Bu

// Interior lines (src/passes/interior.rs): the kinds of segment, a segment's record, and the
// per-frame kernel's workgroup.
#define INTERIOR_SUGGESTIVE 0u
#define INTERIOR_RIDGE 1u
#define INTERIOR_VALLEY 2u
// A drawn segment's info.y (the cull stage's copy, glsl/interior_cull.comp): its kind in the
// low byte, the material under it from INTERIOR_MATERIAL_SHIFT up.
#define INTERIOR_KIND_MASK 255u
#define INTERIOR_MATERIAL_SHIFT 8
#define INTERIOR_GROUP_SIZE 64
// glsl/interior_cull.comp's kinds of dispatch: per vertex, then per triangle and crest.
#define INTERIOR_RADIAL 0u
#define INTERIOR_SEGMENTS 1u
// An interior line's ink fades in from its threshold to (1 + INTERIOR_FADE) times it: long
// enough a ramp that a line does not pop in as the view turns, short enough that a line
// wavering about its threshold is not drawn as faint dashes.
#define INTERIOR_FADE 0.5

// Brush strokes (src/passes/strokes.rs, glsl/strokes.comp): the object-space segments a frame
// draws chained end to end into strokes, each with its arc length, so that a stroke is drawn
// with a width profile along it and one shorter than lines.min_length not at all. Each
// segment's stroke input (StrokeInput) carries its ends in pixels and a key per end (0: none);
// ends of one type with one key and a turn within the style's angle are joined.
#define STROKE_GROUP_SIZE 64
// At most this many segments of a frame are chained (more are drawn as they are, even).
#define STROKE_CAPACITY 131072u
// Pointer-jumping rounds: chains and loops of up to 2^STROKE_ROUNDS segments are ranked exactly
// (a longer chain, whose two ways round find different least segments, is drawn unchained, of
// an even width); even, so that the ranks end where they began.
#define STROKE_ROUNDS 12u
// No node (a directed segment end: 2 segment + end).
#define STROKE_NONE 0xFFFFFFFFu
// StrokeInput.info.z: the segment's line type in its low byte, STROKE_VISIBLE when it is seen.
#define STROKE_VISIBLE 256u
// Above the flags, what else keeps segments apart: the line's material << STROKE_MATERIAL_SHIFT and
// STROKE_OUTER (the outer contour), so that a stroke is of one ink and one weight.
#define STROKE_OUTER 512u
#define STROKE_MATERIAL_SHIFT 16
// A chain's end: free (the line ends there) or a break (it meets another line, or turns).
#define STROKE_LINKED 0u
#define STROKE_FREE 1u
#define STROKE_BREAK 2u
// StrokePlace's flags: the stroke's start / end is a break; dropped (a stroke shorter than
// lines.min_length).
#define STROKE_START_BREAK 1u
#define STROKE_END_BREAK 2u
#define STROKE_DROPPED 4u
// Not in a stroke (not seen at its middle: the draw's own test, per pixel, decides where it is
// seen): drawn as it is, of an even width.
#define STROKE_UNCHAINED 8u
// glsl/strokes.comp's kinds of dispatch, in the order a frame records them.
#define STROKES_ARGS 0u
#define STROKES_INSERT 1u
#define STROKES_LINK 2u
#define STROKES_INIT 3u
#define STROKES_JUMP 4u
#define STROKES_PARAMS 5u
#define STROKES_SMOOTH 6u
// The rounds of smoothing a stroke's path takes (lines.stroke_smoothing): the box mean of the
// joints along it, then the box mean of that, from which each joint's place is made.
#define STROKE_SMOOTH_ROUNDS 2u
// The width profiles (lines.profile): even; iron wire (铁线描: even, a firm start, a short lift
// at the end); orchid leaf (兰叶描: swelling to its middle, tapering at both ends).
#define PROFILE_EVEN 0u
#define PROFILE_IRON 1u
#define PROFILE_ORCHID 2u

// The speck filter (glsl/specks.comp, src/passes/specks.rs): its kinds of dispatch, where the
// lines come from (bits), the line types it tells apart (silhouette, crease or convex crease,
// concave crease, material boundary, suggestive contour, ridge, valley), its workgroup's side.
#define SPECKS_MASK 0u
#define SPECKS_PRUNE 1u
#define SPECKS_FROM_FLAGS 1u
#define SPECKS_FROM_CONTOURS 2u
#define SPECKS_FROM_INTERIOR 4u
#define SPECKS_TYPES 7u
#define SPECKS_GROUP_SIZE 8


// Object-space contours (src/gpu/contours.rs): what a record's edge is (its a.w), and the channels
// of the contour coverage image (rgba8): silhouette, convex crease, concave crease, material.
#define CONTOUR_TWO_FACES 0u
#define CONTOUR_WEDGE 1u
#define CONTOUR_BOUNDARY 2u
// A record is four indices into the welded positions: a | kind << 30, b | CONTOUR_MATERIAL_BIT
// when the faces' materials differ, c0, c1.
#define CONTOUR_VERTEX_MASK 0x3FFFFFFFu
#define CONTOUR_MATERIAL_BIT 0x80000000u
// The cull stage's lines: the record's index | CONTOUR_OUTER (a silhouette with none of the
// model behind it) | CONTOUR_SECOND_FACE (the line is its second face's material's) |
// CONTOUR_SWAPPED (its faces run the other way round the eye's wedge) | the line type <<
// CONTOUR_KIND_SHIFT (0 silhouette, 1 convex crease, 2 concave crease, 3 material boundary); at
// most CONTOUR_INDEX_MASK + 1 records.
#define CONTOUR_INDEX_MASK 0x07FFFFFFu
#define CONTOUR_OUTER 0x08000000u
#define CONTOUR_SECOND_FACE 0x10000000u
#define CONTOUR_SWAPPED 0x20000000u
#define CONTOUR_KIND_SHIFT 30
#define CONTOUR_GROUP_SIZE 64
// A dispatch's width in groups; more groups go in further rows.
#define CONTOUR_GROUPS_PER_ROW 65535u

// The colours of the steps view, level 0 upward, sRGB 0xRRGGBB: distinct hues light to dark
// neighbours so adjacent levels never look alike.
#define STEP_COLOR_0 0x2B1B5Eu
#define STEP_COLOR_1 0x1F78B4u
#define STEP_COLOR_2 0x33A02Cu
#define STEP_COLOR_3 0xFFD92Fu
#define STEP_COLOR_4 0xE31A1Cu
#define STEP_COLOR_5 0xFF7F00u
#define STEP_COLOR_6 0x6A3D9Au
#define STEP_COLOR_7 0xB15928u
#define STEP_COLOR_8 0xA6CEE3u
#define STEP_COLOR_9 0xB2DF8Au
#define STEP_COLOR_10 0xFB9A99u
#define STEP_COLOR_11 0xFDBF6Fu
#define STEP_COLOR_12 0xCAB2D6u
#define STEP_COLOR_13 0x8DD3C7u
#define STEP_COLOR_14 0x666666u
#define STEP_COLOR_15 0xFFFFFFu

// How one material is painted (the style with the material's [materials."NAME"] overrides),
// in a storage buffer indexed by the G-buffer's material id, std430.
struct MaterialStyle {
    vec4 thresholds[MAX_STEP_LEVELS / 4];  // step thresholds, 4 per vec4, increasing; unused +inf
    vec4 levels[MAX_STEP_LEVELS / 4];      // step levels k_s, 4 per vec4
    vec4 ink[3];        // silhouette, crease, material: rgb ink (linear), a: width in px (0: off)
    vec4 wash;          // x: wash distance in px (0: off), y: strength, z: curve, w: steps.feather
    vec4 factors;       // x: m.k_a (the style's override applied), the G-buffer's t(uv) times it;
                        // y, z, w: the silhouette's, crease's, material boundary's profile (PROFILE_*)
    vec4 interior_ink[3];  // suggestive contour, ridge, valley: rgb ink (linear), a: width in px (0: off)
    vec4 interior_profiles; // x, y, z: their profiles (PROFILE_*)
    vec4 pigment;       // rgb: the style's pigment (linear), a: 1 where it replaces the G-buffer's colour
    vec4 form;          // x: the wash's reach as a share of the local form's width (0: wash.x alone)
};

// One frame's inputs, updated inside the command buffer (vkCmdUpdateBuffer), std140.
struct FrameUniforms {
    mat4 view;             // world -> view (right-handed, camera looks down -z)
    mat4 proj;             // view -> Vulkan clip space (y down, depth 0..1)
    vec4 ambient;          // rgb: c_l, a: l_s
    vec4 light_dir[MAX_DIRECTIONAL_LIGHTS];   // xyz: unit direction towards the light, view space
    vec4 light_color[MAX_DIRECTIONAL_LIGHTS]; // rgb: c_{l,j}, a: l_{s,j}; unused lights: 0
    vec4 point_position[MAX_POINT_LIGHTS];   // xyz: the point light's position, view space
    vec4 point_color[MAX_POINT_LIGHTS];      // rgb: c_{l,j}, a: l_{s,j}; unused lights: 0
    vec4 mean_light;       // rgb: the intensity-weighted mean light colour (Lit steps)
    vec4 paper;            // rgb: ground colour, linear
    vec4 silk;             // x: threads per output pixel (0: plain ground), y: contrast, z: slub, w: ageing
    vec4 silk_image;       // xy: the image's size on the output in px, z: 1 when an image replaces the weave
    vec4 silk_mean;        // rgb: the image's mean colour, linear (the glaze divides by it)
    vec4 water_line;       // x: water-line width in px (0: off), y: the widest ink's half width in px, z: variation
    vec4 distance_view;    // x: the distance the distance view shows as white, px
    vec4 ink[3];           // the style's silhouette, crease, material: rgb ink (linear), a: width in px (0: off); object-space lines use these, screen-space lines their material's
    vec4 edge_params;      // x: cos limit convex, y: cos limit concave, z: tau_z, w: pixel angle
    vec4 depth_range;      // x, y: linear depth shown as black and white by the depth view
    MaterialStyle material; // every material's, when they are all alike (no per-material reads)
    vec2 extent;           // output size in pixels
    vec2 tan_half_fov;     // tan(fov_x / 2), tan(fov_y / 2): pixel -> view ray; orthographic: the half width and height, world units
    float curvature_strength;
    float smoothed;        // 1: shade from the shading field's smoothed stream; 0: from the vertices' own
    float orthographic;    // 1: parallel rays along -z from the eye's plane; 0: perspective
    float host_cuts;       // 1: a host surface cutting in front of the model draws a silhouette (lines.host_cuts)
    vec4 interior_ink[3];  // suggestive contour, ridge, valley: rgb ink (linear), a: width in px (0: off)
    vec4 interior_params;  // x, y, z: the three types' thresholds (their ink fades in up to twice that)
    vec4 strokes;          // x: the profiles' taper, px (lines.stroke_taper); y, z, w: unused
    vec4 profiles;         // x, y, z: the silhouette's, crease's, material boundary's width profile (PROFILE_*); w: unused
    vec4 interior_profiles; // x, y, z: the suggestive contour's, ridge's, valley's
    vec4 silk_weave;       // x: the threads' irregularity (silk.irregularity), y: stains (silk.stains)
};

// Per material, in a uniform buffer bound with the material's textures.
struct MaterialUniforms {
    vec4 diffuse;          // rgb: Kd (linear), a: unused
    float _pad;            // (m.k_a is the material table's: the shading pass applies it)
    uint has_diffuse_texture;
    uint has_ambient_texture;
    uint index;            // material id written to the G-buffer
};

#endif
