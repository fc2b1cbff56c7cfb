// The v4l2 component without a camera: the zoom lens against a fake control (and the reading
// contract of a device that samples on request), the V4L2 camera's
// report of a missing device, recordings as cameras, and the zoom lens calibration on
// synthetic chessboard views with exactly known intrinsics.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "activesense/core/error.hpp"
#include "activesense/v4l2/lens_calibration.hpp"
#include "activesense/v4l2/sequence_camera.hpp"
#include "activesense/v4l2/video_camera.hpp"
#include "activesense/v4l2/zoom_lens.hpp"
#include "support/device_contract.hpp"

namespace as = activesense;
namespace fs = std::filesystem;
using as::hw::DeviceStatus;
using namespace std::chrono_literals;

namespace {

class FakeZoomControl final : public as::v4l2::ZoomControl {
 public:
  DeviceStatus open(as::v4l2::ZoomRange& r) override {
    if (open_status == DeviceStatus::ok) r = range;
    return open_status;
  }
  void close() override {}
  DeviceStatus set(std::int32_t value) override {
    sets.push_back(value);
    target = value;
    return DeviceStatus::ok;
  }
  DeviceStatus get(std::int32_t& value) override {
    value = current;
    return get_status;
  }
  const std::string& last_error() const override { return error; }

