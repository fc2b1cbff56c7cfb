#!/usr/bin/env python3
"""The figures of a simulated gripping run and of the experiment, drawn with matplotlib.

    /usr/bin/python3 examples/python/plot_figures.py experiment EXPERIMENT/experiments.csv --out figure8.png
    /usr/bin/python3 examples/python/plot_figures.py study FIGURES.json EXPERIMENT/experiments.csv --out DIR
    /usr/bin/python3 examples/python/plot_figures.py run REPORT/frames.csv --out run.png
    /usr/bin/python3 examples/python/plot_figures.py top REPORT/summary.json REPORT/frames.csv --out top_view.png

`experiment` reads grip_experiment's experiments.csv (--out DIR of grip_experiment) and draws the
paper's Fig. 8: the distance estimation error and the final grip position against the true
distance, the fixed minimal zoom (arm `wide`) and zoom planning (arm `planner`) apart. `study`
reads grip_experiment's JSON (--json) and experiments.csv and writes into DIR, as PNG and PDF,
Fig. 8, the 3-D error per arm with its interval, the loss rates per arm with theirs, the
planner's error reduction against each ablation, and the grip planning error. `run` reads
grip_demo's frames.csv (its report folder) and draws the zoom levels, the position uncertainty
and error, and the estimated and true distance over time, the phases marked. `top` reads grip_demo's
summary.json (its scene) and frames.csv and draws the top view: the object with the directions
it can be gripped from, the robot's true path coloured by phase, and its odometry.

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
import os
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


EXPERIMENT_COLUMNS = ("arm", "series", "true_distance_m", "measured_distance_m", "grip_position_mm")
RUN_COLUMNS = ("t_s", "phase", "sd_mm", "error_mm", "distance_est_m", "distance_true_m", "focal_left_px",
               "focal_right_px")
TOP_COLUMNS = ("phase", "robot_x_m", "robot_y_m", "odometry_x_m", "odometry_y_m")
SCENE_KEYS = ("object_x_m", "object_y_m", "object_yaw_deg", "semi_axis_x_m", "semi_axis_y_m", "grip_from_deg",
              "object_end_x_m", "object_end_y_m", "start_x_m", "start_y_m", "start_yaw_deg")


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


def experiment_figure(rows, tuning_series=0):
    """Fig. 8 from experiments.csv rows (the paper's two arms, the series after the first
    `tuning_series`): the figure and its two axes (error, grip position)."""
    arms = (("wide", "tab:orange", "fixed zoom"), ("planner", "tab:blue", "zoom planning"))
    rows = [r for r in rows if r.get("arm") in ("wide", "planner") and _number(r.get("series")) > tuning_series]
    panels = (("distance estimation error (estimate - truth)", 0.0,
               lambda r: 1000.0 * (_number(r["measured_distance_m"]) - _number(r["true_distance_m"]))),
              ("final grip position (ideal 80 mm)", 80.0, lambda r: _number(r["grip_position_mm"])))
    figure, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for axis, (title, reference, value_of) in zip(axes, panels):
        series = []
        for planning, colour, label in arms:
            points = [(1000.0 * _number(r["true_distance_m"]), value_of(r)) for r in rows
                      if r.get("arm") == planning]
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


# What decided a frame's zoom (zoom::ZoomBound, frames.csv's zoom_bound; empty: not planned).
ZOOM_BOUNDS = ("none", "classifier", "visibility", "texture", "reach")


def run_figure(rows):
    """The run from frames.csv rows: the figure and its three axes (zoom, uncertainty, distance);
    a fourth, what decided the zoom, when the rows have zoom_bound."""
    t = np.asarray([_number(r["t_s"]) for r in rows])
    phases = [r["phase"] for r in rows]
    with_bounds = "zoom_bound" in rows[0]
    figure, axes = plt.subplots(4 if with_bounds else 3, 1, figsize=(10, 11 if with_bounds else 9), sharex=True,
                                gridspec_kw={"height_ratios": [3, 3, 3, 1.4] if with_bounds else [3, 3, 3]})
    zoom_axis, sd_axis, distance_axis = axes[:3]
    zoom_axis.plot(t, [_number(r["focal_left_px"]) for r in rows], label="left")
    zoom_axis.plot(t, [_number(r["focal_right_px"]) for r in rows], label="right")
    zoom_axis.set_ylabel("focal length (px)")
    zoom_axis.set_title("focal lengths chosen by the zoom planner")
    if with_bounds:
        bound_axis = axes[3]
        codes = [ZOOM_BOUNDS.index(r["zoom_bound"]) if r["zoom_bound"] in ZOOM_BOUNDS else np.nan for r in rows]
        bound_axis.plot(t, codes, ".", markersize=2, label="zoom bound")
        bound_axis.set_yticks(range(len(ZOOM_BOUNDS)))
        bound_axis.set_yticklabels(["eq. (5)", "w_c (16)", "visibility", "texture", "reach"], fontsize=7)
        bound_axis.set_ylim(-0.5, len(ZOOM_BOUNDS) - 0.5)
        bound_axis.set_title("what decided the zoom")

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
    axes[-1].set_xlabel("time (s)")
    distance_axis.set_title("distance to the object")

    changes = [i for i in range(len(phases)) if i == 0 or phases[i] != phases[i - 1]]
    for axis in axes:
        for i in changes:
            axis.axvline(t[i], color="grey", linewidth=0.5, alpha=0.6)
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=8, loc="upper right")
    for i in changes:
        zoom_axis.annotate(phases[i], (t[i], 1.0), xycoords=("data", "axes fraction"), rotation=90,
                           fontsize=7, va="top", ha="right")
    figure.tight_layout()
    return figure, zoom_axis, sd_axis, distance_axis


GRIP_COLOUR = "tab:green"


def top_figure(scene, rows, outcome=None):
    """The top view (the world's x and y; metres, equal axes): the object's outline on its stand,
    arrows from the directions it can be gripped from, where it is at the end, the robot's true
    path coloured by the phases it moved in (dotted after the grip), its odometry dashed, the start marked. `outcome`
    titles the figure."""
    figure, axis = plt.subplots(figsize=(8, 8))
    yaw = math.radians(scene["object_yaw_deg"])
    a = np.linspace(0.0, 2.0 * math.pi, 97)
    ex, ey = scene["semi_axis_x_m"] * np.cos(a), scene["semi_axis_y_m"] * np.sin(a)
    cx, cy = scene["object_x_m"], scene["object_y_m"]
    axis.fill(cx + math.cos(yaw) * ex - math.sin(yaw) * ey, cy + math.sin(yaw) * ex + math.cos(yaw) * ey,
              color="0.25", label="object")
    reach_x, reach_y = [cx - 0.7, cx + 0.7], [cy - 0.7, cy + 0.7]  # the arrows' tails within the axes
    for direction in scene["grip_from_deg"]:
        d = math.radians(direction)
        axis.annotate("", xy=(cx + 0.12 * math.cos(d), cy + 0.12 * math.sin(d)),
                      xytext=(cx + 0.6 * math.cos(d), cy + 0.6 * math.sin(d)),
                      arrowprops=dict(arrowstyle="->", color=GRIP_COLOUR, linewidth=2))
    axis.plot([], [], color=GRIP_COLOUR, linewidth=2, label="grippable from")
    axis.plot(reach_x, reach_y, linestyle="none")
    x = np.asarray([_number(r["robot_x_m"]) for r in rows])
    y = np.asarray([_number(r["robot_y_m"]) for r in rows])
    phases = [r["phase"] for r in rows]
    colours = [c for i, c in enumerate(plt.get_cmap("tab10").colors) if i != 2]  # green: the grip arrows
    seen = []  # the phases the robot moved in, in order: one colour and one legend entry each
    begin = 0
    for i in range(1, len(rows) + 1):
        if i < len(rows) and phases[i] == phases[begin]:
            continue
        phase = phases[begin]
        # Each stretch starts at the last point of the one before: the path has no gaps.
        start = max(begin - 1, 0)
        begin = i
        if np.nansum(np.hypot(np.diff(x[start:i]), np.diff(y[start:i]))) < 0.01:
            continue  # a phase the robot stood in
        label = None if phase in seen else phase
        if label:
            seen.append(phase)
        # After the grip (backing off with the object) dotted: it runs back over the final approach.
        axis.plot(x[start:i], y[start:i], color=colours[seen.index(phase) % len(colours)], linewidth=2, label=label,
                  linestyle=":" if phase in PHASES_AFTER_GRIP else "-")
    axis.plot([_number(r["odometry_x_m"]) for r in rows], [_number(r["odometry_y_m"]) for r in rows], "--",
              color="0.55", linewidth=1, label="odometry")
    axis.plot(scene["object_end_x_m"], scene["object_end_y_m"], "x", color="0.25", markersize=9,
              label="object at the end")
    axis.plot(scene["start_x_m"], scene["start_y_m"], "o", color="black", label="start")
    axis.set_aspect("equal", adjustable="datalim")
    axis.set_xlabel("x (m)")
    axis.set_ylabel("y (m)")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize=8, loc="best")
    axis.set_title("top view" + (": " + outcome if outcome else ""))
    figure.tight_layout()
    return figure, axis


def _value(x):
    """A JSON figure as a float: null (not measured) is NaN."""
    return math.nan if x is None else float(x)


def _interval_bars(axis, names, values, intervals, colour, label=None):
    """Points with their 95 % intervals as error bars; a value without an interval stands alone."""
    y = np.arange(len(names))
    v = np.asarray([_value(x) for x in values])
    low = np.asarray([_value(i[0]) for i in intervals])
    high = np.asarray([_value(i[1]) for i in intervals])
    spread = np.vstack([np.where(np.isfinite(low), v - low, 0.0), np.where(np.isfinite(high), high - v, 0.0)])
    spread = np.clip(np.nan_to_num(spread), 0.0, None)
    axis.errorbar(v, y, xerr=spread, fmt="o", color=colour, capsize=4, label=label)
    axis.set_yticks(y)
    axis.set_yticklabels(names)
    axis.invert_yaxis()
    axis.grid(True, axis="x", alpha=0.3)


def arms_figure(figures):
    """The 3-D error at the true surface point per arm: median (point), its 95 % interval (bar)
    and the interquartile range (grey), runs not lost."""
    arms = figures["arms"] + figures.get("ablations", [])
    names = ["%s (%d)" % (a["name"], a["error_m"]["runs"]) for a in arms]
    figure, axis = plt.subplots(figsize=(8, 0.45 * len(arms) + 1.8))
    for k, a in enumerate(arms):
        q = [1000.0 * _value(x) for x in a["error_m"]["iqr"]]
        if all(math.isfinite(x) for x in q):
            axis.plot(q, [k, k], color="lightgrey", linewidth=8, solid_capstyle="butt",
                      label="interquartile range" if k == 0 else None)
    _interval_bars(axis, names, [1000.0 * _value(a["error_m"]["median"]) for a in arms],
                   [[1000.0 * _value(x) for x in a["error_m"]["ci95"]] for a in arms], "tab:blue",
                   "median, 95 % interval")
    axis.set_xlabel("3-D error at the true surface point before classification (mm)")
    axis.set_title("error per arm (runs not lost in brackets)")
    axis.legend(fontsize=8, loc="best")
    figure.tight_layout()
    return figure, axis


def losses_figure(figures):
    """Early and late losses per arm, as shares of the arm's runs, with 95 % intervals."""
    arms = figures["arms"] + figures.get("ablations", [])
    names = ["%s (%d)" % (a["name"], a["runs"]) for a in arms]
    figure, axis = plt.subplots(figsize=(8, 0.45 * len(arms) + 1.8))
    for kind, colour, shift in (("early_loss", "tab:red", -0.15), ("late_loss", "tab:purple", 0.15)):
        rates = [a[kind]["count"] / a["runs"] if a["runs"] else math.nan for a in arms]
        y = np.arange(len(arms)) + shift
        v = np.asarray(rates)
        ci = np.asarray([[_value(x) for x in a[kind]["ci95"]] for a in arms])
        spread = np.clip(np.nan_to_num(np.vstack([v - ci[:, 0], ci[:, 1] - v])), 0.0, None)
        axis.errorbar(v, y, xerr=spread, fmt="o", color=colour, capsize=4, label=kind.replace("_", " "))
    axis.set_yticks(np.arange(len(arms)))
    axis.set_yticklabels(names)
    axis.invert_yaxis()
    axis.set_xlim(-0.02, 1.02)
    axis.set_xlabel("share of the arm's runs (repeated attempts included)")
    axis.set_title("losses per arm (runs in brackets)")
    axis.grid(True, axis="x", alpha=0.3)
    axis.legend(fontsize=8, loc="best")
    figure.tight_layout()
    return figure, axis


def ablations_figure(figures):
    """The planner's 3-D error reduction against each arm (1 - planner / arm over their pairs):
    above 0 the planner is better than the arm (for an ablation without-X: addition X helps);
    None without other arms."""
    arms = [a for a in figures["arms"] + figures.get("ablations", []) if "planner" in a]
    if not arms:
        return None, None
    figure, axis = plt.subplots(figsize=(8, 0.45 * len(arms) + 1.8))
    _interval_bars(axis, [a["name"] for a in arms], [a["planner"]["error_reduction"]["value"] for a in arms],
                   [a["planner"]["error_reduction"]["ci95"] for a in arms], "tab:green", "value, 95 % interval")
    axis.axvline(0.0, color="grey", linewidth=0.8)
    axis.set_xlabel("1 - median error of the planner / median error of the arm (paired runs)")
    axis.set_title("the planner against each arm (the paper's claim: up to 0.42 against a fixed focal length)")
    axis.legend(fontsize=8, loc="best")
    figure.tight_layout()
    return figure, axis


def planning_figure(rows, figures):
    """The grip planning error of the paper's two arms' runs: a histogram, mean and sd."""
    tuning = int(figures.get("tuning_series", 0))
    errors = [_number(r.get("planning_error_deg")) for r in rows
              if r.get("arm") in ("wide", "planner") and _number(r.get("series")) > tuning]
    errors = [e for e in errors if math.isfinite(e)]
    figure, axis = plt.subplots(figsize=(8, 4))
    if errors:
        low, high, outliers = robust_range(errors)
        inside = [min(max(e, low), high) for e in errors]
        axis.hist(inside, bins=max(5, min(40, len(errors) // 2)), color="tab:blue", alpha=0.8,
                  label="%d runs%s" % (len(errors), ", %d clipped at the edges" % len(outliers) if outliers else ""))
    stats = figures.get("planning_error_deg", {})
    axis.axvline(0.0, color="grey", linewidth=0.8)
    axis.set_xlabel("grip planning error: classified pose + planned action - nearest grip pose (deg)")
    axis.set_ylabel("runs")
    axis.set_title("grip planning error: mean %.2f, sd %.2f deg (the paper: -1.52, 1.36)" %
                   (_value(stats.get("mean")), _value(stats.get("sd"))))
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize=8, loc="best")
    figure.tight_layout()
    return figure, axis


def study_figures(figures, rows, out):
    """Writes the study's figures into the folder `out` as PNG and PDF; returns their paths."""
    os.makedirs(out, exist_ok=True)
    drawn = [("figure8", experiment_figure(rows, int(figures.get("tuning_series", 0)))[0]),
             ("arms", arms_figure(figures)[0]), ("losses", losses_figure(figures)[0]),
             ("planner_against_arms", ablations_figure(figures)[0]), ("planning", planning_figure(rows, figures)[0])]
    paths = []
    for name, figure in drawn:
        if figure is None:
            continue
        for extension in ("png", "pdf"):
            path = os.path.join(out, "%s.%s" % (name, extension))
            figure.savefig(path, dpi=110)
            paths.append(path)
        plt.close(figure)
    return paths


def main(argv=None):
    import json
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("kind", choices=("experiment", "study", "run", "top"),
                        help="experiments.csv, grip_experiment's JSON and experiments.csv, frames.csv, or grip_demo's "
                        "summary.json and frames.csv")
    parser.add_argument("files", nargs="+", help="grip_experiment's experiments.csv, its JSON and experiments.csv, "
                        "grip_demo's frames.csv, or its summary.json and frames.csv")
    parser.add_argument("--out", required=True, help="the picture to write (.png or .pdf: both are written; .svg); "
                        "for study a folder")
    args = parser.parse_args(argv)
    wanted = 2 if args.kind in ("study", "top") else 1
    if len(args.files) != wanted:
        parser.error("%s takes %d file%s" % (args.kind, wanted, "s" if wanted > 1 else ""))
    csv_file = args.files[-1]
    experiment = args.kind in ("experiment", "study")
    columns = {"experiment": EXPERIMENT_COLUMNS, "study": EXPERIMENT_COLUMNS, "run": RUN_COLUMNS, "top": TOP_COLUMNS}
    try:
        rows = read_rows(csv_file, columns[args.kind])
        figures = None
        if args.kind in ("study", "top"):
            with open(args.files[0]) as f:
                figures = json.load(f)
    except OSError as error:
        print("plot_figures.py: %s" % error, file=sys.stderr)
        return 1
    except KeyError as missing:
        print("plot_figures.py: %s lacks the column %s: not a %s file" %
              (csv_file, missing, "experiments.csv" if experiment else "frames.csv"), file=sys.stderr)
        return 1
    except ValueError as error:
        print("plot_figures.py: %s is not JSON: %s" % (args.files[0], error), file=sys.stderr)
        return 1
    if not rows:
        print("plot_figures.py: %s has no rows" % csv_file, file=sys.stderr)
        return 1
    if args.kind == "study":
        if "arms" not in figures:
            print("plot_figures.py: %s has no arms: not grip_experiment's JSON" % args.files[0], file=sys.stderr)
            return 1
        for path in study_figures(figures, rows, args.out):
            print("%s written" % path)
        return 0
    if args.kind == "top":
        scene = figures.get("scene") if isinstance(figures, dict) else None
        missing = [key for key in SCENE_KEYS if not isinstance(scene, dict) or key not in scene]
        if missing:
            print("plot_figures.py: %s has no scene %s: not grip_demo's summary.json" % (args.files[0], missing[0]),
                  file=sys.stderr)
            return 1
        outcome = "gripped" if figures.get("success") else "failed: %s" % figures.get("failure")
        figure = top_figure(scene, rows, outcome)[0]
    else:
        figure = (experiment_figure if experiment else run_figure)(rows)[0]
    for path in both_formats(args.out):
        figure.savefig(path, dpi=110)
        print("%s written" % path)
    return 0


def both_formats(out):
    """A .png or .pdf picture in both formats (the same name); another (.svg) as it is."""
    stem, extension = os.path.splitext(out)
    return [stem + ".png", stem + ".pdf"] if extension.lower() in (".png", ".pdf") else [out]


if __name__ == "__main__":
    sys.exit(main())
