#include "activesense/vision/hierarchical_tracker.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <string>

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/synthetic_frames.hpp"

using activesense::vision::HierarchicalTracker;
using activesense::vision::TrackerParameters;
using activesense::vision::TrackStatus;

// Counting allocator for this test executable: every operator new increments the counter.
// AddressSanitizer replaces the allocator itself, so the sanitizer build leaves it out (and the
// allocation test with it); the Release build runs it. (__SANITIZE_ADDRESS__ is g++'s,
// __has_feature(address_sanitizer) clang's.)
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ACTIVESENSE_ADDRESS_SANITIZER 1
#endif
#endif
#if !defined(__SANITIZE_ADDRESS__) && !defined(ACTIVESENSE_ADDRESS_SANITIZER)
#define ACTIVESENSE_COUNT_ALLOCATIONS 1
namespace {
std::atomic<long> allocations{0};
}
void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace {

const cv::Point2d anchor(320.0, 240.0);

struct SequenceError {
  double mean_position_px = 0.0;
  double max_position_px = 0.0;
  double mean_scale = 0.0;  // relative
  int lost_at = -1;         // frame index of the first loss, -1 when never
  TrackStatus lost_status = TrackStatus::tracking;
};

// A sequence of `frames` with per-frame translation steps of exactly `step_px` in a random
// direction (turning back at the image's sides), slow scale drift, optional noise and gain/bias
// ramps; the tracker starts on the anchor region.
SequenceError run_sequence(int template_px, int levels, double step_px, int frames, bool gain_bias_change,
                           bool compensate, double noise_sd = 0.0, std::uint64_t seed = 1,
                           int coarse_search_px = TrackerParameters{}.coarse_search_px) {
  const cv::Mat tex = activesense::test::texture();
  const cv::Size size(640, 480);
  TrackerParameters p;
  p.levels = levels;
  p.coarse_search_px = coarse_search_px;
  p.region.gain_bias = compensate;
  p.search_margin_px = int(std::ceil(step_px)) + 8;
  HierarchicalTracker tracker(p);
  const cv::Mat first = activesense::test::render(tex, anchor, {0, 0}, 1.0, size);
  const double half = template_px / 2.0;
  REQUIRE(tracker.initialise(first, cv::Rect2d(anchor.x - half + 0.5, anchor.y - half + 0.5, template_px, template_px)));
  INFO("template centre " << tracker.position().transpose());
  REQUIRE(tracker.position().x() == Approx(anchor.x));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> direction(0.0, 6.283185307179586);
  std::normal_distribution<double> noise(0.0, noise_sd);
  cv::Point2d shift(0, 0);
  double scale = 1.0;
  SequenceError e;
  int counted = 0;
  for (int f = 1; f <= frames; ++f) {
    const double angle = direction(rng);
    cv::Point2d next = shift + step_px * cv::Point2d(std::cos(angle), std::sin(angle));
    if (std::abs(next.x) > 150.0 || std::abs(next.y) > 100.0) next = shift - step_px * cv::Point2d(std::cos(angle), std::sin(angle));
    shift = next;
    scale *= 1.0 + 0.004 * std::sin(0.3 * f);
    const double t = double(f) / frames;
    const double gain = gain_bias_change ? 1.0 + 0.3 * std::sin(6.28 * t) : 1.0;
    const double bias = gain_bias_change ? 25.0 * std::cos(6.28 * t) : 0.0;
    cv::Mat frame = activesense::test::render(tex, anchor, shift, scale, size, gain, bias);
    if (noise_sd > 0.0) {
      for (int r = 0; r < frame.rows; ++r)
        for (int c = 0; c < frame.cols; ++c) frame.at<float>(r, c) += float(noise(rng));
    }
    const auto result = tracker.track(frame);
    if (!result.tracking()) {
      e.lost_at = f;
      e.lost_status = result.status;
      return e;
    }
    const double error = std::hypot(result.position.x() - (anchor.x + shift.x), result.position.y() - (anchor.y + shift.y));
    e.mean_position_px += error;
    e.max_position_px = std::max(e.max_position_px, error);
    e.mean_scale += std::abs(result.scale / scale - 1.0);
    ++counted;
  }
  e.mean_position_px /= counted;
  e.mean_scale /= counted;
  return e;
}

}  // namespace