  as::v4l2::ZoomRange range{100, 500, 4};
  DeviceStatus open_status = DeviceStatus::ok, get_status = DeviceStatus::ok;
  std::int32_t current = 100, target = 100;
  std::vector<std::int32_t> sets;
  std::string error;
};

as::geometry::ZoomLensModel<double> lens_table(double first = 100, double last = 500) {
  return as::geometry::ZoomLensModel<double>(
      {{first, 600, 600, 320, 240, 0.5}, {(first + last) / 2, 1200, 1201, 322, 238, 0.6}, {last, 3000, 3003, 325, 236, 0.9}},
      640, 480);
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("activesense_v4l2_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

// A chessboard of `board` inner corners seen by a pinhole camera `K` (no distortion) from a
// pose rotated by (rx, ry) about the board's centre at distance `z`: rendered exactly through
// the plane's homography, at 4x resolution and area-averaged down (anti-aliased edges).
cv::Mat render_board(const cv::Matx33d& K, cv::Size image, const as::v4l2::Chessboard& board, double rx, double ry,
                     double z) {
  const int px = 40;  // pixels per square in the texture
  const cv::Size squares(board.inner_corners.width + 1, board.inner_corners.height + 1);
  cv::Mat texture(squares.height * px + 2 * px, squares.width * px + 2 * px, CV_8U, cv::Scalar(255));
  for (int r = 0; r < squares.height; ++r) {
    for (int c = 0; c < squares.width; ++c) {
      if ((r + c) % 2 == 0) texture(cv::Rect(px + c * px, px + r * px, px, px)).setTo(0);
    }
  }
  // Texture pixel -> board metres, with the first inner corner at the origin.
  const double m = board.square_m / px;
  const cv::Matx33d texture_to_board(m, 0, -2.0 * px * m, 0, m, -2.0 * px * m, 0, 0, 1);
  cv::Mat rvec = (cv::Mat_<double>(3, 1) << rx, ry, 0.0), R;
  cv::Rodrigues(rvec, R);
  const cv::Matx33d Rm(R);
  const cv::Vec3d centre(0.5 * board.square_m * (board.inner_corners.width - 1),
                         0.5 * board.square_m * (board.inner_corners.height - 1), 0.0);
  const cv::Vec3d t = cv::Vec3d(0, 0, z) - Rm * centre;
  const cv::Matx33d plane(Rm(0, 0), Rm(0, 1), t[0], Rm(1, 0), Rm(1, 1), t[1], Rm(2, 0), Rm(2, 1), t[2]);
  const int s = 4;
  const cv::Matx33d up(s, 0, 0.5 * (s - 1), 0, s, 0.5 * (s - 1), 0, 0, 1);  // image -> 4x image (pixel centres)
  const cv::Matx33d H = up * K * plane * texture_to_board;
  cv::Mat big, view;
  cv::warpPerspective(texture, big, cv::Mat(H), image * s, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(200));
  cv::resize(big, view, image, 0, 0, cv::INTER_AREA);
  return view;
}

}  // namespace

TEST_CASE("Zoom lens: calibrated positions are device zoom units, rounded to the control's step", "[v4l2]") {
  FakeZoomControl control;
  as::v4l2::ZoomLens lens(control, lens_table());
  CHECK(lens.command_position(200, 10ms) == DeviceStatus::not_active);
  REQUIRE(as::hw::bring_up(lens) == DeviceStatus::ok);
  CHECK(lens.command_position(201.7, 10ms) == DeviceStatus::ok);
  CHECK(control.sets.back() == 200);  // 100 + 4 * round(101.7 / 4)
  CHECK(lens.command_position(99, 10ms) == DeviceStatus::invalid_argument);
  CHECK(lens.command_position(std::nan(""), 10ms) == DeviceStatus::invalid_argument);
  // By focal length: 1200 px is the middle row, position 300.
  CHECK(lens.command_focal_length(1200, 10ms) == DeviceStatus::ok);
  CHECK(control.sets.back() == 300);
  CHECK(lens.command_focal_length(5000, 10ms) == DeviceStatus::invalid_argument);

  as::hw::LensState state;
  control.current = 260;  // on its way from 100 to 300
  REQUIRE(lens.read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::ok);
  CHECK(state.moving);
  CHECK(state.position == 260);
  CHECK(state.intrinsics.fx == Approx(lens.calibration().intrinsics(260).fx));
  control.current = 300;
  REQUIRE(lens.read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::ok);
  CHECK_FALSE(state.moving);
  CHECK(state.intrinsics.fx == Approx(1200));
  CHECK(state.intrinsics.cx == Approx(322));
  control.current = 9999;  // outside the device's own range
  CHECK(lens.read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::invalid_reading);
  control.get_status = DeviceStatus::fault;
  CHECK(lens.read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::fault);
}

namespace {

// The zoom lens on a control standing at 260, from the fixture's start: read on request by the
// steady clock. No non-finite reading: the control gives integers (one outside its range is an
// invalid reading, above).
class ZoomLensFixture final : public as::test::ContractFixture<as::hw::Lens> {
 public:
  ZoomLensFixture() {
    control_.current = 260;
    REQUIRE(lens_.configure() == DeviceStatus::ok);
    const auto now = as::core::Stamp::from_steady(std::chrono::steady_clock::now());
    as::test::expect_on_request_readings<as::hw::Lens>(*this, now, 260.0, lens_.reading_tolerance);
  }
  as::hw::Lens& device() override { return lens_; }

 private:
  FakeZoomControl control_;
  as::v4l2::ZoomLens lens_{control_, lens_table()};
};

}  // namespace

TEST_CASE("Zoom lens: the reading contract of a device that samples on request", "[v4l2]") {
  ZoomLensFixture fixture;
  as::test::check_reading_contract(fixture);
}

TEST_CASE("Zoom lens: a settle time keeps it moving after a command, bad devices fail configure", "[v4l2]") {
  SECTION("settle time") {
    FakeZoomControl control;
    as::v4l2::ZoomLens lens(control, lens_table(), std::chrono::milliseconds(200));
    REQUIRE(as::hw::bring_up(lens) == DeviceStatus::ok);
    REQUIRE(lens.command_position(300, 10ms) == DeviceStatus::ok);
    control.current = 300;  // a driver that reports the goal at once
    as::hw::LensState state;
    REQUIRE(lens.read_state(state, as::hw::ReadingTime::latest(), 10ms) == DeviceStatus::ok);
    CHECK(state.moving);
  }
  SECTION("a calibration beyond the device's zoom range") {
    FakeZoomControl control;
    as::v4l2::ZoomLens lens(control, lens_table(100, 800));
    CHECK(lens.configure() == DeviceStatus::invalid_argument);
  }
  SECTION("a camera without absolute zoom") {
    FakeZoomControl control;
    control.open_status = DeviceStatus::unsupported;
    as::v4l2::ZoomLens lens(control, lens_table());
    CHECK(lens.configure() == DeviceStatus::unsupported);
  }
  SECTION("the real control on a missing device") {
    as::v4l2::V4l2ZoomControl control("/dev/activesense-no-video");
    as::v4l2::ZoomRange range;
    CHECK(control.open(range) == DeviceStatus::fault);
    CHECK(control.last_error().find("no V4L2 device") != std::string::npos);
    std::int32_t value = 0;
    CHECK(control.get(value) == DeviceStatus::not_active);
  }
}

TEST_CASE("V4L2 camera: a missing device is reported clearly", "[v4l2]") {
  as::v4l2::VideoCameraSettings settings;
  settings.device = "/dev/activesense-no-video";
  as::v4l2::VideoCamera camera(settings);
  CHECK(camera.configure() == DeviceStatus::fault);
  CHECK(camera.last_error().find("no V4L2 device") != std::string::npos);
  as::hw::Frame frame;
  CHECK(camera.grab(frame, 10ms) == DeviceStatus::not_active);
  settings.device = "/etc/hostname";
  as::v4l2::VideoCamera not_a_device(settings);
  CHECK(not_a_device.configure() == DeviceStatus::fault);
}

TEST_CASE("Sequence camera: a folder, a glob and a video file written here, stamped and numbered", "[v4l2]") {
  const fs::path folder = fresh_folder("sequence");
  for (int i = 0; i < 5; ++i) {
    cv::Mat image(48, 64, CV_8UC3, cv::Scalar(10 * i, 20 * i, 30 * i));
    cv::imwrite((folder / ("frame_" + std::to_string(i) + ".png")).string(), image);
  }
  std::ofstream(folder / "notes.txt") << "not an image";

  SECTION("folder, grey, 10 frames/s") {
    as::v4l2::SequenceCamera camera({folder.string(), 10.0, true});
    REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
    CHECK(camera.frame_count() == 5);
    as::hw::Frame frame;
    for (int i = 0; i < 5; ++i) {
      REQUIRE(camera.grab(frame, 10ms) == DeviceStatus::ok);
      CHECK(frame.sequence == std::uint64_t(i));
      CHECK(frame.stamp.ns() == i * 100'000'000LL);
      CHECK(frame.image.type() == CV_8UC1);
      CHECK(frame.image.size() == cv::Size(64, 48));
    }
    CHECK(camera.grab(frame, 10ms) == DeviceStatus::end_of_stream);
  }
  SECTION("glob, colour") {
    as::v4l2::SequenceCamera camera({(folder / "frame_*.png").string(), 25.0, false});
    REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
    CHECK(camera.frame_count() == 5);
    as::hw::Frame frame;
    REQUIRE(camera.grab(frame, 10ms) == DeviceStatus::ok);
    REQUIRE(camera.grab(frame, 10ms) == DeviceStatus::ok);
    CHECK(frame.image.type() == CV_8UC3);
    CHECK(frame.image.at<cv::Vec3b>(0, 0) == cv::Vec3b(10, 20, 30));  // frame_1.png, BGR as written
  }
  SECTION("a file that is not an image is an invalid reading; the sequence goes on") {
    std::ofstream(folder / "frame_2.png", std::ios::trunc) << "broken";
    as::v4l2::SequenceCamera camera({folder.string()});
    REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
    as::hw::Frame frame;
    CHECK(camera.grab(frame, 10ms) == DeviceStatus::ok);
    CHECK(camera.grab(frame, 10ms) == DeviceStatus::ok);
    CHECK(camera.grab(frame, 10ms) == DeviceStatus::invalid_reading);
    CHECK(camera.last_error().find("frame_2.png") != std::string::npos);
    CHECK(camera.grab(frame, 10ms) == DeviceStatus::ok);
    CHECK(frame.sequence == 3);
  }
  SECTION("a video file") {
    const std::string video = (folder / "clip.avi").string();
    {
      cv::VideoWriter writer(video, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20.0, cv::Size(64, 48));
      REQUIRE(writer.isOpened());
      for (int i = 0; i < 8; ++i) writer.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(30 * i, 30 * i, 30 * i)));
    }
    as::v4l2::SequenceCamera camera({video});
    REQUIRE(as::hw::bring_up(camera) == DeviceStatus::ok);
    as::hw::Frame frame;
    int frames = 0;
    std::int64_t last_ns = -1;
    while (camera.grab(frame, 10ms) == DeviceStatus::ok) {
      CHECK(frame.image.type() == CV_8UC1);
      CHECK(frame.stamp.ns() > last_ns);
      last_ns = frame.stamp.ns();
      ++frames;
    }
    CHECK(frames == 8);
    CHECK(last_ns == Approx(7 * 50'000'000.0).margin(1e6));  // 20 frames/s
  }
  SECTION("nothing to play") {
    as::v4l2::SequenceCamera empty_glob({(folder / "*.jpg").string()});
    CHECK(empty_glob.configure() == DeviceStatus::fault);
    CHECK(empty_glob.last_error().find("no image files") != std::string::npos);
    as::v4l2::SequenceCamera missing({(folder / "missing.avi").string()});
    CHECK(missing.configure() == DeviceStatus::fault);
    as::v4l2::SequenceCamera not_video({(folder / "notes.txt").string()});
    CHECK(not_video.configure() == DeviceStatus::fault);
    as::v4l2::SequenceCamera bad_rate({folder.string(), 0.0});
    CHECK(bad_rate.configure() == DeviceStatus::invalid_argument);
  }
  fs::remove_all(folder);
}

