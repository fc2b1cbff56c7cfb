// Bags: a simulated run written by the BagRecorder replays through BagCamera, BagLens and
// BagHead with bit-identical tracker and EKF estimates; the head and lenses keep the reading
// contract; malformed bags, wrong message types and missing camera_info are clear errors.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <bzlib.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <roslz4/lz4s.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>

#include "activesense/core/error.hpp"
#include "activesense/ros/bag_recorder.hpp"
#include "activesense/ros/bag_replay.hpp"
#include "activesense/ros/conversions.hpp"
#include "support/device_contract.hpp"
#include "support/tracked_run.hpp"

namespace as = activesense;
namespace fs = std::filesystem;
using as::hw::DeviceStatus;
using Catch::Matchers::Contains;
using namespace std::chrono_literals;

namespace {

fs::path temp_bag(const std::string& name) {
  return fs::temp_directory_path() / ("activesense_test_" + name + "_" + std::to_string(::getpid()) + ".bag");
}

// A simulated run, tracked live while the recorder writes every frame and the odometry.
struct RecordedRun {
  fs::path file = temp_bag("run");
  std::vector<as::test::Estimate> live;
  std::vector<as::core::Stamp> stamps;
  RecordedRun() {
    as::test::Scenario scenario;
    as::ros::BagRecorder recorder(file);
    live = as::test::track(scenario.robot.rig(), scenario.robot.head(), scenario.left_region, scenario.right_region,
                           20, [&](const as::hw::StereoFrame& frame) {
                             recorder.write(frame);
                             as::hw::Odometry odometry;
                             const auto at_frame = as::hw::ReadingTime::at(frame.stamp);
                             REQUIRE(scenario.robot.base().read_odometry(odometry, at_frame, 10ms) == DeviceStatus::ok);
                             recorder.write(odometry);
                             stamps.push_back(frame.stamp);
                           });
    CHECK(recorder.frames() == 21);
  }
  ~RecordedRun() { fs::remove(file); }
};

const RecordedRun& recorded_run() {
  static const RecordedRun run;
  return run;
}

// The replay devices of a recorded run, on RobotTopics' default names.
struct BagReplay {
  as::ros::RobotTopics topics;
  as::ros::BagReader bag;
  as::ros::BagCamera left, right;
  as::ros::BagLens left_lens, right_lens;
  as::ros::BagHead head;
  as::hw::StereoRig rig{left, right, left_lens, right_lens, head, 1ms};
  explicit BagReplay(const fs::path& file, const as::sim::World& world)
      : bag(file), left(bag, topics.left_camera), right(bag, topics.right_camera),
        left_lens(bag, world.lens_model(as::geometry::Side::left), topics.joint_states, topics.zoom_left_joint, &left),
        right_lens(bag, world.lens_model(as::geometry::Side::right), topics.joint_states, topics.zoom_right_joint, &right),
        head(bag, world.head_model(), topics.joint_states, topics.head_joints) {
    for (as::hw::Device* d : std::initializer_list<as::hw::Device*>{&left, &right, &left_lens, &right_lens, &head}) {
      REQUIRE(as::hw::bring_up(*d) == DeviceStatus::ok);
    }
  }
};

// Writes a bag with the given messages on the given topics.
template <typename Write>
fs::path write_bag(const std::string& name, Write write) {
  const fs::path file = temp_bag(name);
  rosbag::Bag bag(file.string(), rosbag::bagmode::Write);
  write(bag);
  bag.close();
  return file;
}

// A copy of `file` whose chunks librosbag compresses with `compression` (bz2 or lz4).
fs::path compressed_copy(const fs::path& file, rosbag::compression::CompressionType compression,
                         const std::string& name) {
  const fs::path copy = temp_bag(name);
  rosbag::Bag in(file.string(), rosbag::bagmode::Read);
  rosbag::Bag out(copy.string(), rosbag::bagmode::Write);
  out.setCompression(compression);
  for (const rosbag::MessageInstance& m : rosbag::View(in)) out.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
  out.close();
  return copy;
}

// `n` as a bag's little-endian uint32.
std::string u32(std::size_t n) {
  return std::string{char(n & 0xff), char(n >> 8 & 0xff), char(n >> 16 & 0xff), char(n >> 24 & 0xff)};
}

// A bag record: <header_len><fields><data_len><data>, each field <len><name>=<value>.
std::string bag_record(const std::vector<std::pair<std::string, std::string>>& fields, const std::string& data) {
  std::string header;
  for (const auto& [name, value] : fields) header += u32(name.size() + 1 + value.size()) + name + "=" + value;
  return u32(header.size()) + header + u32(data.size()) + data;
}

// Joint states at 1.00, 1.04, ..., 1.16 s: the head's tilt 0.1 k and the zoom 200 + 100 k,
// every position of the third non-finite.
struct JointStatesBag {
  const as::ros::RobotTopics topics;
  static as::core::Stamp stamp(int k) { return as::core::Stamp(1'000'000'000 + std::int64_t(k) * 40'000'000); }
  fs::path file = write_bag("joint_states", [this](rosbag::Bag& bag) {
    for (int k = 0; k < 5; ++k) {
      sensor_msgs::JointState message;
      message.header.stamp = as::ros::to_ros_time(stamp(k));
      message.name = topics.head_joints.all();
      message.name.push_back(topics.zoom_left_joint);
      message.position = {0.1 * k, -0.05, 0.05, 200.0 + 100.0 * k};
      if (k == 2) message.position.assign(4, std::nan(""));
      bag.write(topics.joint_states, message.header.stamp, message);
    }
  });
  ~JointStatesBag() { fs::remove(file); }
};

const JointStatesBag& joint_states_bag() {
  static const JointStatesBag bag;
  return bag;
}

// A head or lens on the joint states bag, configured: the bag's last joint state for latest(),
// one interpolated halfway between the first two, too_old before the first, not_yet at once after
// the last (a bag cannot grow); the third is the non-finite one.
template <typename Interface, typename Device>
class BagFixture final : public as::test::ContractFixture<Interface> {
 public:
  template <typename... Args>
  BagFixture(double first_key, double second_key, double last_key, Args&&... args)
      : bag_(joint_states_bag().file), device_(bag_, std::forward<Args>(args)...) {
    REQUIRE(device_.configure() == DeviceStatus::ok);
    this->latest = JointStatesBag::stamp(4);
    this->latest_key = last_key;
    this->held = JointStatesBag::stamp(0) + 20ms;
    this->held_key = 0.5 * (first_key + second_key);
    this->near = as::core::Duration(0);
    this->too_old = JointStatesBag::stamp(0) - 1ms;
    this->ahead = JointStatesBag::stamp(4) + 1ms;
    this->waits = false;
  }
  Interface& device() override { return device_; }
  std::optional<as::core::Stamp> non_finite() override { return JointStatesBag::stamp(2); }

 private:
  as::ros::BagReader bag_;
  Device device_;
};

}  // namespace

TEST_CASE("ros bag: the head and the lenses keep the reading contract, at the stamps asked") {
  const as::ros::RobotTopics topics;
  SECTION("head") {
    BagFixture<as::hw::Head, as::ros::BagHead> fixture(0.0, 0.1, 0.4, as::geometry::StereoHead<double>(0.3),
                                                       topics.joint_states, topics.head_joints);
    as::test::check_reading_contract(fixture);
  }
  SECTION("lens") {
    const auto calibration = as::geometry::ZoomLensModel<double>::parametric({}, 10.0, 1000.0);
    BagFixture<as::hw::Lens, as::ros::BagLens> fixture(200.0, 300.0, 600.0, calibration, topics.joint_states,
                                                       topics.zoom_left_joint);
    as::test::check_reading_contract(fixture);
  }
}

TEST_CASE("ros bag: a recorded sim run replays through the tracker and the EKF bit-identically") {
  const RecordedRun& run = recorded_run();
  REQUIRE(run.live.size() == 20);
  // As recorded, and copied with its chunks compressed (rosbag record --bz2, --lz4): the reader
  // decompresses each chunk to check its records, librosbag then reads them.
  const std::string compression = GENERATE(Catch::Generators::as<std::string>{}, "none", "bz2", "lz4");
  INFO("chunks compressed: " << compression);
  const fs::path file = compression == "none" ? run.file
                        : compressed_copy(run.file, compression == "bz2" ? rosbag::compression::BZ2 : rosbag::compression::LZ4,
                                          "run_" + compression);
  struct Remove {
    fs::path file;
    bool copy;
    ~Remove() { if (copy) fs::remove(file); }
  } remove{file, compression != "none"};
  if (compression != "none") {
    std::string content(std::size_t(fs::file_size(file)), '\0');
    std::ifstream(file, std::ios::binary).read(content.data(), std::streamsize(content.size()));
    CHECK_THAT(content, Contains("compression=" + compression));
  }
  as::test::Scenario scenario;  // the same initial regions (deterministic)
  BagReplay replay(file, scenario.robot.world());
  const auto& topics = replay.bag.topics();
  CHECK(topics.at("/stereo/left/image_raw").type == "sensor_msgs/Image");
  CHECK(topics.at("/stereo/left/image_raw").messages == 21);
  CHECK(topics.at("/stereo/right/camera_info").messages == 21);
  CHECK(topics.at("/joint_states").messages == 21);
  CHECK(topics.at("/odom").type == "nav_msgs/Odometry");
  CHECK(replay.left.transport() == as::ros::ImageTransport::raw);

  std::vector<as::core::Stamp> stamps;
  const auto replayed = as::test::track(replay.rig, replay.head, scenario.left_region, scenario.right_region, 20,
                                        [&](const as::hw::StereoFrame& frame) { stamps.push_back(frame.stamp); });
  REQUIRE(replayed.size() == run.live.size());
  for (std::size_t i = 0; i < run.live.size(); ++i) CHECK(replayed[i] == run.live[i]);
  CHECK(stamps == run.stamps);
  CHECK(replay.head.commands() == 20);
  as::hw::StereoFrame frame;
  CHECK(replay.rig.grab(frame, 10ms) == DeviceStatus::end_of_stream);
}

TEST_CASE("ros bag: topics are found with and without their leading slash") {
  const RecordedRun& run = recorded_run();
  as::ros::BagReader bag(run.file);
  CHECK(bag.find("stereo/left/image_raw") == std::optional<std::string>("/stereo/left/image_raw"));
  CHECK(bag.find("/stereo/left/image_raw/") == std::optional<std::string>("/stereo/left/image_raw"));
  CHECK_FALSE(bag.find("/stereo/middle/image_raw").has_value());
  as::ros::BagCamera camera(bag, {"stereo/left/image_raw", "stereo/left/camera_info", as::ros::ImageTransport::raw});
  REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
  as::hw::Frame frame;
  REQUIRE(camera.grab(frame, 10ms) == DeviceStatus::ok);
  CHECK(frame.stamp == run.stamps.front());
  CHECK(camera.intrinsics(frame.stamp).width == 640);
}

TEST_CASE("ros bag: a missing, empty, truncated or foreign file is a parse error naming it") {
  CHECK_THROWS_WITH(as::ros::BagReader("/nonexistent/run.bag"), Contains("/nonexistent/run.bag") && Contains("no such"));
  const fs::path empty = temp_bag("empty");
  { std::ofstream(empty.string()); }
  CHECK_THROWS_WITH(as::ros::BagReader(empty), Contains(empty.string()) && Contains("not a readable ROS 1 bag"));
  const fs::path text = temp_bag("text");
  { std::ofstream(text.string()) << "#ROSBAG V2.0\nthis is not a bag\n"; }
  CHECK_THROWS_WITH(as::ros::BagReader(text), Contains("not a readable ROS 1 bag"));
  // The recorded run cut in half: the index at its end is gone.
  const fs::path truncated = temp_bag("truncated");
  fs::copy_file(recorded_run().file, truncated, fs::copy_options::overwrite_existing);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  CHECK_THROWS_WITH(as::ros::BagReader(truncated), Contains(truncated.string()) && Contains("not a readable ROS 1 bag"));
  for (const auto& file : {empty, text, truncated}) fs::remove(file);
}

TEST_CASE("ros bag: record lengths beyond their file are refused before librosbag reads them") {
  // librosbag read past a heap buffer for the 25-byte file and allocated 4 GB for the 17-byte one.
  const std::string magic = "#ROSBAG V2.0\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {magic + std::string("\x08\0\0\0" "\x64\0\0\0" "op=\x03", 12), "a field longer than its header"},
      {magic + std::string("\xff\xff\xff\xff", 4), "a header longer than its file"},
      {magic + std::string("\x05\0", 2), "cut short"},
      {magic + std::string("\x08\0\0\0" "\x04\0\0\0" "op=\x03" "\xff\xff\xff\x7f", 16), "data longer than its file"},
  };
  const fs::path file = temp_bag("hostile");
  for (const auto& [bytes, reason] : cases) {
    { std::ofstream(file.string(), std::ios::binary) << bytes; }
    CHECK_THROWS_AS(as::ros::BagReader(file), as::core::ParseError);
    CHECK_THROWS_WITH(as::ros::BagReader(file), Contains("not a readable ROS 1 bag") && Contains(reason));
  }
  fs::remove(file);
}

TEST_CASE("ros bag: compressed chunks are decompressed and their records checked before librosbag reads them") {
  const std::string magic = "#ROSBAG V2.0\n";
  const auto bz2_of = [](std::string input) {
    std::string out(input.size() + 600, '\0');
    unsigned int size = unsigned(out.size());
    REQUIRE(BZ2_bzBuffToBuffCompress(out.data(), &size, input.data(), unsigned(input.size()), 9, 0, 0) == BZ_OK);
    return out.substr(0, size);
  };
  const auto lz4_of = [](std::string input) {  // 64 KB blocks
    std::string out(input.size() + 600, '\0');
    unsigned int size = unsigned(out.size());
    REQUIRE(roslz4_buffToBuffCompress(input.data(), unsigned(input.size()), out.data(), &size, 4) == ROSLZ4_OK);
    return out.substr(0, size);
  };
  const auto chunk = [&](const std::string& compression, const std::string& data, std::uint32_t size) {
    return bag_record({{"op", "\x05"}, {"compression", compression}, {"size", u32(size)}}, data);
  };
  // Inside the chunk: a message record, padded to compress, that declares more data than the
  // chunk holds.
  const std::string padded = bag_record({{"op", "\x02"}, {"pad", std::string(600, 'a')}}, "");
  const std::string inner = padded.substr(0, padded.size() - 4) + u32(0x7fffffff);
  const std::string bz2 = bz2_of(inner), lz4 = lz4_of(inner);
  REQUIRE(lz4.size() > 11);
  CHECK(((static_cast<unsigned char>(lz4[10]) >> 7) == 0));  // the first block compressed, not stored
  // roslz4 copies a block into a buffer of its stream's block size (64 KB here) without comparing
  // the block's declared size: one declared larger overflowed that buffer.
  std::string lz4_large_block = lz4;
  lz4_large_block.replace(7, 4, u32((1u << 16) + 1));
  lz4_large_block += std::string(1u << 17, 'x');
  std::string bz2_corrupt = bz2;
  bz2_corrupt[bz2_corrupt.size() / 2] = char(bz2_corrupt[bz2_corrupt.size() / 2] ^ 0x55);
  const auto n = std::uint32_t(inner.size());
  const std::string no_op = bag_record({{"x", "1"}}, ""), chunk_in_chunk = bag_record({{"op", "\x05"}}, "");
  const std::vector<std::pair<std::string, std::string>> cases{
      {chunk("bz2", bz2, n), "in the bz2 chunk at byte 13 (bytes counted in its decompressed data), the record at byte 0 declares data longer than its file or chunk"},
      {chunk("lz4", lz4, n), "in the lz4 chunk at byte 13 (bytes counted in its decompressed data), the record at byte 0 declares data longer"},
      {chunk("bz2", bz2, n + 1), "the bz2 chunk at byte 13 does not decompress to the " + std::to_string(n + 1) + " bytes it declares"},
      {chunk("bz2", bz2, n - 1), "does not decompress to the " + std::to_string(n - 1) + " bytes it declares"},
      {chunk("lz4", lz4, n + 1), "the lz4 chunk at byte 13 does not decompress to the " + std::to_string(n + 1)},
      {chunk("lz4", lz4, n - 1), "does not decompress to the " + std::to_string(n - 1)},
      {chunk("lz4", lz4, 0x7fffffff), "more than 67108864"},
      {chunk("lz4", lz4_large_block, n), "has an lz4 block of 65537 bytes, more than its stream's blocks of 65536"},
      {chunk("lz4", lz4.substr(0, lz4.size() - 2), n), "lz4 stream that does not end with its checksum"},
      {chunk("lz4", "abc", n), "is not an lz4 stream"},
      {chunk("bz2", bz2_corrupt, n), "bz2"},
      {chunk("bz2", bz2.substr(0, bz2.size() / 2), n), "bz2 stream cut short"},
      {chunk("zstd", bz2, n), "has an unknown compression 'zstd'"},
      {bag_record({{"op", "\x05"}, {"compression", "bz2"}}, bz2), "the bz2 chunk at byte 13 has no 4-byte size"},
      {chunk("lz4", lz4_of(no_op), std::uint32_t(no_op.size())), "the record at byte 0 has no one-byte op"},
      {chunk("bz2", bz2_of(chunk_in_chunk), std::uint32_t(chunk_in_chunk.size())), "is neither a message nor a connection, in a chunk"},
      {no_op, "the record at byte 13 has no one-byte op"},
  };
  const fs::path file = temp_bag("chunks");
  const auto refused_with = [&](const std::string& bytes, const std::string& reason) {
    INFO(reason);
    { std::ofstream(file.string(), std::ios::binary) << magic << bytes; }
    CHECK_THROWS_AS(as::ros::BagReader(file), as::core::ParseError);
    CHECK_THROWS_WITH(as::ros::BagReader(file), Contains("not a readable ROS 1 bag") && Contains(reason));
  };
  for (const auto& [bytes, reason] : cases) refused_with(bytes, reason);

  // An index may point only at a chunk's messages: librosbag read a connection record there as a
  // message's header and the connection header after it as the message's fields, past its buffer.
  const std::string fields = bag_record({{"topic", "/a"}, {"type", "std_msgs/String"}}, "");
  const std::string connection = bag_record({{"op", "\x07"}, {"conn", u32(0)}, {"topic", "/a"}},
                                            fields.substr(4, fields.size() - 8));  // the fields alone
  const std::string message = bag_record({{"op", "\x02"}, {"conn", u32(0)}, {"time", std::string(8, '\0')}},
                                         std::string(900, 'm'));
  const std::string records = connection + message;
  const auto index_at = [&](std::uint32_t offset) {
    return bag_record({{"op", "\x04"}, {"ver", u32(1)}, {"conn", u32(0)}, {"count", u32(1)}},
                      u32(0) + u32(0) + u32(offset));
  };
  const auto size = std::uint32_t(records.size());
  for (const auto& [compression, data] : std::vector<std::pair<std::string, std::string>>{
           {"none", records}, {"bz2", bz2_of(records)}, {"lz4", lz4_of(records)}}) {
    INFO("chunk compression " << compression);
    refused_with(chunk(compression, data, size) + index_at(0), "indexes a message at chunk offset 0, where no message begins");
    refused_with(chunk(compression, data, size) + index_at(7), "where no message begins");
    // At the message, the index passes the check (librosbag then refuses the bag: no file header).
    { std::ofstream(file.string(), std::ios::binary) << magic << chunk(compression, data, size) << index_at(std::uint32_t(connection.size())); }
    CHECK_THROWS_WITH(as::ros::BagReader(file), !Contains("no message begins") && Contains("not a readable ROS 1 bag"));
  }
  fs::remove(file);
}

TEST_CASE("ros bag: a connection on topic / is a parse error and not an invalid argument") {
  const fs::path file = temp_bag("slash");
  {
    rosbag::Bag bag(file.string(), rosbag::bagmode::Write);
    std_msgs::String text;
    bag.write("/", ros::Time(1, 0), text);
  }
  CHECK_THROWS_AS(as::ros::BagReader(file), as::core::ParseError);
  CHECK_THROWS_WITH(as::ros::BagReader(file), Contains("names no topic"));
  fs::remove(file);
}

TEST_CASE("ros bag: another message type on a camera's topic, or no camera_info, is a clear error") {
  const as::ros::RobotTopics topics;
  const auto stamp = as::ros::to_ros_time(as::core::Stamp(1000000000));
  cv::Mat grey(8, 8, CV_8UC1, cv::Scalar(9));
  const as::geometry::PinholeIntrinsics<double> k;

  const fs::path wrong_type = write_bag("wrong_type", [&](rosbag::Bag& bag) {
    std_msgs::String text;
    text.data = "not an image";
    bag.write(topics.left_camera.image, stamp, text);
    bag.write(topics.left_camera.camera_info, stamp, as::ros::to_camera_info(k, as::core::Stamp(1), ""));
  });
  {
    as::ros::BagReader bag(wrong_type);
    CHECK_THROWS_WITH(as::ros::BagCamera(bag, topics.left_camera),
                      Contains("/stereo/left/image_raw carries std_msgs/String") &&
                          Contains("expected sensor_msgs/Image or sensor_msgs/CompressedImage"));
  }
  const fs::path no_info = write_bag("no_info", [&](rosbag::Bag& bag) {
    bag.write(topics.left_camera.image, stamp, as::ros::to_image_message(grey, as::core::Stamp(1), ""));
  });
  {
    as::ros::BagReader bag(no_info);
    CHECK_THROWS_WITH(as::ros::BagCamera(bag, topics.left_camera),
                      Contains("no topic /stereo/left/camera_info") && Contains(no_info.string()));
  }
  const fs::path bad_info = write_bag("bad_info", [&](rosbag::Bag& bag) {
    bag.write(topics.left_camera.image, stamp, as::ros::to_image_message(grey, as::core::Stamp(1), ""));
    bag.write(topics.left_camera.camera_info, stamp, sensor_msgs::CameraInfo());  // K all zero: uncalibrated
  });
  {
    as::ros::BagReader bag(bad_info);
    CHECK_THROWS_WITH(as::ros::BagCamera(bag, topics.left_camera), Contains("no valid camera_info"));
  }
  const fs::path wrong_joints = write_bag("wrong_joints", [&](rosbag::Bag& bag) {
    std_msgs::String text;
    bag.write(topics.joint_states, stamp, text);
  });
  {
    as::ros::BagReader bag(wrong_joints);
    CHECK_THROWS_WITH(as::ros::BagHead(bag, as::geometry::StereoHead<double>(0.3), topics.joint_states),
                      Contains("carries std_msgs/String, expected sensor_msgs/JointState"));
  }
  for (const auto& file : {wrong_type, no_info, bad_info, wrong_joints}) fs::remove(file);
}

TEST_CASE("ros bag: an image that cannot be decoded is an invalid reading, and the replay goes on") {
  const as::ros::RobotTopics topics;
  cv::Mat grey(8, 8, CV_8UC1, cv::Scalar(9));
  const fs::path file = write_bag("bad_image", [&](rosbag::Bag& bag) {
    auto broken = as::ros::to_image_message(grey, as::core::Stamp(1), "");
    broken.data.resize(10);
    bag.write(topics.left_camera.image, ros::Time(1, 0), broken);
    bag.write(topics.left_camera.image, ros::Time(2, 0), as::ros::to_image_message(grey, as::core::Stamp(2000000000), ""));
    bag.write(topics.left_camera.camera_info, ros::Time(1, 0),
              as::ros::to_camera_info({}, as::core::Stamp(1000000000), ""));
  });
  as::ros::BagReader bag(file);
  as::ros::BagCamera camera(bag, topics.left_camera);
  as::hw::Frame frame;
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::not_active);
  REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::invalid_reading);
  CHECK_THAT(camera.last_error(), Contains("malformed image message"));
  REQUIRE(camera.grab(frame, 10ms) == DeviceStatus::ok);
  CHECK(frame.stamp.ns() == 2000000000);
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::end_of_stream);
  fs::remove(file);
}

