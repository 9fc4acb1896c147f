// A line's screen-space quad, shared by the draw stages of the object-space lines
// (glsl/contour.vert, glsl/interior.vert): six vertices around the projected segment, half the
// line's width plus half a pixel of anti-aliasing margin each side and beyond each end.
// Needs `frame` (FrameUniforms) declared before it.

// Clips the clip-space segment p–q to 0 <= z <= w (Vulkan's near and far planes); false when
// nothing is left.
bool clip(inout vec4 p, inout vec4 q) {
    float t0 = 0.0;
    float t1 = 1.0;
    vec2 fp = vec2(p.z, p.w - p.z);
    vec2 fq = vec2(q.z, q.w - q.z);
    for (int i = 0; i < 2; ++i) {
        if (fp[i] < 0.0 && fq[i] < 0.0) {
            return false;
        }
        if (fp[i] < 0.0) {
            t0 = max(t0, fp[i] / (fp[i] - fq[i]));
        } else if (fq[i] < 0.0) {
            t1 = min(t1, fp[i] / (fp[i] - fq[i]));
        }
    }
    vec4 p0 = p;
    p = mix(p0, q, t0);
    q = mix(p0, q, t1);
    return t0 <= t1;
}

// Sets gl_Position to this vertex's corner of the quad around the world-space segment a–b,
// `width` pixels wide, its projected ends moved by `offsets` pixels (xy: a's, zw: b's; a
// stroke's smoothed path); `segment` gets the projected ends in pixels and `depths` what the
// fragment stage interpolates the line's depth from (1 / view depth at the ends; in parallel
// the view depths). False, with the vertex outside the clip volume, when nothing of the
// segment is in front of the eye.
bool line_quad(vec3 a, vec3 b, float width, vec4 offsets, out vec4 segment, out vec2 depths) {
    vec4 pa = frame.proj * (frame.view * vec4(a, 1.0));
    vec4 pb = frame.proj * (frame.view * vec4(b, 1.0));
    segment = vec4(0.0);
    depths = vec2(0.0);
    if (!clip(pa, pb) || !(pa.w > 0.0 && pb.w > 0.0)) {
        // Outside the clip volume and degenerate: no fragments.
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        return false;
    }
    vec2 sa = (pa.xy / pa.w * 0.5 + 0.5) * frame.extent + offsets.xy;
    vec2 sb = (pb.xy / pb.w * 0.5 + 0.5) * frame.extent + offsets.zw;
    vec2 along = sb - sa;
    float length_px = length(along);
    along = length_px > 1e-6 ? along / length_px : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    // Every pixel centre the line covers (within half its width and half a pixel of it) or
    // whose centre it crosses (within half a pixel's diagonal).
    float reach = max(0.5 * width + 0.5, 0.7072) + 0.01;
    // Corners: (end, side) for the two triangles of the quad.
    const vec2 corners[6] = vec2[](vec2(0.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
                                   vec2(0.0, -1.0), vec2(1.0, 1.0), vec2(0.0, 1.0));
    vec2 corner = corners[gl_VertexIndex % 6];
    vec2 end = corner.x > 0.5 ? sb + along * reach : sa - along * reach;
    vec2 pixel = end + across * (corner.y * reach);
    gl_Position = vec4(pixel / frame.extent * 2.0 - 1.0, 0.5, 1.0);
    segment = vec4(sa, sb);
    // In parallel, clip w is 1 and the view depth itself is linear on screen.
    depths = frame.orthographic > 0.5
        ? vec2(-(frame.view * vec4(a, 1.0)).z, -(frame.view * vec4(b, 1.0)).z)
        : vec2(1.0 / pa.w, 1.0 / pb.w);
    return true;
}