TEST_CASE("Zoom calibration recovers known intrinsics from synthetic chessboard views at three zoom settings",
          "[v4l2][calibration]") {
  const as::v4l2::Chessboard board{{9, 6}, 0.03};
  const cv::Size image(640, 480);
  std::vector<as::v4l2::ZoomSettingCalibration> settings;
  const std::vector<std::pair<double, double>> zooms{{0, 500}, {150, 900}, {400, 1600}};  // motor position, fx
  for (const auto& [position, fx] : zooms) {
    const cv::Matx33d K(fx, 0, 322.5, 0, fx * 1.002, 241.0, 0, 0, 1);
    std::vector<cv::Mat> views;
    // The board about half the image wide: distance proportional to the focal length.
    const double z = fx * 0.3 / 320.0;
    for (const auto& [rx, ry] : std::vector<std::pair<double, double>>{
             {0.0, 0.0}, {0.35, 0.0}, {-0.35, 0.0}, {0.0, 0.35}, {0.0, -0.35}, {0.25, 0.25}, {-0.25, 0.3}}) {
      views.push_back(render_board(K, image, board, rx, ry, z));
    }
    views.push_back(cv::Mat(image, CV_8U, cv::Scalar(128)));  // a view without the board: skipped
    const auto setting = as::v4l2::calibrate_zoom_setting(position, views, board);
    INFO("fx " << fx << ": got " << setting.intrinsics.fx << ", rms " << setting.rms_px);
    CHECK(setting.views_used == 7);
    CHECK(setting.views_given == 8);
    CHECK(setting.rms_px < 0.1);
    CHECK(std::fabs(setting.intrinsics.fx / fx - 1.0) < 0.005);
    CHECK(std::fabs(setting.intrinsics.fy / (fx * 1.002) - 1.0) < 0.005);
    // The principal point is the worst-conditioned parameter, and more so the narrower the
    // field of view: within 0.5 % of the focal length (2.5 px wide, 8 px at the long end).
    CHECK(std::fabs(setting.intrinsics.cx - 322.5) < 0.005 * fx);
    CHECK(std::fabs(setting.intrinsics.cy - 241.0) < 0.005 * fx);
    settings.push_back(setting);
  }
  std::reverse(settings.begin(), settings.end());  // any order
  const auto lens = as::v4l2::zoom_lens_model(settings, 0.4);
  CHECK(lens.min_position() == 0);
  CHECK(lens.max_position() == 400);
  CHECK(lens.intrinsics(150).fx == Approx(settings[1].intrinsics.fx));
  CHECK(lens.sigma_px(150) == Approx(0.4));

  // Focal lengths that do not grow with the motor position are refused.
  std::swap(settings[0].motor_position, settings[2].motor_position);
  CHECK_THROWS_AS(as::v4l2::zoom_lens_model(settings), as::core::InvalidArgument);
  CHECK_THROWS_AS(as::v4l2::zoom_lens_model({settings[0]}), as::core::InvalidArgument);
}

TEST_CASE("Zoom calibration refuses too few views, mixed sizes and empty views", "[v4l2][calibration]") {
  const as::v4l2::Chessboard board;
  const cv::Mat blank(480, 640, CV_8U, cv::Scalar(128));
  CHECK_THROWS_WITH(as::v4l2::calibrate_zoom_setting(0, {blank, blank, blank}, board),
                    Catch::Contains("must be at least 3"));
  CHECK_THROWS_AS(as::v4l2::calibrate_zoom_setting(0, {blank, cv::Mat(100, 100, CV_8U)}, board),
                  as::core::InvalidArgument);
  CHECK_THROWS_AS(as::v4l2::calibrate_zoom_setting(0, {cv::Mat()}, board), as::core::InvalidArgument);
  std::vector<cv::Point2f> corners;
  CHECK_FALSE(as::v4l2::find_chessboard(cv::Mat(), board, corners));
}
