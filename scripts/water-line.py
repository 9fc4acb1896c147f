#!/usr/bin/env python3
"""The water line's width in a rendered frame, in px: along every third row from Y0 to Y1 that
crosses the model's left outline, from the outline's darkest ink pixel inwards, each pixel's
likeness to the silk (0: the pigment 8 to 14 px further in, 1: the silk left of the model)
summed over the next 7 px. Prints the median and the 10th to 90th percentiles.

    gongbi render -o vase.png && python3 scripts/water-line.py vase.png 620 800
    gongbi render ../shared/models/bunny/stanford-bunny.obj -o bunny.png
    python3 scripts/water-line.py bunny.png 500 800

Needs Pillow and NumPy. The measure counts the ink's anti-aliased inner edge in part, and the
wash makes the pigment next to the band darker than where it is sampled, so it is a figure
to compare styles by, within about a quarter of a pixel.
"""
import sys

import numpy as np
from PIL import Image


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    img = np.asarray(Image.open(sys.argv[1]).convert("RGB")).astype(float)
    lum = 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]
    y0, y1 = int(sys.argv[2]), int(sys.argv[3])
    widths = []
    for y in range(y0, y1, 3):
        row = lum[y]
        silk = np.median(row[:200])
        dark = np.where(row < silk - 60)[0]
        if len(dark) == 0:
            continue
        x = dark[0] + int(np.argmin(row[dark[0]:dark[0] + 4]))
        pigment = np.median(row[x + 8:x + 14])
        if silk - pigment < 15:
            continue
        like = [(row[x + k] - pigment) / (silk - pigment) for k in range(1, 8)]
        widths.append(sum(min(max(t, 0.0), 1.0) for t in like))
    if not widths:
        sys.exit("no row crosses a model's outline there")
    w = np.array(widths)
    print(
        "%s: %d rows, water line %.2f px (median), %.2f to %.2f (10th to 90th percentile)"
        % (sys.argv[1], len(w), np.median(w), np.percentile(w, 10), np.percentile(w, 90))
    )


if __name__ == "__main__":
    main()