TEST_CASE("tracker: sub-pixel accuracy on translation + scale sequences", "[vision][hierarchical_tracker]") {
  const auto e32 = run_sequence(32, 3, 4.0, 60, false, true);
  const auto e64 = run_sequence(64, 3, 4.0, 60, false, true);
  INFO("32x32: mean " << e32.mean_position_px << " px, max " << e32.max_position_px << " px, scale "
                      << e32.mean_scale * 100 << " %, lost at " << e32.lost_at);
  INFO("64x64: mean " << e64.mean_position_px << " px, max " << e64.max_position_px << " px, scale "
                      << e64.mean_scale * 100 << " %, lost at " << e64.lost_at);
  CHECK(e32.lost_at == -1);
  CHECK(e64.lost_at == -1);
  CHECK(e32.mean_position_px <= 0.02);
  CHECK(e64.mean_position_px <= 0.01);
  CHECK(e32.mean_scale <= 5e-4);
  CHECK(e64.mean_scale <= 5e-4);
}

// Three levels with the coarse search (radius 4 coarse pixels, run when the coarsest level's
// iterations end below ZNCC 0.9) follow 15 px per frame; without the search they lose the target
// at 12 px; a single level, search included, loses it at 15 px.
TEST_CASE("tracker: three levels follow 15 px per frame where one level loses the target",
          "[vision][hierarchical_tracker]") {
  const auto three = run_sequence(32, 3, 15.0, 30, false, true);
  const auto one = run_sequence(32, 1, 15.0, 30, false, true);
  INFO("3 levels: lost at " << three.lost_at << " (" << to_string(three.lost_status) << "), mean error " << three.mean_position_px << " px; 1 level: lost at "
                            << one.lost_at << ", mean error " << one.mean_position_px);
  CHECK(three.lost_at == -1);
  CHECK(three.mean_position_px < 0.05);
  CHECK((one.lost_at != -1 || one.mean_position_px > 1.0));
  const auto without_search = run_sequence(32, 3, 15.0, 30, false, true, 0.0, 1, 0);
  INFO("3 levels without the coarse search: lost at " << without_search.lost_at);
  CHECK(without_search.lost_at != -1);
}

TEST_CASE("tracker: gain 0.7-1.3 and bias +-25 are tracked with compensation, not without",
          "[vision][hierarchical_tracker]") {
  const auto with = run_sequence(32, 3, 3.0, 60, true, true, 1.0);
  const auto without = run_sequence(32, 3, 3.0, 60, true, false, 1.0);
  INFO("with compensation: lost at " << with.lost_at << ", mean error " << with.mean_position_px
                                     << " px; without: lost at " << without.lost_at << ", mean error "
                                     << without.mean_position_px);
  CHECK(with.lost_at == -1);
  CHECK(with.mean_position_px < 0.1);
  CHECK((without.lost_at != -1 || without.mean_position_px > 0.5));
}

