// Real data: ../shared/data/visp-mire2 (a real camera over a planar target, 200 frames) and
// ../shared/data/otb-crossing (a walking pedestrian with ground-truth boxes). Registered only
// when the data is found.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/vision/hierarchical_tracker.hpp"

using activesense::vision::HierarchicalTracker;
using activesense::vision::TrackerParameters;

TEST_CASE("visp-mire2: the target's disk is tracked over all 200 frames", "[vision][data]") {
  const std::string dir = std::string(ACTIVESENSE_DATA_DIR) + "/visp-mire2/";
  const auto frame = [&](int i) {
    char name[32];
    std::snprintf(name, sizeof name, "image.%04d.pgm", i);
    return cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
  };
  TrackerParameters p;
  p.search_margin_px = 32;
  HierarchicalTracker tracker(p);
  const cv::Mat first = frame(1);
  REQUIRE(!first.empty());
  // The white disk in the middle of the black square, with its dark surround: 64 x 64 at (128, 181).
  REQUIRE(tracker.initialise(first, cv::Rect2d(128, 181, 64, 64)));
  int tracked = 0;
  double min_zncc = 1.0;
  for (int i = 2; i <= 200; ++i) {
    const cv::Mat image = frame(i);
    REQUIRE(!image.empty());
    const auto r = tracker.track(image);
    INFO("frame " << i << ": " << to_string(r.status) << ", zncc " << r.zncc << " at " << r.position.transpose());
    REQUIRE(r.tracking());
    min_zncc = std::min(min_zncc, double(r.zncc));
    ++tracked;
  }
  INFO("tracked " << tracked << " frames, lowest ZNCC " << min_zncc << ", final position "
                  << tracker.position().transpose() << ", scale " << tracker.scale());
  CHECK(tracked == 199);
  // In the last frame the disk is at about (175, 165) (read off the image).
  CHECK(std::abs(tracker.position().x() - 175.0) < 10.0);
  CHECK(std::abs(tracker.position().y() - 165.0) < 10.0);
}

TEST_CASE("otb-crossing: how long a translation + scale template follows the pedestrian", "[vision][data]") {
  const std::string dir = std::string(ACTIVESENSE_DATA_DIR) + "/otb-crossing/";
  std::ifstream truth_file(dir + "groundtruth_rect.txt");
  REQUIRE(truth_file.good());
  std::vector<cv::Rect2d> truth;
  for (std::string line; std::getline(truth_file, line);) {
    double x, y, w, h;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &x, &y, &w, &h) == 4) truth.emplace_back(x - 1, y - 1, w, h);
  }
  REQUIRE(truth.size() == 120);
  const auto frame = [&](int i) {
    char name[32];
    std::snprintf(name, sizeof name, "img/%04d.jpg", i);
    return cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
  };
  TrackerParameters p;
  p.levels = 2;
  p.min_zncc = 0.5f;
  HierarchicalTracker tracker(p);
  REQUIRE(tracker.initialise(frame(1), truth[0]));
  // Followed: tracking, and the centre within half the box width of the ground truth's.
  int followed = 0;
  for (int i = 2; i <= 120; ++i) {
    const auto r = tracker.track(frame(i));
    const cv::Rect2d& t = truth[std::size_t(i - 1)];
    const double dx = r.position.x() - (t.x + (t.width - 1) / 2), dy = r.position.y() - (t.y + (t.height - 1) / 2);
    if (!r.tracking() || std::abs(dx) > t.width / 2 || std::abs(dy) > t.height / 2) break;
    ++followed;
  }
  // A report, not a target: a rigid template of a walking person degrades as the legs move.
  std::printf("otb-crossing: followed %d of 119 frames\n", followed);
  CHECK(followed >= 1);
}
