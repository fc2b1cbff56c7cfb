#!/usr/bin/env python3
"""The figures of a simulated gripping run and of the experiment, drawn with matplotlib.

    /usr/bin/python3 examples/python/plot_figures.py experiment EXPERIMENT/experiments.csv --out figure8.png
    /usr/bin/python3 examples/python/plot_figures.py run REPORT/frames.csv --out run.png

`experiment` reads grip_experiment's experiments.csv (--out DIR of grip_experiment) and draws the
paper's Fig. 8: the distance estimation error and the final grip position against the true
distance, fixed zoom and zoom planning apart. `run` reads grip_demo's frames.csv (its report
folder) and draws the zoom levels, the position uncertainty and error, and the estimated and
true distance over time, the phases marked.

Readable at a glance where the C++ charts (cv::line and putText) were not: ticks and labels by
matplotlib, and no single value decides an axis: values outside the range that holds the bulk
of the data (the quartiles widened by 3 interquartile ranges) are drawn at the axis' edge as
triangles and listed in the legend with their value (one run's 2971 mm grip position flattened
the old Fig. 8). The run's uncertainty axis covers the run up to the grip; after the grip the
filter is no longer fed and its sd grows without bound.
Needs Debian's python3-matplotlib and python3-numpy; not the activesense bindings.
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

# Phases after which the estimate is no longer fed by the cameras (the gripper holds the object).
PHASES_AFTER_GRIP = ("lift", "back_off", "place", "done", "failed")


def robust_range(values, spread=3.0):
    """(low, high, outliers): the quartiles widened by `spread` interquartile ranges (at least by
    a tenth of the median's size), clipped to the finite values' range; `outliers` are the values
    outside it. NaN and infinite values are left out. (None, None, []) for no finite value."""
    finite = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if finite.size == 0:
        return None, None, []
    q1, q3 = np.percentile(finite, [25, 75])
    margin = max(spread * (q3 - q1), 0.1 * abs(float(np.median(finite))), 1e-9)
    low = max(float(finite.min()), q1 - margin)
    high = min(float(finite.max()), q3 + margin)
    outliers = [float(v) for v in finite if v < low or v > high]
    return low, high, outliers


def _number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


EXPERIMENT_COLUMNS = ("zoom_planning", "true_distance_m", "measured_distance_m", "grip_position_mm")
RUN_COLUMNS = ("t_s", "phase", "sd_mm", "error_mm", "distance_est_m", "distance_true_m", "focal_left_px",
               "focal_right_px")


def read_rows(path, columns=()):
    """The rows of a CSV file as dicts; KeyError naming the first of `columns` it lacks."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        for column in columns:
            if column not in (reader.fieldnames or ()):
                raise KeyError(column)
    return rows


def _clipped_scatter(axis, x, y, low, high, colour, label):
    """Scatter with points beyond [low, high] drawn as triangles at the edge."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    inside = (y >= low) & (y <= high)
    axis.scatter(x[inside], y[inside], s=18, color=colour, label=label)
    for side, marker, edge in ((y > high, "^", high), (y < low, "v", low)):
        if side.any():
            values = ", ".join("%.0f" % v for v in y[side])
            axis.scatter(x[side], np.full(side.sum(), edge), s=40, color=colour, marker=marker,
                         label="%s off the axis: %s" % (label, values))


def experiment_figure(rows):
    """Fig. 8 from experiments.csv rows: the figure and its two axes (error, grip position)."""
    arms = (("0", "tab:orange", "fixed zoom"), ("1", "tab:blue", "zoom planning"))
    panels = (("distance estimation error (estimate - truth)", 0.0,
               lambda r: 1000.0 * (_number(r["measured_distance_m"]) - _number(r["true_distance_m"]))),
              ("final grip position (ideal 80 mm)", 80.0, lambda r: _number(r["grip_position_mm"])))
    figure, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for axis, (title, reference, value_of) in zip(axes, panels):
        series = []
        for planning, colour, label in arms:
            points = [(1000.0 * _number(r["true_distance_m"]), value_of(r)) for r in rows
                      if r.get("zoom_planning") == planning]
            points = [(d, v) for d, v in points if math.isfinite(d) and math.isfinite(v)]
            series.append((points, colour, label))
        low, high, _ = robust_range([v for points, _, _ in series for _, v in points] + [reference])
        pad = 0.05 * (high - low) if high > low else 1.0
        low, high = low - pad, high + pad
        for points, colour, label in series:
            if points:
                _clipped_scatter(axis, [d for d, _ in points], [v for _, v in points], low, high, colour, label)
        axis.axhline(reference, color="grey", linewidth=0.8)
        axis.set_ylim(low, high)
        axis.set_title(title)
        axis.set_ylabel("mm")
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=8, loc="best")
    axes[1].set_xlabel("true distance (mm)")
    figure.suptitle("Fig. 8 (simulated): %d runs" % len(rows))
    figure.tight_layout()
    return figure, axes[0], axes[1]


def run_figure(rows):
    """The run from frames.csv rows: the figure and its three axes (zoom, uncertainty, distance)."""
    t = np.asarray([_number(r["t_s"]) for r in rows])
    phases = [r["phase"] for r in rows]
    figure, (zoom_axis, sd_axis, distance_axis) = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    zoom_axis.plot(t, [_number(r["focal_left_px"]) for r in rows], label="left")
    zoom_axis.plot(t, [_number(r["focal_right_px"]) for r in rows], label="right")
    zoom_axis.set_ylabel("focal length (px)")
    zoom_axis.set_title("focal lengths chosen by the zoom planner")

    sd = np.asarray([_number(r["sd_mm"]) for r in rows])
    error = np.asarray([_number(r["error_mm"]) for r in rows])
    sd_axis.plot(t, sd, label="sd (filter)")
    sd_axis.plot(t, error, label="error (truth)")
    before_grip = np.asarray([p not in PHASES_AFTER_GRIP for p in phases])
    low, high, _ = robust_range(list(sd[before_grip]) + list(error[before_grip]))
    if low is not None:
        sd_axis.set_ylim(0.0, 1.1 * high)
    sd_axis.set_ylabel("mm")
    sd_axis.set_title("3-D position: filter sd and true error (axis: the run up to the grip)")

    distance_axis.plot(t, [_number(r["distance_est_m"]) for r in rows], label="estimated")
    distance_axis.plot(t, [_number(r["distance_true_m"]) for r in rows], label="true")
    distance_axis.set_ylabel("m")
    distance_axis.set_xlabel("time (s)")
    distance_axis.set_title("distance to the object")

    changes = [i for i in range(len(phases)) if i == 0 or phases[i] != phases[i - 1]]
    for axis in (zoom_axis, sd_axis, distance_axis):
        for i in changes:
            axis.axvline(t[i], color="grey", linewidth=0.5, alpha=0.6)
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=8, loc="upper right")
    for i in changes:
        zoom_axis.annotate(phases[i], (t[i], 1.0), xycoords=("data", "axes fraction"), rotation=90,
                           fontsize=7, va="top", ha="right")
    figure.tight_layout()
    return figure, zoom_axis, sd_axis, distance_axis


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("kind", choices=("experiment", "run"), help="experiments.csv or frames.csv")
    parser.add_argument("csv", help="grip_experiment's experiments.csv or grip_demo's frames.csv")
    parser.add_argument("--out", required=True, help="the picture to write (.png, .pdf, .svg)")
    args = parser.parse_args(argv)
    experiment = args.kind == "experiment"
    try:
        rows = read_rows(args.csv, EXPERIMENT_COLUMNS if experiment else RUN_COLUMNS)
    except OSError as error:
        print("plot_figures.py: %s" % error, file=sys.stderr)
        return 1
    except KeyError as missing:
        print("plot_figures.py: %s lacks the column %s: not a %s file" %
              (args.csv, missing, "experiments.csv" if experiment else "frames.csv"), file=sys.stderr)
        return 1
    if not rows:
        print("plot_figures.py: %s has no rows" % args.csv, file=sys.stderr)
        return 1
    figure = (experiment_figure if experiment else run_figure)(rows)[0]
    figure.savefig(args.out, dpi=110)
    print("%s written" % args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
