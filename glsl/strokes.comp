#version 460
#extension GL_GOOGLE_include_directive : require
// The stroke stage (src/passes/strokes.rs): a frame's object-space segments, as their cull
// stage appended them, chained end to end into strokes and each given its place along its
// stroke, in kinds of dispatch (the specialization constant MODE, STROKES_*) that a frame
// records in order:
// - ARGS: the group counts of the dispatches that follow, from the draw's instance count;
// - INSERT: each seen segment's two ends into a hash table by their keys (an end is a node,
//   2 segment + end; the ends that meet on one mesh edge or vertex share a key);
// - LINK: each node's successor: the node it leads to through the end it meets, when exactly
//   one other end of its type meets it there as its best continuation and it is that end's best
//   (the turn between them within the style's angle); else the chain ends there, free or at a
//   break;
// - INIT (which also empties the table for the next frame), JUMP (STROKE_ROUNDS times):
//   pointer jumping (Wyllie's list ranking) over the nodes: each node's arc length to the end
//   of its chain, the chain's last node, the least segment on the way and the arc to it (a
//   closed loop, whose nodes never run out of successors, is opened at its least segment);
// - PARAMS: each segment's arc length from its stroke's start (the end higher on the page) and
//   the stroke's length, or dropped when its stroke is a speck: its inked length under
//   lines.min_length (and, for a producer that asks, free at both ends: an outline's stroke
//   between two junctions is a piece of the outline, not a speck);
// - SMOOTH (twice, with lines.stroke_smoothing): the stroke's path smoothed on screen: each
//   joint between two segments of a stroke moved to 2 B - B B of the joints around it along the
//   stroke (B the mean of seven), which smooths a ripple and does not pull a bend in, never
//   further than the tolerance from where it lies (a free end or a break stays put); the last
//   round writes each segment end's offset into its params.
#include "shared.h"
#include "strokes.glsl"

layout(local_size_x = STROKE_GROUP_SIZE) in;
layout(constant_id = 0) const uint MODE = STROKES_ARGS;

// A node's ranks after the rounds so far: its successor, the last node reached, the node of
// the least segment on the way (its own to start with; of equals, the nearest), the arc length
// (x) and the inked length (y) beyond its segment up to and with the successor's, and to the
// least segment (the segments strictly between).
struct StrokeNode {
    uint succ;
    uint term;
    uint least;
    uint pad;
    vec2 beyond;
    vec2 to_least;
};

// Texel buffers where a dispatch reads at a per-invocation index (a CPU driver gathers a texel
// for all lanes at once, but reads a storage buffer one lane and one component at a time); the
// table stays a storage buffer for its atomics, with a texel view for LINK's reads.
// Two texels a segment: its ends (float bits), its info.
layout(set = 0, binding = 0, rgba32ui) uniform readonly uimageBuffer inputs;
// The producer's indirect draw (VkDrawIndirectCommand): its instance count is the segments'.
layout(set = 0, binding = 9, std430) readonly buffer Draw { uint draw[]; };
// Slots of 8: the key (0: empty), the count of ends, up to 4 of them, 2 unused.
layout(set = 0, binding = 1, std430) buffer Table { uint table[]; };
layout(set = 0, binding = 10, r32ui) uniform readonly uimageBuffer table_texels;
// Two texels a node (StrokeNode).
layout(set = 0, binding = 2, rgba32ui) uniform restrict uimageBuffer nodes_a;
layout(set = 0, binding = 3, rgba32ui) uniform restrict uimageBuffer nodes_b;
// Per node: its successor (STROKE_NONE: none) and how its chain ends there (STROKE_LINKED,
// STROKE_FREE, STROKE_BREAK).
layout(set = 0, binding = 4, rg32ui) uniform restrict uimageBuffer links;
// Per node: its slot in the table (STROKE_NONE: none).
layout(set = 0, binding = 5, r32ui) uniform restrict uimageBuffer slot_of;
layout(set = 0, binding = 6, std430) writeonly buffer Params { StrokePlace params[]; };
// Two VkDispatchIndirectCommands (per segment, per node), then the segment count.
layout(set = 0, binding = 7, std430) buffer Args { uint args[]; };
// The smoothed path: per node, where its end lies (pixels), in two halves the SMOOTH rounds
// read and write in turn (parity 0 reads the first); INIT writes the first.
layout(set = 0, binding = 8, rg32f) uniform restrict imageBuffer path;

