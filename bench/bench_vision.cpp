// vision/ microbenchmarks: one frame of the 3-level tracker on real frames of visp-mire2 held in
// memory (synthetic frames when the data is absent; the output's context says which), and the
// OpenCV peers on the same frames, template and region in the same binary: pyramidal
// Lucas-Kanade on the template's points, and ECC (translation) on the region.
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "activesense/vision/hierarchical_tracker.hpp"

namespace {

struct Frames {
  std::vector<cv::Mat> images;  // CV_8UC1
  cv::Point2d centre;           // of the region in the first frame
  std::string source;
};

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    const std::string dir = std::string(ACTIVESENSE_DATA_DIR) + "/visp-mire2/";
    for (int i = 1; i <= 200 && !std::string(ACTIVESENSE_DATA_DIR).empty(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "image.%04d.pgm", i);
      cv::Mat image = cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
      if (image.empty()) break;
      out.images.push_back(image);
    }
    if (out.images.size() == 200) {
      out.centre = {160.0, 181.0};  // the top edge of the target's disk
      out.source = "visp-mire2 (real)";
      return out;
    }
    out.images.clear();
    cv::Mat texture(288, 384, CV_8U);
    cv::randu(texture, 0, 255);
    cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.0);
    for (int i = 0; i < 200; ++i) {
      cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 0.3 * i, 0, 1, -0.2 * i), moved;
      cv::warpAffine(texture, moved, m, texture.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
      out.images.push_back(moved);
    }
    out.centre = {160.0, 150.0};
    out.source = "synthetic (no data found)";
    return out;
  }();
  return f;
}

cv::Rect2d region(int size) {
  const auto& f = frames();
  return {f.centre.x - (size - 1) / 2.0, f.centre.y - (size - 1) / 2.0, double(size), double(size)};
}

void BM_Tracker_Track(benchmark::State& state) {
  const auto& f = frames();
  state.SetLabel(f.source);
  activesense::vision::HierarchicalTracker tracker;
  tracker.initialise(f.images[0], region(int(state.range(0))));
  std::size_t i = 1;
  for (auto _ : state) {
    if (i == f.images.size()) {
      state.PauseTiming();
      tracker.initialise(f.images[0], region(int(state.range(0))));
      i = 1;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(tracker.track(f.images[i++]));
  }
}

void BM_Tracker_Init(benchmark::State& state) {
  const auto& f = frames();
  state.SetLabel(f.source);
  activesense::vision::HierarchicalTracker tracker;
  for (auto _ : state) benchmark::DoNotOptimize(tracker.initialise(f.images[0], region(int(state.range(0)))));
}

// Lucas-Kanade, 3 pyramid levels, on the template's pixel grid (every 4th pixel), frame to frame.
void BM_Peer_OpenCV_PyrLK(benchmark::State& state) {
  const auto& f = frames();
  state.SetLabel(f.source);
  const int size = int(state.range(0));
  std::vector<cv::Point2f> points, next;
  std::vector<unsigned char> status;
  std::vector<float> error;
  const cv::Rect2d r = region(size);
  std::size_t i = 1;
  const auto reset = [&] {
    points.clear();
    for (int y = 0; y < size; y += 4)
      for (int x = 0; x < size; x += 4) points.emplace_back(float(r.x + x), float(r.y + y));
  };
  reset();
  for (auto _ : state) {
    if (i == f.images.size()) {
      i = 1;
      reset();
    }
    cv::calcOpticalFlowPyrLK(f.images[i - 1], f.images[i], points, next, status, error, cv::Size(21, 21), 2);
    points.swap(next);
    ++i;
  }
}

// ECC alignment (translation) of the region's template against the next frame's region.
void BM_Peer_OpenCV_ECC(benchmark::State& state) {
  const auto& f = frames();
  state.SetLabel(f.source);
  const int size = int(state.range(0));
  const cv::Rect r(int(region(size).x), int(region(size).y), size, size);
  cv::Mat templ;
  f.images[0](r).convertTo(templ, CV_32F);
  std::size_t i = 1;
  for (auto _ : state) {
    if (i == f.images.size()) i = 1;
    cv::Mat input;
    f.images[i++](r).convertTo(input, CV_32F);
    cv::Mat warp = cv::Mat::eye(2, 3, CV_32F);
    try {
      cv::findTransformECC(templ, input, warp, cv::MOTION_TRANSLATION,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-3), cv::noArray(), 1);
    } catch (const cv::Exception&) {
      // ECC throws when it does not converge; the time is still counted.
    }
    benchmark::DoNotOptimize(warp.data);
  }
}

}  // namespace

BENCHMARK(BM_Tracker_Track)->Arg(32)->Arg(64);
BENCHMARK(BM_Tracker_Init)->Arg(32);
BENCHMARK(BM_Peer_OpenCV_PyrLK)->Arg(32);
BENCHMARK(BM_Peer_OpenCV_ECC)->Arg(32);

BENCHMARK_MAIN();
