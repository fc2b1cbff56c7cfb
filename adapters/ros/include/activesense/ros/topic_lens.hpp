#pragma once
/// \file
/// A motorised zoom lens (section 2.1) on ROS topics: its motor position is a joint in
/// sensor_msgs/JointState, commanded through a JointCommander; the intrinsics in force come from
/// the lens' calibration (geometry::ZoomLensModel, e.g. from examples/calibrate_zoom).

#include <limits>
#include <optional>
#include <string>

#include "activesense/hw/lens.hpp"
#include "activesense/ros/joint_topics.hpp"

namespace activesense::ros {

/// A lens whose zoom motor is a joint on ROS topics. Moving as for TopicHead, with
/// goal_tolerance in motor units. The listener and the commander must outlive the lens.
class TopicLens final : public hw::Lens {
 public:
  /// Throws core::InvalidArgument when the commander cannot command `joint`.
  TopicLens(geometry::ZoomLensModel<double> calibration, JointStateListener& joints, JointCommander& commander,
            std::string joint);

  const geometry::ZoomLensModel<double>& calibration() const override { return calibration_; }
  hw::DeviceStatus command_position(double position, std::chrono::nanoseconds timeout) override;
  /// The zoom joint at `when` from the listener (as TopicHead::read_state); invalid_reading for
  /// a position outside the calibration (a lens that reports other units).
  hw::DeviceStatus read_state(hw::LensState& state, hw::ReadingTime when, std::chrono::nanoseconds timeout) override;

  double max_speed() const override { return max_speed_per_s; }

  double moving_per_s = 1e-3;
  double goal_tolerance = 0.5;
  double max_speed_per_s = std::numeric_limits<double>::infinity();  ///< the zoom motor's top speed, units/s

 private:
  geometry::ZoomLensModel<double> calibration_;
  JointStateListener& joints_;
  JointCommander& commander_;
  std::string joint_;
  std::optional<double> goal_;
};

}  // namespace activesense::ros
