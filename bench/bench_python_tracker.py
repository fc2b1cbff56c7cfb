#!/usr/bin/env python3
"""The per-frame cost of tracking from Python against the C++ benchmark on the same frames.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/bench_python_tracker.py \\
        --bench build/release/bench/bench_vision --data ../shared/data [--repeat 7]

Runs bench_vision's BM_Tracker_Track/32 and /64 (the 3-level tracker through the first 200
frames of visp-mire2, the region centred at (200, 181), re-initialised untimed at the end of the
sequence), then the same through activesense.vision with timeit: each repetition initialises
(untimed, timeit's setup) and tracks frames 1..199 held in memory as uint8 arrays. Both sides
report the minimum over repetitions of the mean CPU time per frame of the process (the machine
may be shared: CPU time is what another process's load disturbs least); the difference is what
the binding adds per frame (the issue's target: at most 10 us). Last, the binding's fixed cost
alone: track() on a tracker that is not initialised, which returns at once in C++, so that the
time is the call, the image check, the GIL release and the result's conversion.
"""
import argparse
import json
import os
import subprocess
import sys
import time
import timeit

import numpy as np
from PIL import Image

import activesense
from activesense import vision

CENTRE = (200.0, 181.0)  # bench_vision's region centre on visp-mire2


def cpp_per_frame_us(bench, size, repeat):
    """bench_vision's CPU time per frame of BM_Tracker_Track/<size>, the minimum over repetitions, us."""
    output = subprocess.run([bench, "--benchmark_filter=^BM_Tracker_Track/%d$" % size,
                             "--benchmark_repetitions=%d" % repeat, "--benchmark_format=json"],
                            check=True, capture_output=True, text=True).stdout
    runs = [b for b in json.loads(output)["benchmarks"] if b.get("run_type") == "iteration"]
    if not runs or "visp-mire2" not in runs[0].get("label", ""):
        sys.exit("bench_vision did not run on visp-mire2 (label %r)" % (runs[0].get("label") if runs else None))
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[runs[0]["time_unit"]]
    return min(b["cpu_time"] for b in runs) * scale


def python_per_frame_us(frames, size, repeat):
    """The same frames through the binding: the minimum over repetitions of the mean per frame, us."""
    tracker = vision.HierarchicalTracker()
    region = (CENTRE[0] - (size - 1) / 2.0, CENTRE[1] - (size - 1) / 2.0, float(size), float(size))
    tracked = []

    def initialise():
        if not tracker.initialise(frames[0], region):
            sys.exit("the tracker did not initialise")

    def track_sequence():
        lost = 0
        for image in frames[1:]:
            lost += not tracker.track(image).tracking()
        tracked.append(lost)

    times = timeit.repeat(track_sequence, setup=initialise, number=1, repeat=repeat, timer=time.process_time)
    if any(tracked):
        print("note: %d frames lost at size %d" % (max(tracked), size))
    return min(times) / (len(frames) - 1) * 1e6


def call_overhead_us(image, repeat):
    """The time of one track() call that does no tracking, the minimum over repetitions, us."""
    tracker = vision.HierarchicalTracker()
    calls = 100000
    times = timeit.repeat(lambda: tracker.track(image), number=calls, repeat=repeat, timer=time.process_time)
    return min(times) / calls * 1e6


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bench", required=True, help="the bench_vision executable")
    parser.add_argument("--data", required=True, help="the real data folder (with visp-mire2/)")
    parser.add_argument("--repeat", type=int, default=20, help="repetitions on each side")
    args = parser.parse_args()
    folder = os.path.join(args.data, "visp-mire2")
    frames = []
    for i in range(1, 201):
        with Image.open(os.path.join(folder, "image.%04d.pgm" % i)) as image:
            frames.append(np.ascontiguousarray(image.convert("L")))
    print("activesense %s, %d frames %dx%d of visp-mire2, %d repetitions, minimum of the means" %
          (activesense.__version__, len(frames), frames[0].shape[1], frames[0].shape[0], args.repeat))
    print("%-6s %12s %12s %12s" % ("region", "C++ us", "Python us", "overhead us"))
    for size in (32, 64):
        cpp = cpp_per_frame_us(args.bench, size, args.repeat)
        python = python_per_frame_us(frames, size, args.repeat)
        print("%-6s %12.2f %12.2f %12.2f" % ("%dx%d" % (size, size), cpp, python, python - cpp))
    print("the binding's fixed cost per track() call: %.3f us" % call_overhead_us(frames[1], args.repeat))


if __name__ == "__main__":
    main()