TEST_CASE("ros bag: a message that declares more than it holds is refused before it is decoded") {
  // An 8 x 8 image whose data length says 2^31 - 1 bytes: ros::serialization would zero-fill 2 GB
  // before it found the message short; the layout check names the field at once.
  const as::ros::RobotTopics topics;
  cv::Mat grey(8, 8, CV_8UC1, cv::Scalar(0xA7));
  const fs::path file = write_bag("declared_length", [&](rosbag::Bag& bag) {
    bag.write(topics.left_camera.image, ros::Time(1, 0), as::ros::to_image_message(grey, as::core::Stamp(1), ""));
    bag.write(topics.left_camera.image, ros::Time(2, 0), as::ros::to_image_message(grey, as::core::Stamp(2000000000), ""));
    bag.write(topics.left_camera.camera_info, ros::Time(1, 0),
              as::ros::to_camera_info({}, as::core::Stamp(1000000000), ""));
  });
  {
    // The first image's data: its length (64, little-endian) before 64 bytes of 0xA7.
    std::string content(std::size_t(fs::file_size(file)), '\0');
    std::ifstream(file, std::ios::binary).read(content.data(), std::streamsize(content.size()));
    const std::string data = std::string("\x40\0\0\0", 4) + std::string(64, '\xA7');
    const std::size_t at = content.find(data);
    REQUIRE(at != std::string::npos);
    std::fstream bytes(file, std::ios::in | std::ios::out | std::ios::binary);
    bytes.seekp(std::streamoff(at));
    bytes.write("\xff\xff\xff\x7f", 4);
  }
  as::ros::BagReader bag(file);
  as::ros::BagCamera camera(bag, topics.left_camera);
  REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
  as::hw::Frame frame;
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::invalid_reading);
  CHECK_THAT(camera.last_error(), Contains("malformed sensor_msgs/Image message") && Contains("2147483647 elements"));
  REQUIRE(camera.grab(frame, 10ms) == DeviceStatus::ok);  // the replay goes on
  CHECK(frame.stamp.ns() == 2000000000);
  fs::remove(file);
}

