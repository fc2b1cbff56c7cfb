"""activesense.sim and activesense.task: the simulated robot's frames as numpy arrays, its devices'
commands, and the gripping task run from Python with a per-frame callback."""
import math

import numpy as np
import pytest

from activesense import classify, geometry, grip, hw, sim, task, InvalidArgument


def grab_ok(robot):
    status, frame = robot.grab()
    assert status == hw.DeviceStatus.ok
    return frame


def test_frames_are_numpy_arrays_that_stay_as_they_were():
    robot = sim.SimRobot(sim.WorldParameters(seed=4))
    first = grab_ok(robot)
    left = first.left
    assert left.dtype == np.uint8 and left.ndim == 2 and left.shape == first.right.shape
    kept = left.copy()
    second = grab_ok(robot)
    assert second.stamp_ns > first.stamp_ns and second.sequence == first.sequence + 1
    assert np.array_equal(left, kept)  # the next frame is rendered into a new buffer
    # The same seed renders the same frames; another seed's noise differs.
    again = grab_ok(sim.SimRobot(sim.WorldParameters(seed=4)))
    other = grab_ok(sim.SimRobot(sim.WorldParameters(seed=5)))
    assert np.array_equal(again.left, first.left)
    assert not np.array_equal(other.left, first.left)
    cameras = first.cameras(robot.head())
    assert isinstance(cameras, geometry.StereoCameras)


def test_device_commands_move_the_simulated_robot():
    robot = sim.SimRobot(sim.WorldParameters(seed=1, robot_start=hw.Pose2(-2.0, 0.0, 0.0)))
    lens = robot.lens_calibration(geometry.Side.left)
    assert robot.command_lens(geometry.Side.left, lens.max_position()) == hw.DeviceStatus.ok
    assert robot.command_base(hw.BaseVelocity(vx_m_s=0.2)) == hw.DeviceStatus.ok
    start = robot.truth().robot.x_m
    for _ in range(50):
        frame = grab_ok(robot)
    assert frame.left_lens.position > lens.min_position()
    assert robot.truth().focal_px[0] > lens.min_focal_px()
    assert robot.truth().robot.x_m > start
    assert robot.stop_base() == hw.DeviceStatus.ok
    assert robot.command_head(geometry.HeadJointState(tilt_rad=10.0)) == hw.DeviceStatus.invalid_argument
    with pytest.raises(InvalidArgument, match="timeout_s"):
        robot.grab(-1.0)


def test_the_stand_stops_the_base_and_a_fast_contact_knocks_the_object_over():
    # From 1 m to the stand's right the base drives sideways into it at 20 cm/s (the gripper,
    # ahead of the base, passes the object by): the object falls and the stand stops the base.
    robot = sim.SimRobot(sim.WorldParameters(robot_start=hw.Pose2(0.0, -1.0, 0.0)))
    assert robot.command_base(hw.BaseVelocity(vy_m_s=0.2)) == hw.DeviceStatus.ok
    for _ in range(150):  # 6 s: the stand is reached after about 3.8 s
        grab_ok(robot)
    truth = robot.truth()
    assert truth.knocked_over and truth.blocked_steps > 0
    assert -0.3 < truth.robot.y_m < -0.28  # the base's side (22 cm from its centre) at the stand's edge, 6 cm from its axis
    # Without bodies it drives through.
    world = sim.WorldParameters(robot_start=hw.Pose2(0.0, -1.0, 0.0), ideal_bodies=True)
    assert world.ideal_bodies and not sim.WorldParameters().ideal_bodies
    robot = sim.SimRobot(world)
    robot.command_base(hw.BaseVelocity(vy_m_s=0.2))
    for _ in range(150):  # 6 s: the stand is reached after about 3.8 s
        grab_ok(robot)
    assert not robot.truth().knocked_over and robot.truth().blocked_steps == 0
    assert robot.truth().robot.y_m > 0.0


def test_the_catalogue_objects_stand_in_the_world_and_on_the_turntable_as_their_classes():
    names = [o.name for o in sim.object_catalogue()]
    assert names == ["bottle", "can", "flask"]
    assert [o.object_class for o in sim.object_catalogue()] == [1, 2, 3]
    can = sim.object_named("can")
    assert can.label == sim.LabelDesign.banded and can.height_m == pytest.approx(0.12)
    with pytest.raises(InvalidArgument, match="bottle, can, flask"):
        sim.object_named("cup")
    world = sim.WorldParameters(object=can)
    assert world.object.name == "can" and sim.WorldParameters().object.name == "bottle"
    sim.SimRobot(world)  # the can stands on the stand
    views = sim.turntable_views(world, sim.TurntableTraining(step_deg=180, table_yaws_deg=[0.0], gains=[1.0],
                                                             objects=[sim.object_named("flask"), can]))
    assert [v.object_class for v in views] == [3, 3, 2, 2]
    # A can of class 3 beside the flask: two objects the classifier could not tell apart.
    can.object_class = 3
    with pytest.raises(InvalidArgument, match="distinct classes"):
        sim.TurntableTraining(objects=[sim.object_named("flask"), can]).validate()