TEST_CASE("tracker: an occluder and the image border give a loss status, no NaN", "[vision][hierarchical_tracker]") {
  const cv::Mat tex = activesense::test::texture();
  const cv::Size size(640, 480);
  HierarchicalTracker tracker;
  REQUIRE(tracker.initialise(activesense::test::render(tex, anchor, {0, 0}, 1.0, size), cv::Rect2d(304.5, 224.5, 32, 32)));
  // A flat occluder slides over the target from the left, 4 px per frame.
  int lost_at = -1;
  for (int f = 1; f <= 20 && lost_at < 0; ++f) {
    cv::Mat frame = activesense::test::render(tex, anchor, {0, 0}, 1.0, size);
    cv::rectangle(frame, cv::Rect(200, 200, 100 + 4 * f, 80), cv::Scalar(90.0), cv::FILLED);
    const auto r = tracker.track(frame);
    REQUIRE(r.position.allFinite());
    if (!r.tracking()) {
      lost_at = f;
      CHECK(r.status == TrackStatus::lost_low_correlation);
    }
  }
  INFO("lost at frame " << lost_at << " (the occluder reaches the template at frame 1, covers half of it at frame 5)");
  CHECK(lost_at >= 1);
  CHECK(lost_at <= 8);

  // The target leaves the image to the right, 10 px per frame.
  HierarchicalTracker leaving;
  REQUIRE(leaving.initialise(activesense::test::render(tex, anchor, {0, 0}, 1.0, size), cv::Rect2d(304.5, 224.5, 32, 32)));
  TrackStatus last = TrackStatus::tracking;
  int frames = 0;
  for (int f = 1; f <= 40 && last == TrackStatus::tracking; ++f, ++frames) {
    last = leaving.track(activesense::test::render(tex, anchor, {10.0 * f, 0}, 1.0, size)).status;
  }
  CHECK(last == TrackStatus::lost_out_of_image);
  CHECK(frames >= 29);  // the region's edge reaches x = 639.5 after 30 steps of 10 px
  CHECK(frames <= 32);
}

TEST_CASE("tracker: a 1.5x zoom between two frames is followed when the tracker is told",
          "[vision][hierarchical_tracker]") {
  const cv::Mat tex = activesense::test::texture();
  const cv::Size size(640, 480);
  TrackerParameters p;
  p.max_scale_capacity = 2.0f;
  HierarchicalTracker tracker(p);
  // The region sits 40 px right and 30 px below the principal point (319.5, 239.5).
  const cv::Point2d target(359.5, 269.5);
  REQUIRE(tracker.initialise(activesense::test::render(tex, target, {0, 0}, 1.0, size), cv::Rect2d(344.0, 254.0, 32, 32)));
  const cv::Point2d principal(319.5, 239.5);
  // Zooming by 1.5 about the principal point moves the target to principal + 1.5 (target - principal).
  const cv::Point2d zoomed = principal + 1.5 * (target - principal);
  tracker.notify_zoom(1.5, {principal.x, principal.y}, {principal.x, principal.y});
  const auto r = tracker.track(activesense::test::render(tex, target, zoomed - target, 1.5, size));
  REQUIRE(r.tracking());
  CHECK(r.position.x() == Approx(zoomed.x).margin(0.05));
  CHECK(r.position.y() == Approx(zoomed.y).margin(0.05));
  CHECK(r.scale == Approx(1.5).margin(1e-3));
}

#ifdef ACTIVESENSE_COUNT_ALLOCATIONS
TEST_CASE("tracker: tracking a frame allocates nothing", "[vision][hierarchical_tracker]") {
  const cv::Mat tex = activesense::test::texture();
  const cv::Size size(640, 480);
  cv::Mat frames[5];
  for (int f = 0; f < 5; ++f) frames[f] = activesense::test::render(tex, anchor, {1.5 * f, -0.5 * f}, 1.0 + 0.01 * f, size);
  for (auto robust : {activesense::vision::RobustLoss::none, activesense::vision::RobustLoss::huber}) {
    TrackerParameters p;
    p.region.robust = robust;
    HierarchicalTracker tracker(p);
    REQUIRE(tracker.initialise(frames[0], cv::Rect2d(304.5, 224.5, 32, 32)));
    const long before = allocations.load();
    for (int f = 1; f < 5; ++f) REQUIRE(tracker.track(frames[f]).tracking());
    CHECK(allocations.load() - before == 0);
  }
}
#endif

