// The wavelet classifier's model file (classify/wavelet_classifier.hpp): only ParseError leaves
// load(); a model that loads has its classes in increasing order, and classifies a region to a
// ranked answer with finite scores, confidences in [0, 1] and poses in [0, 2 pi].
#include <cmath>

#include <opencv2/core.hpp>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/core/angles.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace as = activesense;
  const std::string file = as::fuzz::write_input("model.yml", data, size);
  as::classify::WaveletPoseClassifier classifier;
  if (!as::fuzz::loads([&] { classifier.load(file); })) {
    ACTIVESENSE_FUZZ_REQUIRE(classifier.empty());
    return 0;
  }
  const auto classes = classifier.classes();
  ACTIVESENSE_FUZZ_REQUIRE(!classes.empty());
  for (std::size_t i = 1; i < classes.size(); ++i) ACTIVESENSE_FUZZ_REQUIRE(classes[i - 1] < classes[i]);
  const cv::Size region = classifier.region_size();
  if (region.width > 256) return 0;  // a large region classifies slowly; its loading was checked
  cv::Mat image(region, CV_8U);
  cv::randu(image, 0, 256);
  const auto result = classifier.classify(image);
  ACTIVESENSE_FUZZ_REQUIRE(result.ok());
  ACTIVESENSE_FUZZ_REQUIRE(!result.hypotheses.empty());
  for (std::size_t i = 0; i < result.hypotheses.size(); ++i) {
    const auto& h = result.hypotheses[i];
    ACTIVESENSE_FUZZ_REQUIRE(std::isfinite(h.score));
    ACTIVESENSE_FUZZ_REQUIRE(h.confidence >= 0.0 && h.confidence <= 1.0);
    ACTIVESENSE_FUZZ_REQUIRE(h.pose_rad >= 0.0 && h.pose_rad <= as::core::two_pi<double>);
    if (i > 0) ACTIVESENSE_FUZZ_REQUIRE(result.hypotheses[i - 1].score >= h.score);
  }
  return 0;
}
