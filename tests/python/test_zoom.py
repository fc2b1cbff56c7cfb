"""activesense.zoom: planner decisions from Python identical to the C++ ones."""
import numpy as np
import pytest

from conftest import reference_records
from activesense import geometry, zoom, InvalidArgument


def scene():
    head = geometry.StereoHead(0.3)
    lens = geometry.ZoomLensModel.parametric(geometry.PinholeIntrinsics(500.0, 500.0, 319.5, 239.5, 640, 480), 10.0)
    return head, lens


def test_planner_decisions_are_the_cpp_decisions_bit_for_bit():
    head, lens = scene()
    planners = [zoom.ZoomPlanner(head, lens, lens),
                zoom.ZoomPlanner(head, lens, lens, zoom.ZoomPlannerParameters(max_position_step=300.0,
                                                                              min_visibility=0.5))]
    target = np.array([3.0, 0.1, -0.3])
    records = reference_records("zoom")["zoom"]
    assert len(records) == 20
    distinct = set()
    for fields in records:
        p, sigma, pending = int(fields[1]), float(fields[2]), bool(int(fields[3]))
        classifier = zoom.ClassifierWeight(pending=pending, preferred_left_position=500.0, tolerance=50.0)
        planning = zoom.ZoomPlanningInput(target, np.eye(3) * (sigma * sigma),
                                          head.fixate(target + np.array([0.05, 0.05, 0.0])).joints, 200.0, 200.0,
                                          classifier)
        d = planners[p].plan(planning)
        assert int(d.status) == int(fields[4])
        got = [d.left_position, d.right_position, d.expected_gain, d.score, d.visibility.both]
        assert got == [float(v) for v in fields[5:]], fields
        distinct.add((d.left_position, d.right_position))
    assert len(distinct) >= 5  # the cases are not all one decision


def test_the_visibility_estimator_is_the_cpp_one_bit_for_bit():
    head, lens = scene()
    records = reference_records("zoom")["visibility"]
    assert len(records) == 2
    estimator = zoom.VisibilityEstimator(4000, 7)
    assert estimator.samples() == 4000
    prediction = zoom.ObservationPrediction(np.array([600.0, 240.0, 330.0, 250.0]), np.array(
        [[900.0, 300.0, 850.0, 280.0], [300.0, 400.0, 290.0, 380.0], [850.0, 290.0, 900.0, 300.0],
         [280.0, 380.0, 300.0, 400.0]]))
    k = lens.intrinsics(0.0)
    window = zoom.SensorWindow.of(k, 8.0)
    target = np.array([3.0, 0.1, -0.3])
    cameras = head.cameras(head.fixate(target).joints, k, k)
    estimated = estimator.estimate(prediction, window, window)
    nonlinear = estimator.monte_carlo_nonlinear(target, np.eye(3) * 0.04, cameras, 0.5, 0.5, window, window)
    for v, fields in zip((estimated, nonlinear), records):
        assert int(v.method) == int(fields[0])
        assert [v.both, v.left_only, v.right_only, v.none, v.cross_coupling] == [float(x) for x in fields[1:]]
    assert estimated.method == zoom.VisibilityMethod.monte_carlo  # the coupling is above the limit
    # The criterion of eq. (5) and (16) from Python.
    gains = zoom.CaseGains(2.0, 1.0, 0.5)
    assert zoom.expected_information_gain(estimated, gains, zoom.VisibilityCases.paper) == estimated.both * 2.0
    assert zoom.zoom_score(3.0, 1000.0) == 3.0 / 1000.0
    with pytest.raises(InvalidArgument, match="samples"):
        zoom.VisibilityEstimator(0, 1)


def test_evaluate_scores_the_chosen_action_as_plan_does():
    head, lens = scene()
    planner = zoom.ZoomPlanner(head, lens, lens)
    target = np.array([3.0, 0.1, -0.3])
    planning = zoom.ZoomPlanningInput(target, np.eye(3) * 1e-4, head.fixate(target).joints)
    d = planner.plan(planning)
    assert d.ok() and d.status == zoom.ZoomStatus.ok
    e = planner.evaluate(planning, d.left_position, d.right_position)
    assert e.score == d.score and e.visibility.both == d.visibility.both


def test_bad_planner_input_raises_or_is_a_status():
    head, lens = scene()
    with pytest.raises(InvalidArgument, match="grid_size"):
        zoom.ZoomPlanner(head, lens, lens, zoom.ZoomPlannerParameters(grid_size=1))
    with pytest.raises(InvalidArgument, match="covariance_inflation"):
        zoom.ZoomPlanner(head, lens, lens, zoom.ZoomPlannerParameters(covariance_inflation=0.5))
    planner = zoom.ZoomPlanner(head, lens, lens)
    singular = zoom.ZoomPlanningInput(np.array([3.0, 0.0, 0.0]), np.zeros((3, 3)))
    assert planner.plan(singular).status == zoom.ZoomStatus.invalid_input
    behind = zoom.ZoomPlanningInput(np.array([-3.0, 0.0, 0.0]), np.eye(3) * 0.01)
    assert planner.plan(behind).status == zoom.ZoomStatus.behind_cameras
    with pytest.raises(TypeError):
        zoom.ZoomPlanningInput(np.zeros(2), np.eye(3))