layout(push_constant) uniform Push {
    uint capacity;    // of the buffers, segments
    uint table_mask;  // slots - 1 (a power of two)
    uint parity;      // JUMP: 0 reads A and writes B, 1 the other way
    float min_length; // px (lines.min_length)
    float turn_cos;   // the cosine of the largest turn a stroke runs through
    uint alone_only;  // 1: only a stroke free at both ends (meeting no other line) is a speck
    float tolerance;  // SMOOTH: the farthest a joint moves, px
    uint last;        // SMOOTH: 1 in the last round, which writes the offsets
};

const uint PROBES = 64u;
// How many joints either way a SMOOTH round averages over.
const uint SMOOTH_REACH = 3u;
const float TURN_SPAN = 4.0;

vec4 input_ends(uint s) {
    return uintBitsToFloat(imageLoad(inputs, int(2u * s)));
}

uvec4 input_info(uint s) {
    return imageLoad(inputs, int(2u * s + 1u));
}

StrokeNode node_of(uvec4 p, uvec4 q) {
    return StrokeNode(p.x, p.y, p.z, p.w, uintBitsToFloat(q.xy), uintBitsToFloat(q.zw));
}

// Node i of `nodes` (nodes_a or nodes_b), and a store into it.
#define LOAD_NODE(nodes, i) node_of(imageLoad(nodes, int(2u * (i))), imageLoad(nodes, int(2u * (i) + 1u)))
#define STORE_NODE(nodes, i, r) \
    imageStore(nodes, int(2u * (i)), uvec4((r).succ, (r).term, (r).least, (r).pad)); \
    imageStore(nodes, int(2u * (i) + 1u), floatBitsToUint(vec4((r).beyond, (r).to_least)))

uvec2 link_of(uint n) {
    return imageLoad(links, int(n)).xy;
}

vec2 path_at(uint i) {
    return imageLoad(path, int(i)).xy;
}

void set_path(uint i, vec2 p) {
    imageStore(path, int(i), vec4(p, 0.0, 0.0));
}

uint slot_at(uint n) {
    return imageLoad(slot_of, int(n)).x;
}

uint segment_count() {
    return args[6];
}

bool seen(uint s) {
    return (input_info(s).z & STROKE_VISIBLE) != 0u;
}

// What a segment joins only its like by: its line type, material and weight.
uint kind_of(uint s) {
    return input_info(s).z & ~STROKE_VISIBLE;
}

// End e of segment s, pixels.
vec2 end_of(uint s, uint e) {
    vec4 ends = input_ends(s);
    return e == 0u ? ends.xy : ends.zw;
}

// The segment's length and its inked length, px.
vec2 lengths(uint s) {
    vec4 ends = input_ends(s);
    float l = distance(ends.xy, ends.zw);
    return vec2(l, l * clamp(uintBitsToFloat(input_info(s).w), 0.0, 1.0));
}

// How straight the way is from node `from` (leaving its segment through its end) into node
// `into` (entering its segment through its end): the cosine of the turn; 1 where either segment
// is shorter on screen than TURN_SPAN px (a line's direction at the mesh's scale is noise: a
// corner is a turn between segments long enough to see).
float straightness(uint from, uint into) {
    uint s = from >> 1u;
    uint t = into >> 1u;
    vec2 out_dir = end_of(s, from & 1u) - end_of(s, (from & 1u) ^ 1u);
    vec2 in_dir = end_of(t, (into & 1u) ^ 1u) - end_of(t, into & 1u);
    float lo = length(out_dir);
    float li = length(in_dir);
    if (lo < TURN_SPAN || li < TURN_SPAN) {
        return 1.0;
    }
    return dot(out_dir, in_dir) / (lo * li);
}

// A segment's place in an order that does not depend on where the cull stage put it (its slot
// is the order of atomics, which changes from run to run and frame to frame): a mix of its
// ends' keys, which are its mesh's (welded vertices, mesh edges).
uint stable_of(uint s) {
    uvec4 info = input_info(s);
    return stroke_hash(min(info.x, info.y) * 0x9E3779B9u + max(info.x, info.y));
}