@pytest.fixture(scope="module")
def trained():
    """A classifier from coarse turntable views and a policy from a few made-up trials: enough to
    start the task (these tests check the binding's run, not the task's success)."""
    parameters = task.GrippingTaskParameters()
    views = sim.turntable_views(sim.WorldParameters(), sim.TurntableTraining(
        distance_m=parameters.classification_distance_m, focal_px=parameters.classifier_focal_px, step_deg=60,
        table_yaws_deg=[0.0], gains=[1.0]))
    assert len(views) == 6 and views[0].image.shape == (128, 128)
    classifier = classify.WaveletPoseClassifier()
    classifier.train(views)
    learner = grip.MonteCarloLearner()
    for k in range(8):
        learner.add_episode([grip.GripStep(1, 0.0, 0.8 * k, 5.0)])
    return classifier, learner.policy()


def test_a_run_calls_back_every_frame_with_its_record_and_images(trained):
    classifier, policy = trained
    robot = sim.SimRobot(sim.WorldParameters(seed=2))
    run = task.GrippingTask(robot, classifier, policy)
    seen = []

    def on_frame(record, frame):
        seen.append((record.phase, record.stamp_ns, frame.stamp_ns, frame.left.shape, record.relocated))

    run.on_frame = on_frame
    assert run.on_frame
    report = run.run(max_frames=40)
    assert report.frames == 40 and not report.success
    assert "frame" in report.failure_message()
    assert len(seen) == 40
    assert all(r == f for _, r, f, _, _ in seen)
    assert not any(moved for *_, moved in seen)  # nothing relocates the tracked point while approaching
    assert seen[-1][0] == task.Phase.approach
    assert run.phase() == task.Phase.failed


def test_an_exception_in_the_callback_ends_the_run_with_it(trained):
    classifier, policy = trained
    robot = sim.SimRobot(sim.WorldParameters(seed=2))
    run = task.GrippingTask(robot, classifier, policy)

    def stop(record, frame):
        raise KeyError("stop here")

    run.on_frame = stop
    with pytest.raises(KeyError, match="stop here"):
        run.run()
    with pytest.raises(TypeError, match="callable"):
        run.on_frame = 3


def test_a_training_session_asks_the_judge(trained):
    # The judge takes three frames to rate the first trial 7 and stops the session at the second.
    # The judge's protocol is under test: the headlight world (under the room's light the session
    # lost the target before the second rating).
    classifier, _ = trained
    world = sim.WorldParameters(seed=3, robot_start=hw.Pose2(-1.5, 0.0, 0.0), ideal_light=True)
    assert world.ideal_light and not sim.WorldParameters().ideal_light
    robot = sim.SimRobot(world)
    asked = []

    def judge(trial):
        asked.append(trial)
        if trial == 1:
            return 7 if asked.count(1) == 3 else task.JudgeAnswer.pending()
        return task.JudgeAnswer.stopped()

    session = task.GrippingTask.training_session(robot, classifier, 5, judge, 11)
    report = session.run(max_frames=3000)
    assert asked == [1, 1, 1, 2]
    assert [(s.object_class, s.rating) for s in report.training] == [(1, 7.0)]
    assert 0 <= report.training[0].action_rad < 2 * math.pi
    assert not report.success
    oracle = sim.RatingOracle(sim.RatingOracleParameters.ideal(), generator=sim.Generator(2))
    assert 0 <= oracle.rate(robot, sim.Generator(1)) <= 10


def test_bad_task_parameters_raise(trained):
    classifier, policy = trained
    robot = sim.SimRobot()
    with pytest.raises(InvalidArgument, match="phase_timeout_s"):
        task.GrippingTask(robot, classifier, policy, parameters=task.GrippingTaskParameters(phase_timeout_s=-1.0))
    with pytest.raises(TypeError, match="no field"):
        task.GrippingTaskParameters(phase_timeout=1.0)
    with pytest.raises(InvalidArgument, match="trials"):
        task.GrippingTask.training_session(robot, classifier, 0, lambda: 5, 1)
