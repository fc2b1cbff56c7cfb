// One pose classification of a 128x128 region against 20 objects x 36 training poses (issue #7:
// <= 5 ms on one core), on COIL-20 when the shared data is found (generated turntable objects
// otherwise; the output says which). Peer, on the same views: the parametric eigenspace.
#include <benchmark/benchmark.h>

#include <string>

#include <opencv2/imgcodecs.hpp>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/classify/parametric_eigenspace.hpp"
#include "support/turntable.hpp"

namespace as = activesense;

namespace {

struct Views {
  std::vector<as::classify::TrainingView> train;
  std::vector<cv::Mat> test;
  bool real = false;
};

const Views& views() {
  static const Views v = [] {
    Views out;
    const std::string folder = std::string(ACTIVESENSE_DATA_DIR) + "/coil20";
    out.real = !cv::imread(folder + "/obj1__0.png", cv::IMREAD_GRAYSCALE).empty();
    for (int object = 1; object <= 20; ++object) {
      for (int deg = 0; deg < 360; deg += 5) {
        cv::Mat image =
            out.real ? cv::imread(folder + "/obj" + std::to_string(object) + "__" + std::to_string(deg) + ".png",
                                  cv::IMREAD_GRAYSCALE)
                     : as::test::turntable_view({unsigned(object), 360.0}, as::core::deg_to_rad(double(deg)));
        if (deg % 10 == 0) {
          out.train.push_back({image, object, as::core::deg_to_rad(double(deg)), {}});
        } else {
          out.test.push_back(image);
        }
      }
    }
    return out;
  }();
  return v;
}

template <typename Classifier>
void classify_all(benchmark::State& state, Classifier& classifier) {
  const auto& v = views();
  classifier.train(v.train);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(classifier.classify(v.test[i++ % v.test.size()]));
  }
  state.SetLabel(v.real ? "COIL-20" : "generated turntable objects (no shared data)");
}

}  // namespace

void BM_Classify_Coil20(benchmark::State& state) {
  as::classify::WaveletPoseClassifier classifier;
  classify_all(state, classifier);
}
BENCHMARK(BM_Classify_Coil20)->Unit(benchmark::kMillisecond);

void BM_Peer_Eigenspace_Coil20(benchmark::State& state) {
  activesense::classify::ParametricEigenspace classifier;
  classify_all(state, classifier);
}
BENCHMARK(BM_Peer_Eigenspace_Coil20)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
