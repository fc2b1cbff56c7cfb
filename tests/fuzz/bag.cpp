// A ROS 1 bag (adapters/ros/bag_replay.hpp), with the image and camera_info conversions it
// decodes through (conversions.cpp): only ParseError leaves BagReader and the bag devices'
// constructors; replaying what they accepted throws nothing, and every ok reading is usable: a
// frame has pixels and the intrinsics in force at its stamp positive focal lengths, a head state
// finite joints, a lens state positive focal lengths.
#include <cmath>
#include <optional>

#include "activesense/ros/bag_replay.hpp"
#include "activesense/ros/robot_topics.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

namespace as = activesense;
using as::hw::DeviceStatus;

template <typename Device>
bool up(Device& device) {
  return as::hw::bring_up(device) == DeviceStatus::ok;
}

void replay(as::ros::BagReader& bag) {
  const auto ms = std::chrono::milliseconds(1);
  const as::ros::RobotTopics topics;
  std::optional<as::ros::BagCamera> camera;
  if (as::fuzz::loads([&] { camera.emplace(bag, topics.left_camera); })) {
    if (!up(*camera)) std::abort();
    as::hw::Frame frame;
    for (int i = 0; i < 16; ++i) {
      const DeviceStatus status = camera->grab(frame, ms);
      if (status == DeviceStatus::end_of_stream) break;
      if (status != DeviceStatus::ok) continue;  // an undecodable message: invalid_reading, named
      ACTIVESENSE_FUZZ_REQUIRE(!frame.image.empty());
      const auto& k = camera->intrinsics(frame.stamp);
      ACTIVESENSE_FUZZ_REQUIRE(k.fx > 0 && k.fy > 0 && std::isfinite(k.fx) && std::isfinite(k.cx));
    }
  }
  const as::geometry::StereoHead<double> head_geometry(0.3);
  std::optional<as::ros::BagHead> head;
  if (as::fuzz::loads([&] { head.emplace(bag, head_geometry, topics.joint_states, topics.head_joints); })) {
    if (!up(*head)) std::abort();
    for (const auto when : {as::hw::ReadingTime::latest(), as::hw::ReadingTime::at(as::core::Stamp(1000000000))}) {
      as::hw::HeadState state;
      if (head->read_state(state, when, ms) == DeviceStatus::ok) ACTIVESENSE_FUZZ_REQUIRE(state.joints.all_finite());
    }
  }
  const auto lens_model = as::geometry::ZoomLensModel<double>::parametric({500, 500, 1.5, 1.5, 4, 4}, 4.0);
  std::optional<as::ros::BagLens> lens;
  if (as::fuzz::loads([&] { lens.emplace(bag, lens_model, topics.joint_states, topics.zoom_left_joint); })) {
    if (!up(*lens)) std::abort();
    as::hw::LensState state;
    if (lens->read_state(state, as::hw::ReadingTime::at(as::core::Stamp(1000000000)), ms) == DeviceStatus::ok) {
      ACTIVESENSE_FUZZ_REQUIRE(state.intrinsics.fx > 0 && std::isfinite(state.position));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = as::fuzz::write_input("input.bag", data, size);
  std::optional<as::ros::BagReader> bag;
  if (!as::fuzz::loads([&] { bag.emplace(file); })) return 0;
  as::fuzz::replays_without_throwing("bag", [&] { replay(*bag); });
  return 0;
}
