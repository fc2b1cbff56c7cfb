#!/usr/bin/env python3
"""Tracks a region through a folder of images with activesense.vision and plots the track.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/track_folder.py \\
        ../shared/data/visp-mire2 --init 184,165,32,32 --plot track.png

The frames are the folder's image files (.pgm, .png, .jpg, ...) in name order, read as grey
(Pillow); the region x,y,w,h is in the first frame's pixels. Prints one CSV row per frame in
examples/track_sequence's columns (frame,x,y,scale,status,zncc,iterations,time_us) and plots the
region's centre on the first frame and x, y, scale and ZNCC over the frames (matplotlib; shown
in a window, or written to --plot).
"""
import argparse
import os
import sys
import time

import numpy as np
from PIL import Image

from activesense import vision

IMAGE_SUFFIXES = (".pgm", ".ppm", ".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")


def frames_of(folder):
    names = sorted(n for n in os.listdir(folder) if n.lower().endswith(IMAGE_SUFFIXES))
    for name in names:
        with Image.open(os.path.join(folder, name)) as image:
            yield np.asarray(image.convert("L"))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folder", help="a folder of image files")
    parser.add_argument("--init", required=True, help="the region in the first frame: x,y,w,h (pixels)")
    parser.add_argument("--levels", type=int, default=3, help="pyramid levels k")
    parser.add_argument("--plot", help="write the plot to this file instead of showing it")
    args = parser.parse_args()
    try:
        region = tuple(float(v) for v in args.init.split(","))
        assert len(region) == 4
    except (ValueError, AssertionError):
        sys.exit("track_folder: --init must be x,y,w,h, got %r" % args.init)

    tracker = vision.HierarchicalTracker(vision.TrackerParameters(levels=args.levels))
    frames = frames_of(args.folder)
    first = next(frames, None)
    if first is None or not tracker.initialise(first, region):
        sys.exit("track_folder: cannot initialise on the region %s of the first frame" % args.init)
    print("frame,x,y,scale,status,zncc,iterations,time_us")
    x, y = tracker.position()
    print("0,%g,%g,1,initialised,1,0,0" % (x, y))
    rows = [(0, x, y, 1.0, True, 1.0)]
    for index, frame in enumerate(frames, start=1):
        start = time.perf_counter()
        r = tracker.track(frame)
        us = (time.perf_counter() - start) * 1e6
        print("%d,%g,%g,%g,%s,%g,%d,%g" % (index, r.position[0], r.position[1], r.scale, vision.to_string(r.status),
                                          r.zncc, sum(r.iterations), us))
        rows.append((index, r.position[0], r.position[1], r.scale, r.tracking(), r.zncc))
    lost = sum(not row[4] for row in rows)
    print("track_folder: %d frames tracked, %d with a loss status" % (len(rows) - 1, lost), file=sys.stderr)

    import matplotlib
    if args.plot:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    track = np.array([row[:4] + (row[5],) for row in rows])
    ok = np.array([row[4] for row in rows])
    figure, (image_axes, curve_axes) = plt.subplots(1, 2, figsize=(12, 4.5))
    image_axes.imshow(first, cmap="gray")
    image_axes.plot(track[:, 1], track[:, 2], "-", color="lime", linewidth=1, label="tracked centre")
    image_axes.plot(track[~ok, 1], track[~ok, 2], "x", color="red", label="loss status")
    image_axes.set_title("%s: the region's centre on the first frame" % os.path.basename(os.path.normpath(args.folder)))
    image_axes.legend(loc="lower right")
    curve_axes.plot(track[:, 0], track[:, 1] - track[0, 1], label="x - x0 (px)")
    curve_axes.plot(track[:, 0], track[:, 2] - track[0, 2], label="y - y0 (px)")
    curve_axes.set_xlabel("frame")
    curve_axes.set_ylabel("pixels")
    scale_axes = curve_axes.twinx()
    scale_axes.plot(track[:, 0], track[:, 3], ":", color="black", label="scale")
    scale_axes.plot(track[:, 0], track[:, 4], "--", color="grey", label="ZNCC")
    scale_axes.set_ylabel("scale, ZNCC")
    curve_axes.legend(loc="upper left")
    scale_axes.legend(loc="upper right")
    figure.tight_layout()
    if args.plot:
        figure.savefig(args.plot, dpi=100)
        print("track_folder: plot written to %s" % args.plot, file=sys.stderr)
    else:
        plt.show()


if __name__ == "__main__":
    main()
