#!/usr/bin/env python3
"""A simulated gripping run driven from Python: the sim robot and the gripping task of Fig. 6,
with a per-frame callback that prints the run once a second and records it for a plot.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/sim_grip.py \\
        [--seed 1] [--trials 30] [--models DIR] [--plot run.png]

As examples/grip_demo does: the pose classifier is trained on the simulator's turntable and the
grip planner in a training session of --trials trials rated by the simulator's rating oracle
(section 3.1), or both are loaded from --models (grip_demo's folder: classifier.yml,
grip_samples.txt; written there when absent). Then one gripping run; prints its report and the
ground truth, and plots the base's true path in the world, the distance and the focal lengths.
"""
import argparse
import math
import os
import sys

from activesense import classify, grip, hw, sim, task


def classifier_for(world, parameters, models):
    classifier = classify.WaveletPoseClassifier()
    path = os.path.join(models, "classifier.yml") if models else None
    if path and os.path.exists(path):
        classifier.load(path)
        print("classifier: loaded", path)
        return classifier
    views = sim.turntable_views(world, sim.TurntableTraining(distance_m=parameters.classification_distance_m,
                                                             focal_px=parameters.classifier_focal_px))
    classifier.train(views)
    print("classifier: trained on %d turntable views" % len(views))
    if path:
        os.makedirs(models, exist_ok=True)
        classifier.save(path)
    return classifier


def learner_for(world, classifier, parameters, trials, seed, models):
    path = os.path.join(models, "grip_samples.txt") if models else None
    if path and os.path.exists(path):
        print("grip planner: loaded", path)
        return grip.load_learner(path)
    # Section 3.1: in front of the object, classify, move around it by a random amount, and let
    # the judge (the rating oracle, on the simulator's ground truth) rate the result.
    training_world = sim.WorldParameters(seed=seed, robot_start=hw.Pose2(-1.5, 0.0, 0.0),
                                         object_pose=world.object_pose)
    robot = sim.SimRobot(training_world)
    generator = sim.Generator(seed + 7)
    oracle = sim.RatingOracle(generator=generator)
    session_parameters = task.GrippingTaskParameters(phase_timeout_s=120.0)
    session = task.GrippingTask.training_session(robot, classifier, trials, lambda trial: oracle.rate(robot, generator),
                                                 seed, sim.OperatorParameters(), session_parameters)
    report = session.run()
    print("grip planner: %d trials rated by the oracle%s" %
          (len(report.training), "" if report.success else " (stopped: %s)" % report.failure_message()))
    if not report.training:
        sys.exit("sim_grip: grip training failed: " + report.failure_message())
    learner = grip.learn_from_trials(report.training)
    if path:
        os.makedirs(models, exist_ok=True)
        grip.save_learner(learner, path)
    return learner


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=1, help="random seed of the world")
    parser.add_argument("--trials", type=int, default=30, help="grip-training trials")
    parser.add_argument("--models", help="folder to load the trained models from, or to save them to")
    parser.add_argument("--plot", help="write a plot of the run to this file")
    args = parser.parse_args()

    world = sim.WorldParameters(seed=args.seed, robot_start=hw.Pose2(-2.6, 0.5, math.radians(-5.0)),
                                object_pose=hw.Pose2(0.0, 0.0, math.radians(30.0)))
    parameters = task.GrippingTaskParameters()
    classifier = classifier_for(world, parameters, args.models)
    learner = learner_for(world, classifier, parameters, args.trials, args.seed + 100, args.models)

    robot = sim.SimRobot(world)
    run = task.GrippingTask(robot, classifier, learner.policy(), sim.OperatorParameters(), parameters)
    records = []

    def on_frame(record, frame):
        base = robot.truth().robot  # ground truth, for the plot only
        records.append((record.stamp_ns * 1e-9, base.x_m, base.y_m, record.distance_m, record.focal_left_px,
                        record.focal_right_px))
        if record.stamp_ns % 1_000_000_000 < 40_000_000:
            print("t %6.2f s  %-14s  distance %5.2f m  sd %5.1f mm  focal L/R %5.0f/%5.0f px  %s  image %dx%d" %
                  (record.stamp_ns * 1e-9, record.phase.name, record.distance_m, 1000 * record.position_sd_m,
                   record.focal_left_px, record.focal_right_px, record.target.name, frame.left.shape[1],
                   frame.left.shape[0]))

    run.on_frame = on_frame
    report = run.run()
    truth = robot.truth()
    print("run: %s after %d frames, last phase %s%s" % ("success" if report.success else "failure", report.frames,
                                                        report.last_phase.name,
                                                        "" if report.success else ": " + report.failure_message()))
    print("classified pose %.1f deg, planned move %.1f deg; true grip angle error %.1f deg, holding %s" %
          (math.degrees(report.classified_pose_rad), math.degrees(report.planned_action_rad),
           math.degrees(truth.grip_angle_error_rad), truth.holding))

    if args.plot and records:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        t, x, y, distance, focal_left, focal_right = zip(*records)
        figure, (path_axes, distance_axes) = plt.subplots(1, 2, figsize=(12, 4.5))
        path_axes.plot(x, y, label="base (ground truth)")
        path_axes.plot([world.object_pose.x_m], [world.object_pose.y_m], "o", label="object")
        path_axes.set_aspect("equal")
        path_axes.set_xlabel("world x (m)")
        path_axes.set_ylabel("world y (m)")
        path_axes.legend()
        distance_axes.plot(t, distance, label="distance (m)")
        distance_axes.set_xlabel("t (s)")
        distance_axes.set_ylabel("head to axis (m)")
        focal_axes = distance_axes.twinx()
        focal_axes.plot(t, focal_left, ":", label="focal left (px)")
        focal_axes.plot(t, focal_right, "--", label="focal right (px)")
        focal_axes.set_ylabel("focal length (px)")
        distance_axes.legend(loc="upper left")
        focal_axes.legend(loc="upper right")
        figure.tight_layout()
        figure.savefig(args.plot, dpi=100)
        print("plot written to", args.plot)
    return 0 if report.success else 2


if __name__ == "__main__":
    sys.exit(main())
