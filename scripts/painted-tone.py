#!/usr/bin/env python3
"""How much a frame's tone follows its light, and how light its model is against the silk.

Renders MODEL (default: the built-in scene) three times at 1920 x 1080 with `gongbi render`:
lit by the default key light from the upper left, lit by its mirror image (view-space x -> -x),
and once on a transparent ground for the model's mask. Inside the model, 8 px or more in from
its outline, it prints the mean and 90th percentile of the luminance change between the two
lights (sRGB bytes, Rec. 709 weights), the model's mean luminance there and the silk's mean
luminance outside it.

    python3 scripts/painted-tone.py ../shared/models/bunny/stanford-bunny.obj
    python3 scripts/painted-tone.py --style paper

Options: --style S (a preset or a style file; default gongbi), --gongbi PATH (the binary;
default target/release/gongbi). Needs Pillow and NumPy. A style file given with --style must
not have its own [lights]: the two rigs are added to it.
"""
import argparse
import os
import subprocess
import tempfile

import numpy as np
from PIL import Image

# The default key light of a model without lights (src/scene/mod.rs), view space.
KEY = (-0.45, 0.75, 0.5)


def luminance(path):
    img = np.asarray(Image.open(path).convert("RGBA")).astype(float)
    return 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2], img[..., 3]


def erode(mask, r):
    out = mask.copy()
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            if dx * dx + dy * dy <= r * r:
                out &= np.roll(np.roll(mask, dy, 0), dx, 1)
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("model", nargs="?")
    p.add_argument("--style", default="gongbi")
    p.add_argument("--gongbi", default="target/release/gongbi")
    a = p.parse_args()
    tmp = tempfile.mkdtemp()
    base = ""
    if a.style.endswith(".toml"):
        base = open(a.style).read()
        preset_line = ""
    else:
        preset_line = f'preset = "{a.style}"\n'
    frames = {}
    for name, x in (("key", KEY[0]), ("mirrored", -KEY[0])):
        style = os.path.join(tmp, f"{name}.toml")
        with open(style, "w") as f:
            f.write(preset_line + base)
            f.write(f"\n[lights]\nspace = \"view\"\n[[lights.directional]]\n"
                    f"direction = [{x}, {KEY[1]}, {KEY[2]}]\n")
        out = os.path.join(tmp, f"{name}.png")
        cmd = [a.gongbi, "render", "-o", out, "--style", style] + ([a.model] if a.model else [])
        subprocess.run(cmd, check=True, capture_output=True)
        frames[name] = out
    mask_png = os.path.join(tmp, "mask.png")
    cmd = [a.gongbi, "render", "-o", mask_png, "--style", os.path.join(tmp, "key.toml"),
           "--background", "transparent"] + ([a.model] if a.model else [])
    subprocess.run(cmd, check=True, capture_output=True)
    key, _ = luminance(frames["key"])
    mirrored, _ = luminance(frames["mirrored"])
    _, alpha = luminance(mask_png)
    model = alpha > 254
    inside = erode(model, 8)
    outside = erode(alpha < 1, 12)
    change = np.abs(key - mirrored)[inside]
    print(f"mirrored light: mean {change.mean():.2f}/255, p90 {np.percentile(change, 90):.1f}/255"
          f" over {inside.sum()} px")
    print(f"model mean luminance {key[inside].mean():.1f}, silk {key[outside].mean():.1f}")


if __name__ == "__main__":
    main()
