#!/usr/bin/env python3
"""Stroke figures of a model's line drawing (issue 28): interior strokes and ink specks.

    python3 scripts/stroke-stats.py [MODEL] [--style gongbi] [--width 1920 --height 1080]
                                    [--orbit DEG] [--gongbi target/release/gongbi]

Renders MODEL (the built-in scene without one) with `gongbi render`'s own camera twice, the
lines view and the depth view, and measures on the lines view:

- interior strokes: 8-connected components of ink more than 6 px inside the model's outline
  (the depth view's model pixels, eroded), each measured along its skeleton (pixel steps, a
  diagonal step sqrt 2); the count of those at least 60 px long, and their lengths;
- specks: 8-connected components of any ink whose skeleton is under 20 px.

Ink is a pixel of the lines view at least 64/255 away from the ground colour in some channel.
With --orbit DEG it also renders the camera turned DEG degrees about the vertical through its
target and gives the stability figure: of the interior-line pixels (suggestive contours,
ridges, valleys: their colours in the lines view) more than 6 px inside the outline in each
frame, the share with no such pixel within 2 px in the other frame (the larger of the two);
and the same for all ink.

Needs numpy, scipy and scikit-image (pip install numpy scipy scikit-image pillow).
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image
from scipy import ndimage
from skimage.morphology import skeletonize

GROUND = np.array([0xEC, 0xE2, 0xCC])
# The lines view's colours of the interior lines (glsl/shared.h LINE_COLOR_*).
INTERIOR_COLORS = [(0x7D, 0x3C, 0x98), (0x00, 0x83, 0x8F), (0xC2, 0x18, 0x5B)]
# ... and of the others: silhouette, convex and concave crease, material boundary.
OTHER_COLORS = [(0x1F, 0x3A, 0x93), (0xC0, 0x39, 0x2B), (0xE6, 0x7E, 0x22), (0x27, 0xAE, 0x60)]


def render(gongbi, model, style, width, height, view, out, camera=None, camera_out=None):
    cmd = [gongbi, "render"] + ([model] if model else [])
    cmd += ["--style", style, "--width", str(width), "--height", str(height)]
    cmd += ["--view", view, "-o", out]
    if camera:
        cmd += ["--camera", camera]
    if camera_out:
        cmd += ["--camera-out", camera_out]
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
    return np.asarray(Image.open(out).convert("RGB")).astype(int)


def skeleton_length(mask):
    skeleton = skeletonize(mask)
    ys, xs = np.nonzero(skeleton)
    if len(xs) == 0:
        return 0.0
    points = set(zip(ys.tolist(), xs.tolist()))
    length = 0.0
    # Each skeleton pixel's steps to its neighbours, each step counted once.
    for y, x in points:
        for dy, dx, step in ((0, 1, 1.0), (1, 0, 1.0), (1, 1, math.sqrt(2)), (1, -1, math.sqrt(2))):
            if (y + dy, x + dx) in points:
                length += step
    return max(length, 1.0)


def interior_mask(lines):
    """The pixels whose ink is an interior line's: of the lines view's colours, the one whose
    blend with the ground (at any coverage) the pixel lies nearest is an interior line's."""
    colors = OTHER_COLORS + INTERIOR_COLORS
    d = lines - GROUND
    best = np.full(lines.shape[:2], 1e9)
    which = np.full(lines.shape[:2], -1)
    for k, color in enumerate(colors):
        c = np.array(color) - GROUND
        t = np.clip((d * c).sum(-1) / (c**2).sum(), 0, 1)
        off = np.abs(d - t[..., None] * c).max(-1)
        better = (t > 0.25) & (off < best)
        best = np.where(better, off, best)
        which = np.where(better, k, which)
    return (which >= len(OTHER_COLORS)) & (best < 40)


def measure(lines, depth):
    ink = np.abs(lines - GROUND).max(-1) >= 64
    model = np.abs(depth - GROUND).max(-1) > 0
    inside = ndimage.binary_erosion(model, iterations=6)
    labels, count = ndimage.label(ink & inside, structure=np.ones((3, 3)))
    strokes = sorted(
        (skeleton_length(labels[s] == i + 1) for i, s in enumerate(ndimage.find_objects(labels))),
        reverse=True,
    )
    labels, count = ndimage.label(ink, structure=np.ones((3, 3)))
    specks = [
        n
        for n in (skeleton_length(labels[s] == i + 1) for i, s in enumerate(ndimage.find_objects(labels)))
        if n < 20
    ]
    return {
        "interior_strokes_60px": sum(1 for s in strokes if s >= 60),
        "interior_stroke_lengths": [round(s) for s in strokes if s >= 20],
        "interior_ink_px": int((ink & inside).sum()),
        "ink_px": int(ink.sum()),
        "specks_under_20px": len(specks),
    }


def unstable(a, b):
    near_b = ndimage.binary_dilation(b, structure=np.ones((5, 5)))
    return float((a & ~near_b).sum()) / max(int(a.sum()), 1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("model", nargs="?")
    parser.add_argument("--style", default="gongbi")
    parser.add_argument("--width", type=int, default=1920)
    parser.add_argument("--height", type=int, default=1080)
    parser.add_argument("--orbit", type=float)
    parser.add_argument("--gongbi", default="target/release/gongbi")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = lambda name: os.path.join(tmp, name)
        size = (args.gongbi, args.model, args.style, args.width, args.height)
        lines = render(*size, "lines", path("lines.png"), camera_out=path("camera.json"))
        depth = render(*size, "depth", path("depth.png"))
        result = measure(lines, depth)
        if args.orbit:
            with open(path("camera.json")) as f:
                camera = json.load(f)
            eye, target = np.array(camera["eye"]), np.array(camera["target"])
            up = np.array(camera["up"]) / np.linalg.norm(camera["up"])
            angle = math.radians(args.orbit)
            r = eye - target
            # Rodrigues' rotation of the eye about the up axis through the target.
            r = (r * math.cos(angle) + np.cross(up, r) * math.sin(angle)
                 + up * np.dot(up, r) * (1 - math.cos(angle)))
            camera["eye"] = (target + r).tolist()
            with open(path("turned.json"), "w") as f:
                json.dump(camera, f)
            turned = render(*size, "lines", path("turned.png"), camera=path("turned.json"))
            # Away from the outline (where a suggestive contour meets the contour, under it).
            model = np.abs(depth - GROUND).max(-1) > 0
            inside = ndimage.binary_erosion(model, iterations=6)
            a, b = interior_mask(lines) & inside, interior_mask(turned) & inside
            result["orbit_deg"] = args.orbit
            result["interior_line_px"] = [int(a.sum()), int(b.sum())]
            result["unstable_share"] = round(max(unstable(a, b), unstable(b, a)), 4)
            outline_a = np.abs(lines - GROUND).max(-1) >= 64
            outline_b = np.abs(turned - GROUND).max(-1) >= 64
            result["all_ink_unstable_share"] = round(
                max(unstable(outline_a, outline_b), unstable(outline_b, outline_a)), 4
            )
    json.dump(result, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
