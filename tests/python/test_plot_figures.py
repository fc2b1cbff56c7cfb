"""examples/python/plot_figures.py: the figures' axes hold the bulk of the data whatever one value
does, the run's uncertainty axis ends at the grip, and bad files give a message and status 1."""
import csv
import importlib.util
import json
import math
import os


SOURCE_DIR = os.environ.get("ACTIVESENSE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
spec = importlib.util.spec_from_file_location(
    "plot_figures", os.path.join(SOURCE_DIR, "examples", "python", "plot_figures.py"))
plot_figures = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plot_figures)

EXPERIMENT_COLUMNS = ("series,run,attempt,object,classified_class,arm,start_x_m,start_y_m,start_yaw_deg,"
                      "object_yaw_deg,success,early_loss,late_loss,lost_in,true_distance_m,measured_distance_m,pose_error_deg,"
                      "planning_error_deg,grip_angle_error_deg,grip_position_mm,knocked_over,frames,failure").split(",")
FRAME_COLUMNS = ("t_s,phase,target,est_x_m,est_y_m,est_z_m,true_x_m,true_y_m,true_z_m,error_mm,sd_mm,distance_est_m,"
                 "distance_true_m,focal_left_px,focal_right_px,robot_x_m,robot_y_m,robot_yaw_deg,zoom_bound,odometry_x_m,"
                 "odometry_y_m").split(",")