TEST_CASE("tracker: robust weighting keeps the target under a partial occlusion", "[vision][hierarchical_tracker]") {
  // A black bar over 10 of the 64 template columns (16 %), the target moved by (2.3, -1.1) px.
  // Measured on Klimt.pgm: plain least squares 8.9 px off (the coarse search follows the bar),
  // Huber 0.28 px, Tukey 0.21 px; on the procedural texture (no data): 5.8, 0.58 and 0.30 px.
  const cv::Mat tex = activesense::test::texture();
  const cv::Size size(640, 480);
  cv::Mat frame = activesense::test::render(tex, anchor, {2.3, -1.1}, 1.0, size);
  cv::rectangle(frame, cv::Rect(288, 200, 10, 90), cv::Scalar(0.0), cv::FILLED);
  const auto error_with = [&](activesense::vision::RobustLoss robust) {
    TrackerParameters p;
    p.region.robust = robust;
    p.min_zncc = 0.3f;
    HierarchicalTracker tracker(p);
    REQUIRE(tracker.initialise(activesense::test::render(tex, anchor, {0, 0}, 1.0, size), cv::Rect2d(288.5, 208.5, 64, 64)));
    const auto r = tracker.track(frame);
    REQUIRE(r.position.allFinite());
    if (robust != activesense::vision::RobustLoss::none) CHECK(r.inlier_ratio < 0.9f);
    return std::hypot(r.position.x() - anchor.x - 2.3, r.position.y() - anchor.y + 1.1);
  };
  const double plain = error_with(activesense::vision::RobustLoss::none);
  const double huber = error_with(activesense::vision::RobustLoss::huber);
  const double tukey = error_with(activesense::vision::RobustLoss::tukey);
  INFO("position error: plain " << plain << " px, Huber " << huber << " px, Tukey " << tukey << " px");
  CHECK(plain > 1.5);
  CHECK(huber < plain / 3.0);
  CHECK(tukey < plain / 3.0);
  CHECK(huber < 1.0);
  CHECK(tukey < 1.0);
}

TEST_CASE("tracker: bad input", "[vision][hierarchical_tracker]") {
  HierarchicalTracker tracker;
  CHECK(tracker.track(cv::Mat(100, 100, CV_8U)).status == TrackStatus::not_initialised);
  CHECK_FALSE(tracker.initialise(cv::Mat(), cv::Rect2d(0, 0, 10, 10)));
  CHECK_FALSE(tracker.initialise(cv::Mat(3, 3, CV_8U), cv::Rect2d(0, 0, 2, 2)));
  const cv::Mat tex = activesense::test::texture();
  cv::Mat gray;
  tex.convertTo(gray, CV_8U);
  CHECK_FALSE(tracker.initialise(gray, cv::Rect2d(-5, 10, 32, 32)));      // partly outside
  CHECK_FALSE(tracker.initialise(gray, cv::Rect2d(620, 10, 32, 32)));
  CHECK_FALSE(tracker.initialise(cv::Mat(100, 100, CV_8U, cv::Scalar(50)), cv::Rect2d(30, 30, 32, 32)));  // no texture
  REQUIRE(tracker.initialise(gray, cv::Rect2d(300, 200, 32, 32)));
  CHECK(tracker.track(cv::Mat()).status == TrackStatus::invalid_image);
  CHECK(tracker.track(cv::Mat(100, 100, CV_8UC3)).status == TrackStatus::invalid_image);
  tracker.set_prediction({std::nan(""), 3.0}, 1.0);  // ignored
  CHECK(tracker.position().allFinite());
  CHECK(tracker.track(gray).tracking());
  tracker.set_prediction({5000.0, 5000.0}, 1.0);
  CHECK(tracker.track(gray).status == TrackStatus::lost_out_of_image);
  TrackerParameters no_levels;
  no_levels.levels = 0;
  CHECK_THROWS_AS(HierarchicalTracker(no_levels), activesense::core::InvalidArgument);
  TrackerParameters wide_search;
  wide_search.coarse_search_px = 9;
  CHECK_THROWS_AS(HierarchicalTracker(wide_search), activesense::core::InvalidArgument);
  TrackerParameters no_coarse_stop;
  no_coarse_stop.region.coarse_stop_px = 0.0f;
  CHECK_THROWS_AS(HierarchicalTracker(no_coarse_stop), activesense::core::InvalidArgument);
}
