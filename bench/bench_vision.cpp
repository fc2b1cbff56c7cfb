// vision/ microbenchmarks: one frame of the 3-level tracker on real frames of visp-mire2 held in
// memory (synthetic frames when the data is absent; the label says which), and its peers on the
// same frames, template and levels in the same binary: ViSP's SSD inverse-compositional
// template tracker with 3 pyramid levels (with our translation + scale warp, and with ViSP's
// scale-rotation-translation warp; built when ViSP is found), pyramidal Lucas-Kanade on the
// template's points, and ECC (translation) on a window around the region.
//
// The BM_Synthetic_* rows run the same trackers on a rendered sequence with exact ground truth
// (Klimt.pgm moved 2 px per frame in random directions, scale drifting by 4 %) and report the
// accuracy as counters: err_px, the mean position error of the frames tracked, and lost, the
// fraction of frames reported lost or more than 2 px off.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "activesense/vision/hierarchical_tracker.hpp"
#include "support/synthetic_frames.hpp"

#ifdef ACTIVESENSE_HAVE_VISP
#include <visp3/core/vpImageConvert.h>
#include <visp3/tt/vpTemplateTrackerSSDInverseCompositional.h>
#include <visp3/tt/vpTemplateTrackerWarpSRT.h>

#include "visp_translation_scale_warp.hpp"
#endif

