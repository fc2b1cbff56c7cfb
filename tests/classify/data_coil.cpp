// COIL-20 (real turntable images): trained every 10 degrees, tested on the 5-degree views
// between. Bounds: the targets (class accuracy >= 98 %, pose error p50 <= 3, p90 <= 10
// degrees over the objects that are not rotationally symmetric); measured on this data: 100 %,
// 0.46 / 1.78 degrees with the paper's features (docs/classify.md), and as accurate as the
// parametric eigenspace; the shading-normalised features (the default) within 0.5 degree of it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "activesense/classify/wavelet_classifier.hpp"
#include "activesense/classify/parametric_eigenspace.hpp"

namespace as = activesense;

namespace {

struct Split {
  std::vector<as::classify::TrainingView> train, test;
};

Split coil20() {
  Split s;
  const std::string folder = std::string(ACTIVESENSE_DATA_DIR) + "/coil20";
  for (int object = 1; object <= 20; ++object) {
    for (int deg = 0; deg < 360; deg += 5) {
      const std::string file = folder + "/obj" + std::to_string(object) + "__" + std::to_string(deg) + ".png";
      cv::Mat image = cv::imread(file, cv::IMREAD_GRAYSCALE);
      REQUIRE(!image.empty());
      (deg % 10 == 0 ? s.train : s.test).push_back({image, object, as::core::deg_to_rad(double(deg)), {}});
    }
  }
  return s;
}

struct Result {
  double accuracy;
  std::vector<double> errors;
};

Result evaluate(as::classify::PoseClassifier& classifier, const Split& s) {
  classifier.train(s.train);
  Result r{0.0, {}};
  // Objects 8, 12, 15, 16, 17 are reported rotationally symmetric by eval_pose's test.
  const std::vector<int> symmetric{8, 12, 15, 16, 17};
  for (const auto& v : s.test) {
    const auto c = classifier.classify(v.image);
    if (!c.ok() || c.best().object_class != v.object_class) continue;
    r.accuracy += 1.0 / double(s.test.size());
    if (std::find(symmetric.begin(), symmetric.end(), v.object_class) != symmetric.end()) continue;
    r.errors.push_back(std::abs(as::core::rad_to_deg(as::core::circular_difference(c.best().pose_rad, v.pose_rad))));
  }
  std::sort(r.errors.begin(), r.errors.end());
  return r;
}

double percentile(const std::vector<double>& sorted, double p) {
  return sorted[std::size_t(p / 100.0 * double(sorted.size() - 1))];
}

}  // namespace

TEST_CASE("coil-20: class accuracy and pose error reach the targets and the eigenspace peer") {
  const Split split = coil20();
  as::classify::WaveletClassifierParameters paper_features;
  paper_features.normalise_shading = false;
  as::classify::WaveletPoseClassifier paper(paper_features), normalised;
  activesense::classify::ParametricEigenspace eigenspace;
  const Result w = evaluate(paper, split), n = evaluate(normalised, split), e = evaluate(eigenspace, split);
  INFO("wavelet (the paper's features) accuracy " << w.accuracy << " p50 " << percentile(w.errors, 50) << " p90 "
                                                  << percentile(w.errors, 90));
  INFO("wavelet (shading-normalised) accuracy " << n.accuracy << " p50 " << percentile(n.errors, 50) << " p90 "
                                                << percentile(n.errors, 90));
  INFO("eigenspace accuracy " << e.accuracy << " p50 " << percentile(e.errors, 50) << " p90 " << percentile(e.errors, 90));
  for (const Result* r : {&w, &n}) {
    CHECK(r->accuracy >= 0.98);
    CHECK(percentile(r->errors, 50) <= 3.0);
    CHECK(percentile(r->errors, 90) <= 10.0);
    CHECK(r->accuracy >= e.accuracy);
  }
  // The paper's features, measured 1.78 vs 1.80 degrees at p90 and 0.46 vs 0.47 at p50: equal
  // within 0.1 degree.
  CHECK(percentile(w.errors, 90) <= percentile(e.errors, 90) + 0.1);
  CHECK(percentile(w.errors, 50) <= percentile(e.errors, 50) + 0.1);
  // The shading-normalised features give up some of the low-pass pattern under COIL's fixed
  // light (eval_pose: p90 2.22 against the paper's features' 1.85 and the eigenspace's 1.80
  // degrees): within 0.5 degree of the peer at p90 (deterministic: the data and training fixed).
  CHECK(percentile(n.errors, 90) <= percentile(e.errors, 90) + 0.5);
  CHECK(percentile(n.errors, 50) <= percentile(e.errors, 50) + 0.1);
}
