#include <activesense/activesense.hpp>

#include <cmath>
#include <cstdio>

#ifdef CONSUMER_HAS_SIM
#include <activesense/sim/devices.hpp>
#endif
#ifdef CONSUMER_HAS_REPLAY
#include <activesense/replay/run_format.hpp>
#endif
#ifdef CONSUMER_HAS_SERIAL
#include <activesense/serial/serial_port.hpp>
#endif
#ifdef CONSUMER_HAS_PTU
#include <activesense/ptu/ptu_protocol.hpp>
#endif
#ifdef CONSUMER_HAS_DYNAMIXEL
#include <activesense/dynamixel/packet.hpp>
#endif
#ifdef CONSUMER_HAS_HEAD
#include <activesense/head/head_config.hpp>
#endif
#ifdef CONSUMER_HAS_V4L2
#include <activesense/v4l2/sequence_camera.hpp>
#endif
#ifdef CONSUMER_HAS_ROS
#include <activesense/ros/bag_replay.hpp>
#include <activesense/ros/conversions.hpp>
#endif

int main() {
  const double wrapped = activesense::core::wrap_pi(3.0 * activesense::core::pi<double>);
  const Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 4.0;
  const auto log_det = activesense::core::log_det_spd(covariance);
  bool ok = std::abs(wrapped - activesense::core::pi<double>) < 1e-12 && log_det.ok() &&
            std::abs(log_det.value - 3.0 * std::log(4.0)) < 1e-12;
#ifdef CONSUMER_HAS_SIM
  activesense::sim::SimRobot robot({});
  activesense::hw::StereoFrame frame;
  ok = ok && robot.rig().grab(frame, std::chrono::milliseconds(100)) == activesense::hw::DeviceStatus::ok &&
       frame.left.cols == 640;
#endif
#ifdef CONSUMER_HAS_REPLAY
  ok = ok && activesense::replay::format_number(0.1) == "0.10000000000000001";
#endif
#ifdef CONSUMER_HAS_SERIAL
  ok = ok && activesense::serial::supported_baud_rate(57600);
#endif
#ifdef CONSUMER_HAS_PTU
  activesense::ptu::PtuReply reply;
  ok = ok && activesense::ptu::parse_reply_line("* 42", reply) && reply.value == "42";
#endif
#ifdef CONSUMER_HAS_DYNAMIXEL
  const auto ping = activesense::dynamixel::encode_packet(1, activesense::dynamixel::Instruction::ping, {});
  ok = ok && ping.size() == 10 && ping[8] == 0x19 && ping[9] == 0x4E;  // the e-manual's ping, CRC 0x4E19
#endif
#ifdef CONSUMER_HAS_HEAD
  try {
    activesense::head::load_head_config("/nonexistent/head.yml");
    ok = false;
  } catch (const activesense::core::ParseError&) {
  }
#endif
#ifdef CONSUMER_HAS_V4L2
  ok = ok && activesense::v4l2::image_files("/nonexistent-folder").empty();
#endif
#ifdef CONSUMER_HAS_ROS
  ok = ok && activesense::ros::global_topic("camera/image_raw/") == "/camera/image_raw";
  try {
    activesense::ros::BagReader bag("/nonexistent/run.bag");
    ok = false;
  } catch (const activesense::core::ParseError&) {
  }
#endif
  std::printf("ActiveSense %d.%d.%d consumer: %s\n", activesense::version.major,
              activesense::version.minor, activesense::version.patch, ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