def write_csv(path, columns, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({c: row.get(c, "") for c in columns})


def test_robust_range_keeps_the_bulk_and_names_the_outliers():
    values = [80.0 + (i % 7) for i in range(100)] + [2971.0, float("nan"), float("inf")]
    low, high, outliers = plot_figures.robust_range(values)
    assert low == 80.0 and 86.0 <= high < 200.0
    assert outliers == [2971.0]
    assert plot_figures.robust_range([float("nan")]) == (None, None, [])
    # Without outliers the range is the data's own.
    assert plot_figures.robust_range([1.0, 2.0, 3.0])[:2] == (1.0, 3.0)


def test_fig8_axis_is_not_flattened_by_one_run(tmp_path):
    rows = []
    for i in range(40):
        distance = 2.0 + 0.03 * i
        rows.append({"arm": ("wide", "planner")[i % 2], "series": 1 + i % 4, "true_distance_m": distance,
                     "measured_distance_m": distance + 0.05 + 0.05 * (distance - 2.0),
                     "grip_position_mm": 80.0 + (i % 5)})
    rows[7]["grip_position_mm"] = 2971.0
    rows[8]["measured_distance_m"] = ""  # a run without a distance measurement
    path = tmp_path / "experiments.csv"
    write_csv(path, EXPERIMENT_COLUMNS, rows)
    figure, error_axis, grip_axis = plot_figures.experiment_figure(plot_figures.read_rows(path))
    low, high = grip_axis.get_ylim()
    assert high < 200.0, "the 2971 mm run sets the axis"
    assert low < 80.0 < high
    labels = [text.get_text() for text in grip_axis.get_legend().get_texts()]
    assert any("2971" in label for label in labels), labels
    low, high = error_axis.get_ylim()
    assert low < 0.0 + 1e-9 and 50.0 < high < 200.0


def test_run_uncertainty_axis_ends_at_the_grip(tmp_path):
    rows = []
    phases = ["approach"] * 30 + ["final_approach"] * 10 + ["grip"] * 5 + ["lift"] * 20 + ["done"]
    for i, phase in enumerate(phases):
        after = phase in ("lift", "done")
        rows.append({"t_s": 0.04 * i, "phase": phase, "target": "tracking", "error_mm": 5.0,
                     "sd_mm": 1e4 * i if after else 10.0 - 0.1 * i, "distance_est_m": 2.0 - 0.02 * i,
                     "distance_true_m": 2.0 - 0.02 * i, "focal_left_px": 800.0, "focal_right_px": 810.0})
    path = tmp_path / "frames.csv"
    write_csv(path, FRAME_COLUMNS, rows)
    _, zoom_axis, sd_axis, _ = plot_figures.run_figure(plot_figures.read_rows(path))
    assert sd_axis.get_ylim()[1] < 20.0, "the post-grip divergence sets the axis"
    assert [line.get_label() for line in zoom_axis.get_lines()][:2] == ["left", "right"]


def test_files_it_cannot_use_give_a_message_and_status_1(tmp_path, capsys):
    empty = tmp_path / "empty.csv"
    write_csv(empty, FRAME_COLUMNS, [])
    assert plot_figures.main(["run", str(empty), "--out", str(tmp_path / "x.png")]) == 1
    wrong = tmp_path / "wrong.csv"
    write_csv(wrong, ["a", "b"], [{"a": 1, "b": 2}])
    assert plot_figures.main(["experiment", str(wrong), "--out", str(tmp_path / "x.png")]) == 1
    assert "lacks the column" in capsys.readouterr().err
    assert plot_figures.main(["run", str(tmp_path / "missing.csv"), "--out", str(tmp_path / "x.png")]) == 1


def test_it_writes_the_picture(tmp_path):
    rows = [{"arm": "planner", "series": 1, "true_distance_m": 2.0 + 0.1 * i, "measured_distance_m": 2.1 + 0.1 * i,
             "grip_position_mm": 81.0} for i in range(5)]
    path = tmp_path / "experiments.csv"
    write_csv(path, EXPERIMENT_COLUMNS, rows)
    out = tmp_path / "figure8.png"
    assert plot_figures.main(["experiment", str(path), "--out", str(out)]) == 0
    assert out.stat().st_size > 10000
    assert (tmp_path / "figure8.pdf").read_bytes().startswith(b"%PDF")  # both formats
    assert plot_figures.both_formats("a/run.svg") == ["a/run.svg"]
    figure, error_axis, _ = plot_figures.experiment_figure(plot_figures.read_rows(path))
    assert "5 runs" in figure._suptitle.get_text()
    assert len(error_axis.collections) == 1  # the planner's points drawn


def test_top_view_draws_the_path_by_phase_and_the_grip_directions(tmp_path, capsys):
    # The robot drives 2 m towards the object at the origin, circles a quarter turn, and drives in.
    rows = [{"phase": "approach", "robot_x_m": -2.5 + 0.1 * i, "robot_y_m": 0.0} for i in range(20)]
    rows += [{"phase": "circle", "robot_x_m": -0.5 * math.cos(a), "robot_y_m": -0.5 * math.sin(a)}
             for a in [k * math.pi / 40 for k in range(21)]]
    rows += [{"phase": "final_approach", "robot_x_m": 0.0, "robot_y_m": -0.5 + 0.02 * i} for i in range(10)]
    rows += [{"phase": "grip", "robot_x_m": 0.0, "robot_y_m": -0.32} for i in range(5)]  # standing: not drawn
    for row in rows:
        row["odometry_x_m"], row["odometry_y_m"] = row["robot_x_m"] + 0.01, row["robot_y_m"]
    frames = tmp_path / "frames.csv"
    write_csv(frames, FRAME_COLUMNS, rows)
    scene = {"object_x_m": 0.0, "object_y_m": 0.0, "object_yaw_deg": 30.0, "semi_axis_x_m": 0.03, "semi_axis_y_m": 0.045,
             "grip_from_deg": [-90.0, 90.0], "object_end_x_m": -0.4, "object_end_y_m": 0.0, "start_x_m": -2.5,
             "start_y_m": 0.0, "start_yaw_deg": 0.0}
    summary = tmp_path / "summary.json"
    summary.write_text(json.dumps({"success": True, "failure": None, "scene": scene}))
    figure, axis = plot_figures.top_figure(scene, plot_figures.read_rows(frames), "gripped")
    labels = axis.get_legend_handles_labels()[1]
    assert [label for label in labels if label in ("approach", "circle", "final_approach")] == [
        "approach", "circle", "final_approach"]
    assert "grip" not in labels
    assert "grippable from" in labels and "odometry" in labels and "object at the end" in labels
    assert len(axis.texts) == 2  # one arrow per grip direction
    low, high = axis.get_ylim()
    assert low <= -0.6 and high >= 0.6  # the arrows' tails inside the axes
    out = tmp_path / "top_view.png"
    assert plot_figures.main(["top", str(summary), str(frames), "--out", str(out)]) == 0
    assert out.stat().st_size > 10000 and (tmp_path / "top_view.pdf").exists()
    # A summary without the scene (an older grip_demo's) is named, status 1.
    old = tmp_path / "old_summary.json"
    old.write_text(json.dumps({"success": True}))
    assert plot_figures.main(["top", str(old), str(frames), "--out", str(out)]) == 1
    assert "no scene" in capsys.readouterr().err


def study_json(arms, ablations):
    def arm(name, runs, median):
        return {"name": name, "runs": runs, "early_loss": {"count": 1, "ci95": [0.0, 0.4]},
                "late_loss": {"count": 0, "ci95": [0.0, None]},
                "error_m": {"runs": runs - 1, "median": median, "iqr": [median * 0.8, median * 1.3],
                            "ci95": [median * 0.7, median * 1.4]},
                "planner": {"error_reduction": {"value": 0.2, "ci95": [-0.1, 0.5], "verdict": "not decidable"},
                            "early_loss_reduction": {"value": 0.0, "ci95": [None, None], "verdict": "not decidable"}}}
    return {"tuning_series": 1, "planning_error_deg": {"mean": 1.0, "sd": None},
            "arms": [arm(name, 6, 0.1 + 0.01 * k) for k, name in enumerate(arms)],
            "ablations": [arm(name, 6, 0.12) for name in ablations]}


def test_study_figures_are_written_as_png_and_pdf_with_every_arm(tmp_path):
    rows = []
    for i in range(24):
        rows.append({"arm": ("wide", "planner", "fixed1500")[i % 3], "series": 1 + i % 4, "true_distance_m": 2.0 + 0.05 * i,
                     "measured_distance_m": 2.1 + 0.05 * i, "grip_position_mm": 80.0, "planning_error_deg": i - 12.0})
    path = tmp_path / "experiments.csv"
    write_csv(path, EXPERIMENT_COLUMNS, rows)
    figures = study_json(["wide", "fixed1500", "planner"], ["without-locate"])
    paths = plot_figures.study_figures(figures, plot_figures.read_rows(path), str(tmp_path / "figures"))
    names = sorted(os.path.basename(p) for p in paths)
    for name in ("figure8", "arms", "losses", "planner_against_arms", "planning"):
        assert name + ".png" in names and name + ".pdf" in names, names
    _, axis = plot_figures.arms_figure(figures)
    labels = [t.get_text() for t in axis.get_yticklabels()]
    assert labels == ["wide (5)", "fixed1500 (5)", "planner (5)", "without-locate (5)"], labels
    # The tuning series (series 1) are left out of Fig. 8: 18 of the 24 rows are test series' and
    # two thirds of those are the wide and planner arms'.
    figure, error_axis, _ = plot_figures.experiment_figure(plot_figures.read_rows(path), 1)
    assert "12 runs" in figure._suptitle.get_text()