// Whether node `a` comes before node `b` in that order (by slot only where the mixes collide).
bool node_before(uint a, uint b) {
    uint ka = stable_of(a >> 1u);
    uint kb = stable_of(b >> 1u);
    return ka != kb ? ka < kb : a < b;
}

// The best continuation of node `n` among the `count` ends of its slot `h`: the straightest
// end of its type at its place, other than its own segment's, within the turn allowed; of
// equals, the first in the stable order, so that the choice is the same every run.
uint best_of(uint n, uint h, uint count) {
    uint s = n >> 1u;
    uint best = STROKE_NONE;
    float best_cos = turn_cos;
    for (uint k = 0u; k < count; ++k) {
        uint o = imageLoad(table_texels, int(h * 8u + 2u + k)).x;
        uint t = o >> 1u;
        if (t == s || kind_of(t) != kind_of(s)
            || distance(end_of(s, n & 1u), end_of(t, o & 1u)) > 0.5) {
            continue;
        }
        float c = straightness(n, o);
        if (c > best_cos || (c == best_cos && (best == STROKE_NONE || node_before(o, best)))) {
            best_cos = c;
            best = o;
        }
    }
    return best;
}

StrokeNode jumped(StrokeNode node, StrokeNode next) {
    if ((next.least >> 1u) != (node.least >> 1u) && node_before(next.least, node.least)) {
        // Strictly between: up to the successor's segment, then on from it (without it when it
        // is the least itself).
        vec2 at_next = next.least == node.succ ? lengths(node.succ >> 1u) : vec2(0.0);
        node.to_least = node.beyond + next.to_least - at_next;
        node.least = next.least;
    }
    node.beyond += next.beyond;
    node.term = next.term;
    node.succ = next.succ;
    return node;
}

// Where node `n`'s end lies: at a joint of two segments of a stroke, midway between the two
// ends that meet there (they lie within half a pixel of each other), else the end itself.
vec2 joint(uint n) {
    vec2 p = end_of(n >> 1u, n & 1u);
    uvec2 link = link_of(n);
    if (link.y == STROKE_LINKED && link.x != STROKE_NONE) {
        uint partner = link.x ^ 1u;
        p = 0.5 * (p + end_of(partner >> 1u, partner & 1u));
    }
    return p;
}

// The node `steps` joints on from node `n` along its stroke, leaving each segment through the
// end away from the last (0 steps: `n`'s own segment's other end); STROKE_NONE past the
// stroke's end.
uint along(uint n, uint steps) {
    uint node = n ^ 1u;
    for (uint k = 0u; k < steps && node != STROKE_NONE; ++k) {
        uvec2 link = link_of(node);
        node = link.y == STROKE_LINKED ? link.x : STROKE_NONE;
    }
    return node;
}

// The mean of node `n`'s joint and the joints around it along its stroke in `path`'s half
// from `from`: itself and up to SMOOTH_REACH either way, as many on each side (the partner's
// own segment's other end is n's first joint ahead). The two nodes of a joint see the same
// joints, so they stay together.
vec2 box_mean(uint n, uint partner, uint from) {
    vec2 sum = path_at(from + n);
    float count = 1.0;
    for (uint k = 0u; k < SMOOTH_REACH; ++k) {
        uint back = along(n, k);
        uint ahead = along(partner, k);
        if (back == STROKE_NONE || ahead == STROKE_NONE) {
            break;
        }
        sum += path_at(from + back) + path_at(from + ahead);
        count += 2.0;
    }
    return sum / count;
}

// One SMOOTH round for node `n`. The first writes the box mean B(p) of the joints' places p;
// the second (the last) moves each joint to 2 B(p) - B(B(p)): smooth where the line ripples
// from joint to joint, and, unlike B alone, not pulled in where it curves (a box's mean lies
// inside a bend; twice it, twice as far), so an outline is not drawn inside the model. Never
// further than `tolerance` from the joint; a free end or a break stays where it is.
void smooth_round(uint n) {
    uint half_size = 2u * capacity;
    uvec2 link = link_of(n);
    bool joins = seen(n >> 1u) && link.y == STROKE_LINKED && link.x != STROKE_NONE;
    if (last == 0u) {
        set_path(half_size + n, joins ? box_mean(n, link.x ^ 1u, 0u) : path_at(n));
        return;
    }
    vec2 origin = joint(n);
    vec2 p = origin;
    if (joins) {
        vec2 once = path_at(half_size + n);
        vec2 twice = box_mean(n, link.x ^ 1u, half_size);
        vec2 moved = 2.0 * once - twice - origin;
        float far = length(moved);
        p = origin + (far > tolerance ? moved * (tolerance / far) : moved);
    }
    if (n / 2u < capacity) {
        vec2 offset = p - end_of(n >> 1u, n & 1u);
        if ((n & 1u) == 0u) {
            params[n >> 1u].flags.y = packHalf2x16(offset);
        } else {
            params[n >> 1u].flags.z = packHalf2x16(offset);
        }
    }
}