TEST_CASE("ros bag: an image whose md5sum is not its type's is an invalid reading, and a foreign first line an error") {
  // Found by fuzz_bag: such a message decoded to nothing, which grab() dereferenced; and
  // librosbag read past a heap buffer behind a first line "#ROSBA...#ROSBAG V2.0".
  const as::ros::RobotTopics topics;
  cv::Mat grey(8, 8, CV_8UC1, cv::Scalar(9));
  const fs::path file = write_bag("md5sum", [&](rosbag::Bag& bag) {
    bag.write(topics.left_camera.image, ros::Time(1, 0), as::ros::to_image_message(grey, as::core::Stamp(1), ""));
    bag.write(topics.left_camera.camera_info, ros::Time(1, 0),
              as::ros::to_camera_info({}, as::core::Stamp(1000000000), ""));
  });
  std::string content(std::size_t(fs::file_size(file)), '\0');
  std::ifstream(file, std::ios::binary).read(content.data(), std::streamsize(content.size()));
  const std::string md5 = ros::message_traits::md5sum<sensor_msgs::Image>();
  for (std::size_t at = content.find(md5); at != std::string::npos; at = content.find(md5, at)) {
    content.replace(at, md5.size(), std::string(md5.size(), '0'));
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc) << content;
  {
    as::ros::BagReader bag(file);
    as::ros::BagCamera camera(bag, topics.left_camera);
    REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
    as::hw::Frame frame;
    CHECK(camera.grab(frame, 10ms) == DeviceStatus::invalid_reading);
    CHECK_THAT(camera.last_error(), Contains("sensor_msgs/Image message whose md5sum"));
    CHECK(camera.grab(frame, 10ms) == DeviceStatus::end_of_stream);
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc) << "#ROSBA\xff\xff\xff\x04" << content;
  CHECK_THROWS_WITH(as::ros::BagReader(file), Contains("first line is not '#ROSBAG V2.0'"));
  fs::remove(file);
}

TEST_CASE("ros bag: the recorder refuses a file it cannot write") {
  CHECK_THROWS_WITH(as::ros::BagRecorder("/nonexistent/folder/run.bag"),
                    Contains("/nonexistent/folder/run.bag") && Contains("cannot write"));
}