namespace {

struct Frames {
  std::vector<cv::Mat> images;       // CV_8UC1
  cv::Point2d centre;                // of the region in the first frame
  std::string source;
  std::vector<cv::Point2d> truth;    // the region's centre in each frame (synthetic only)
  std::vector<double> truth_scale;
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
      out.centre = {200.0, 181.0};  // tracked over all 200 frames at 32x32 and 64x64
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

// 200 frames 384 x 288 with exact ground truth: the texture's point `centre` moves 2 px per frame
// in random directions (kept within 60 px of the image centre) while the scale about it drifts
// from 1 to 1.04.
const Frames& synthetic_frames() {
  static const Frames f = [] {
    Frames out;
    const cv::Mat texture = activesense::test::texture();
    out.centre = {192.0, 144.0};
    std::mt19937 random(5);
    std::uniform_real_distribution<double> direction(0.0, 2.0 * 3.14159265358979);
    cv::Point2d shift(0, 0);
    for (int i = 0; i < 200; ++i) {
      const double scale = 1.0 + 0.04 * i / 199.0;
      cv::Mat rendered, image;
      rendered = activesense::test::render(texture, {400.0, 300.0}, out.centre + shift - cv::Point2d(400.0, 300.0),
                                           scale, cv::Size(384, 288));
      rendered.convertTo(image, CV_8U);
      out.images.push_back(image);
      out.truth.push_back(out.centre + shift);
      out.truth_scale.push_back(scale);
      cv::Point2d step(2.0 * std::cos(direction(random)), 2.0 * std::sin(direction(random)));
      if (std::hypot(shift.x + step.x, shift.y + step.y) > 60.0) step = -step;
      shift += step;
    }
    const std::string klimt = std::string(ACTIVESENSE_DATA_DIR) + "/Klimt.pgm";
    out.source = !std::string(ACTIVESENSE_DATA_DIR).empty() && !cv::imread(klimt, cv::IMREAD_GRAYSCALE).empty()
                     ? "synthetic (Klimt.pgm)"
                     : "synthetic (procedural texture)";
    return out;
  }();
  return f;
}

cv::Rect2d region(const Frames& f, int size) {
  return {f.centre.x - (size - 1) / 2.0, f.centre.y - (size - 1) / 2.0, double(size), double(size)};
}

// One tracker's answer for one frame.
struct Estimate {
  cv::Point2d centre;
  bool lost = false;
};

// Tracks through the sequence, one frame per iteration, re-initialising (untimed) at its end;
// on sequences with ground truth, the accuracy counters.
template <class Tracker>
void run_sequence(benchmark::State& state, const Frames& f, Tracker& tracker) {
  state.SetLabel(f.source);
  const int size = int(state.range(0));
  tracker.initialise(f, size);
  std::size_t i = 1;
  double error_sum = 0.0;
  long tracked = 0, lost = 0;
  for (auto _ : state) {
    if (i == f.images.size()) {
      state.PauseTiming();
      tracker.initialise(f, size);
      i = 1;
      state.ResumeTiming();
    }
    const Estimate e = tracker.track(f, i);
    if (!f.truth.empty()) {
      const double error = std::hypot(e.centre.x - f.truth[i].x, e.centre.y - f.truth[i].y);
      if (e.lost || !(error <= 2.0)) {
        ++lost;
      } else {
        error_sum += error;
        ++tracked;
      }
    }
    ++i;
  }
  if (!f.truth.empty()) {
    state.counters["err_px"] = tracked > 0 ? error_sum / double(tracked) : NAN;
    state.counters["lost"] = double(lost) / double(std::max(1L, tracked + lost));
  }
}

// A sequence's frames converted once (outside the timing) by `convert`, one cache per call site;
// std::map keeps the returned vectors in place as other sequences are added.
template <class Image, class Convert>
const std::vector<Image>& converted_frames(const Frames& f, Convert convert) {
  static std::map<const Frames*, std::vector<Image>> cache;
  const auto [entry, inserted] = cache.try_emplace(&f);
  if (inserted) {
    for (const cv::Mat& image : f.images) entry->second.push_back(convert(image));
  }
  return entry->second;
}

// The library's tracker, 3 levels (the default parameters).
struct Ours {
  activesense::vision::HierarchicalTracker tracker;
  void initialise(const Frames& f, int size) { tracker.initialise(f.images[0], region(f, size)); }
  Estimate track(const Frames& f, std::size_t i) {
    const auto r = tracker.track(f.images[i]);
    return {{r.position.x(), r.position.y()}, !r.tracking()};
  }
};

// Lucas-Kanade, 3 pyramid levels, on the template's pixel grid (every 4th pixel), frame to frame;
// the region's centre moves with the mean of the points tracked.
struct PyrLK {
  std::vector<cv::Point2f> points, next;
  std::vector<unsigned char> status;
  std::vector<float> error;
  cv::Point2d offset;  // centre minus the points' mean
  void initialise(const Frames& f, int size) {
    const cv::Rect2d r = region(f, size);
    points.clear();
    for (int y = 0; y < size; y += 4)
      for (int x = 0; x < size; x += 4) points.emplace_back(float(r.x + x), float(r.y + y));
    offset = f.centre - mean(points, nullptr);
  }
  static cv::Point2d mean(const std::vector<cv::Point2f>& p, const std::vector<unsigned char>* ok) {
    cv::Point2d sum(0, 0);
    int n = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (ok && !(*ok)[k]) continue;
      sum += cv::Point2d(p[k]);
      ++n;
    }
    return n > 0 ? sum / n : cv::Point2d(NAN, NAN);
  }
  Estimate track(const Frames& f, std::size_t i) {
    cv::calcOpticalFlowPyrLK(f.images[i - 1], f.images[i], points, next, status, error, cv::Size(21, 21), 2);
    points.swap(next);
    const long good = std::count(status.begin(), status.end(), 1);
    return {mean(points, &status) + offset, 2 * good < long(status.size())};
  }
};

// ECC (translation) of the first frame's region against a window 16 px larger on each side
// around the previous estimate (frames converted to float once, outside the timing).
struct Ecc {
  static const std::vector<cv::Mat>& float_frames(const Frames& f) {
    return converted_frames<cv::Mat>(f, [](const cv::Mat& image) {
      cv::Mat converted;
      image.convertTo(converted, CV_32F);
      return converted;
    });
  }
  cv::Mat templ;
  cv::Point2d top_left;
  int size = 0;
  void initialise(const Frames& f, int template_size) {
    size = template_size;
    const cv::Rect2d r = region(f, size);
    top_left = {std::round(r.x), std::round(r.y)};
    float_frames(f)[0](cv::Rect(int(top_left.x), int(top_left.y), size, size)).copyTo(templ);
  }
  Estimate track(const Frames& f, std::size_t i) {
    const cv::Mat& image = float_frames(f)[i];
    const int margin = 16;
    const cv::Rect window = cv::Rect(int(std::floor(top_left.x)) - margin, int(std::floor(top_left.y)) - margin,
                                     size + 2 * margin, size + 2 * margin) &
                            cv::Rect(0, 0, image.cols, image.rows);
    cv::Mat warp = (cv::Mat_<float>(2, 3) << 1, 0, float(top_left.x - window.x), 0, 1, float(top_left.y - window.y));
    bool lost = false;
    try {
      cv::findTransformECC(templ, image(window), warp, cv::MOTION_TRANSLATION,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-3), cv::noArray(),
                           1);
      top_left = {window.x + warp.at<float>(0, 2), window.y + warp.at<float>(1, 2)};
    } catch (const cv::Exception&) {
      lost = true;  // ECC throws when it does not converge; the time is still counted
    }
    return {top_left + cv::Point2d((size - 1) / 2.0, (size - 1) / 2.0), lost};
  }
};