void main() {
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint index = group * STROKE_GROUP_SIZE + gl_LocalInvocationID.x;
    if (MODE == STROKES_ARGS) {
        if (index == 0u) {
            uint n = min(draw[1], capacity);
            args[0] = (n + STROKE_GROUP_SIZE - 1u) / STROKE_GROUP_SIZE;
            args[1] = 1u;
            args[2] = 1u;
            args[3] = (2u * n + STROKE_GROUP_SIZE - 1u) / STROKE_GROUP_SIZE;
            args[4] = 1u;
            args[5] = 1u;
            args[6] = n;
        }
        return;
    }
    uint n = segment_count();
    bool per_node = MODE == STROKES_LINK || MODE == STROKES_INIT || MODE == STROKES_JUMP
        || MODE == STROKES_SMOOTH;
    if (index >= (per_node ? 2u * n : n)) {
        return;
    }
    if (MODE == STROKES_INSERT) {
        uint s = index;
        for (uint e = 0u; e < 2u; ++e) {
            uvec4 info = input_info(s);
            uint key = e == 0u ? info.x : info.y;
            uint slot = STROKE_NONE;
            if (seen(s) && key != 0u) {
                uint h = stroke_hash(key) & table_mask;
                for (uint probe = 0u; probe < PROBES; ++probe) {
                    uint held = atomicCompSwap(table[h * 8u], 0u, key);
                    if (held == 0u || held == key) {
                        slot = h;
                        break;
                    }
                    h = (h + 1u) & table_mask;
                }
            }
            if (slot != STROKE_NONE) {
                uint k = atomicAdd(table[slot * 8u + 1u], 1u);
                if (k < 4u) {
                    table[slot * 8u + 2u + k] = 2u * s + e;
                }
            }
            imageStore(slot_of, int(2u * s + e), uvec4(slot));
        }
        return;
    }
    if (MODE == STROKES_LINK) {
        uint node = index;
        uint h = slot_at(node);
        uvec2 link = uvec2(STROKE_NONE, STROKE_FREE);
        if (h != STROKE_NONE) {
            uint count = imageLoad(table_texels, int(h * 8u + 1u)).x;
            if (count > 4u) {
                link.y = STROKE_BREAK;
            } else if (count >= 2u) {
                uint best = best_of(node, h, count);
                if (best != STROKE_NONE && best_of(best, h, count) == node) {
                    // Leaving through the end it meets, the way goes on out of best's other end.
                    link = uvec2(best ^ 1u, STROKE_LINKED);
                } else {
                    link.y = STROKE_BREAK;
                }
            }
        }
        imageStore(links, int(node), uvec4(link, 0u, 0u));
        return;
    }
    if (MODE == STROKES_INIT) {
        uint node = index;
        // The table emptied for the next frame (LINK, which reads it, is done).
        uint h = slot_at(node);
        if (h != STROKE_NONE) {
            table[h * 8u] = 0u;
            table[h * 8u + 1u] = 0u;
        }
        uint succ = link_of(node).x;
        StrokeNode r;
        r.succ = succ;
        r.term = succ == STROKE_NONE ? node : succ;
        r.least = node;
        r.pad = 0u;
        r.beyond = succ == STROKE_NONE ? vec2(0.0) : lengths(succ >> 1u);
        r.to_least = vec2(0.0);
        STORE_NODE(nodes_a, node, r);
        set_path(node, joint(node));
        return;
    }
    if (MODE == STROKES_SMOOTH) {
        smooth_round(index);
        return;
    }
    if (MODE == STROKES_JUMP) {
        uint node = index;
        if (parity == 0u) {
            StrokeNode r = LOAD_NODE(nodes_a, node);
            StrokeNode j = r.succ == STROKE_NONE ? r : jumped(r, LOAD_NODE(nodes_a, r.succ));
            STORE_NODE(nodes_b, node, j);
        } else {
            StrokeNode r = LOAD_NODE(nodes_b, node);
            StrokeNode j = r.succ == STROKE_NONE ? r : jumped(r, LOAD_NODE(nodes_b, r.succ));
            STORE_NODE(nodes_a, node, j);
        }
        return;
    }
    uint s = index;
    // STROKES_PARAMS.
    if (!seen(s)) {
        params[s] = StrokePlace(vec4(0.0), uvec4(STROKE_UNCHAINED, 0u, 0u, 0u));
        return;
    }
    StrokeNode r0 = LOAD_NODE(nodes_a, 2u * s);
    StrokeNode r1 = LOAD_NODE(nodes_a, 2u * s + 1u);
    vec2 own = lengths(s);
    if (r0.succ != STROKE_NONE || r1.succ != STROKE_NONE) {
        // A closed loop (still a successor after every round): one stroke, opened at its
        // least segment m's end 0 and running out of m's end 1 round to it. Each way round,
        // a node knows the arc to m; the way that meets m at its end 0 (its least node leaves
        // m through end 1) is forward.
        uint m = r0.least >> 1u;
        if ((r1.least >> 1u) != m) {
            // Each way round a different least: no loop but a chain too long to rank.
            params[s] = StrokePlace(vec4(0.0), uvec4(STROKE_UNCHAINED, 0u, 0u, 0u));
            return;
        }
        vec2 total;
        vec2 u;
        if (s == m) {
            uint next = link_of(2u * m + 1u).x;
            total = own + (next == STROKE_NONE ? vec2(0.0) : lengths(next >> 1u) + LOAD_NODE(nodes_a, next).to_least);
            u = vec2(0.0, own.x);
        } else {
            bool forward0 = (r0.least & 1u) == 1u;
            StrokeNode f = forward0 ? r0 : r1;
            StrokeNode b = forward0 ? r1 : r0;
            total = f.to_least + own + b.to_least + lengths(m);
            float out_at = total.x - f.to_least.x;
            u = forward0 ? vec2(out_at, out_at - own.x) : vec2(out_at - own.x, out_at);
        }
        uint flags = STROKE_START_BREAK | STROKE_END_BREAK
            | (total.y < min_length && alone_only == 0u ? STROKE_DROPPED : 0u);
        float load = total.x > 0.0 ? total.y / total.x : 0.0;
        params[s] = StrokePlace(vec4(u, total.x, load), uvec4(flags, 0u, 0u, 2u * m + 1u));
        return;
    }
    vec2 total = r0.beyond + r1.beyond + own;
    // The chain's two ends: its last node either way, leaving through its free end.
    vec2 p0 = end_of(r0.term >> 1u, r0.term & 1u);
    vec2 p1 = end_of(r1.term >> 1u, r1.term & 1u);
    uint end0 = link_of(r0.term).y;
    uint end1 = link_of(r1.term).y;
    // The stroke starts at its end higher on the page (then the one to the left), as a
    // painter draws.
    bool from0 = p0.y < p1.y - 0.5 || (abs(p0.y - p1.y) <= 0.5 && p0.x <= p1.x);
    vec2 u = from0 ? vec2(r0.beyond.x, r0.beyond.x + own.x) : vec2(r1.beyond.x + own.x, r1.beyond.x);
    uint start = from0 ? end0 : end1;
    uint finish = from0 ? end1 : end0;
    uint flags = (start == STROKE_BREAK ? STROKE_START_BREAK : 0u)
        | (finish == STROKE_BREAK ? STROKE_END_BREAK : 0u)
        | (total.y < min_length && (alone_only == 0u || (start == STROKE_FREE && finish == STROKE_FREE))
               ? STROKE_DROPPED
               : 0u);
    float load = total.x > 0.0 ? total.y / total.x : 0.0;
    // The stroke's name: its first node (+ 1), which no other stroke has.
    uint name = (from0 ? r0.term : r1.term) + 1u;
    params[s] = StrokePlace(vec4(u, total.x, load), uvec4(flags, 0u, 0u, name));
}