#ifdef ACTIVESENSE_HAVE_VISP
// ViSP's SSD inverse-compositional template tracker, 3 pyramid levels down to full resolution,
// on the template's two triangles; frames converted to vpImage once, outside the timing.
template <class Warp>
struct VispSsd {
  static const std::vector<vpImage<unsigned char>>& visp_frames(const Frames& f) {
    return converted_frames<vpImage<unsigned char>>(f, [](const cv::Mat& image) {
      vpImage<unsigned char> converted;
      vpImageConvert::convert(image, converted);
      return converted;
    });
  }
  Warp warp;
  std::unique_ptr<vpTemplateTrackerSSDInverseCompositional> tracker;
  vpColVector centre{2}, moved{2};
  void initialise(const Frames& f, int size) {
    tracker = std::make_unique<vpTemplateTrackerSSDInverseCompositional>(&warp);
    tracker->setSampling(1, 1);
    tracker->setIterationMax(20);
    tracker->setPyramidal(3, 0);
    const cv::Rect2d r = region(f, size);
    const vpImagePoint tl(r.y, r.x), tr(r.y, r.x + size - 1), br(r.y + size - 1, r.x + size - 1),
        bl(r.y + size - 1, r.x);
    tracker->initFromPoints(visp_frames(f)[0], {tl, tr, br, tl, br, bl}, false);
    centre[0] = f.centre.x;
    centre[1] = f.centre.y;
  }
  Estimate track(const Frames& f, std::size_t i) {
    try {
      tracker->track(visp_frames(f)[i]);
    } catch (const vpException&) {
      return {{NAN, NAN}, true};
    }
    warp.warpX(centre, moved, tracker->getp());
    return {{moved[0], moved[1]}, false};
  }
};
#endif

// One tracker through one sequence (registered under the names the docs quote, in main()).
template <class Tracker, const Frames& (*sequence)()>
void track_sequence(benchmark::State& state) {
  Tracker tracker;
  run_sequence(state, sequence(), tracker);
}

void BM_Tracker_Init(benchmark::State& state) {
  const auto& f = frames();
  state.SetLabel(f.source);
  activesense::vision::HierarchicalTracker tracker;
  for (auto _ : state) benchmark::DoNotOptimize(tracker.initialise(f.images[0], region(f, int(state.range(0)))));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  using benchmark::RegisterBenchmark;
  RegisterBenchmark("BM_Tracker_Track", track_sequence<Ours, frames>)->Arg(32)->Arg(64);
  RegisterBenchmark("BM_Tracker_Init", BM_Tracker_Init)->Arg(32);
#ifdef ACTIVESENSE_HAVE_VISP
  RegisterBenchmark("BM_Peer_ViSP_SSDInverseCompositional_Pyr3",
                    track_sequence<VispSsd<activesense::bench::VispTranslationScaleWarp>, frames>)->Arg(32);
  RegisterBenchmark("BM_Peer_ViSP_SSDInverseCompositional_SRT_Pyr3", track_sequence<VispSsd<vpTemplateTrackerWarpSRT>, frames>)
      ->Arg(32);
#endif
  RegisterBenchmark("BM_Peer_OpenCV_PyrLK", track_sequence<PyrLK, frames>)->Arg(32);
  RegisterBenchmark("BM_Peer_OpenCV_ECC", track_sequence<Ecc, frames>)->Arg(32);
  RegisterBenchmark("BM_Synthetic_Tracker_Track", track_sequence<Ours, synthetic_frames>)->Arg(32)->Arg(64);
#ifdef ACTIVESENSE_HAVE_VISP
  RegisterBenchmark("BM_Synthetic_Peer_ViSP_SSDInverseCompositional_Pyr3",
                    track_sequence<VispSsd<activesense::bench::VispTranslationScaleWarp>, synthetic_frames>)
      ->Arg(32);
  RegisterBenchmark("BM_Synthetic_Peer_ViSP_SSDInverseCompositional_SRT_Pyr3",
                    track_sequence<VispSsd<vpTemplateTrackerWarpSRT>, synthetic_frames>)
      ->Arg(32);
#endif
  RegisterBenchmark("BM_Synthetic_Peer_OpenCV_PyrLK", track_sequence<PyrLK, synthetic_frames>)->Arg(32);
  RegisterBenchmark("BM_Synthetic_Peer_OpenCV_ECC", track_sequence<Ecc, synthetic_frames>)->Arg(32);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
