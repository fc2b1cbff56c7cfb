// COIL-20 (real turntable images): trained every 10 degrees, tested on the 5-degree views
// between. Bounds: the targets (class accuracy >= 98 %, pose error p50 <= 3, p90 <= 10
// degrees over the objects that are not rotationally symmetric); measured on this data: 100 %,
// 0.46 / 1.78 degrees with the paper's classifier (docs/classify.md), and as accurate as the
// parametric eigenspace; the shading-normalised features within 0.5 degree of it; then the test
// views as a robot has them (issue #19, item 7), where the default's alignment search counts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "activesense/classify/view_perturbation.hpp"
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
  as::classify::WaveletClassifierParameters paper_features, unaligned;
  paper_features.normalise_shading = false;
  paper_features.alignment = unaligned.alignment = as::classify::AlignmentSearch::none();
  as::classify::WaveletPoseClassifier paper(paper_features), normalised(unaligned), searching;
  activesense::classify::ParametricEigenspace eigenspace;
  const Result w = evaluate(paper, split), n = evaluate(normalised, split), d = evaluate(searching, split),
               e = evaluate(eigenspace, split);
  INFO("wavelet (the paper's) accuracy " << w.accuracy << " p50 " << percentile(w.errors, 50) << " p90 "
                                         << percentile(w.errors, 90));
  INFO("wavelet (shading-normalised, no search) accuracy " << n.accuracy << " p50 " << percentile(n.errors, 50)
                                                           << " p90 " << percentile(n.errors, 90));
  INFO("wavelet (the default) accuracy " << d.accuracy << " p50 " << percentile(d.errors, 50) << " p90 "
                                         << percentile(d.errors, 90));
  INFO("eigenspace accuracy " << e.accuracy << " p50 " << percentile(e.errors, 50) << " p90 " << percentile(e.errors, 90));
  for (const Result* r : {&w, &n, &d}) {
    CHECK(r->accuracy >= 0.98);
    CHECK(percentile(r->errors, 50) <= 3.0);
    CHECK(percentile(r->errors, 90) <= 10.0);
    CHECK(r->accuracy >= e.accuracy);
  }
  // The paper's classifier, measured 1.78 vs 1.80 degrees at p90 and 0.46 vs 0.47 at p50: equal
  // within 0.1 degree.
  CHECK(percentile(w.errors, 90) <= percentile(e.errors, 90) + 0.1);
  CHECK(percentile(w.errors, 50) <= percentile(e.errors, 50) + 0.1);
  // The shading-normalised features give up some of the low-pass pattern under COIL's fixed
  // light (eval_pose: p90 2.22 against the paper's features' 1.85 and the eigenspace's 1.80
  // degrees): within 0.5 degree of the peer at p90 (deterministic: the data and training fixed).
  CHECK(percentile(n.errors, 90) <= percentile(e.errors, 90) + 0.5);
  CHECK(percentile(n.errors, 50) <= percentile(e.errors, 50) + 0.1);
  // The alignment search costs precision on views centred exactly as the training views (a turn
  // moves the texture as an offset does): measured p50 1.03 and p90 3.69 degrees; bounds 1.5 and
  // 5. The views a robot has are never so (the next test).
  CHECK(percentile(d.errors, 50) <= 1.5);
  CHECK(percentile(d.errors, 90) <= 5.0);
}

TEST_CASE("coil-20: on a robot's views the alignment search reaches the aim of issue 19 and passes the peer") {
  // The test views perturbed as classify::ViewPerturbation's defaults (offsets to 3 px, scales to
  // 5 %, gains to 15 %, noise sd 3), seeded per view as eval_pose --perturb does. The aim: class
  // accuracy >= 0.99 and p90 <= 5 degrees, ahead of the eigenspace. Measured (eval_pose): the
  // default 1.0000 and p90 4.28; without the search 0.9847 and 7.69; the eigenspace 1.0000 and
  // 8.93.
  Split split = coil20();
  for (auto& v : split.test) {
    const int degrees = int(std::lround(as::core::rad_to_deg(v.pose_rad)));
    v.image = as::classify::perturbed_view(v.image, {}, std::uint64_t(v.object_class) * 1000 + std::uint64_t(degrees) + 1);
  }
  as::classify::WaveletClassifierParameters unaligned;
  unaligned.alignment = as::classify::AlignmentSearch::none();
  as::classify::WaveletPoseClassifier searching, plain(unaligned);
  activesense::classify::ParametricEigenspace eigenspace;
  const Result d = evaluate(searching, split), n = evaluate(plain, split), e = evaluate(eigenspace, split);
  INFO("wavelet (the default) accuracy " << d.accuracy << " p50 " << percentile(d.errors, 50) << " p90 "
                                         << percentile(d.errors, 90));
  INFO("wavelet (no search) accuracy " << n.accuracy << " p90 " << percentile(n.errors, 90));
  INFO("eigenspace accuracy " << e.accuracy << " p90 " << percentile(e.errors, 90));
  CHECK(d.accuracy >= 0.99);
  CHECK(percentile(d.errors, 90) <= 5.0);
  CHECK(percentile(d.errors, 90) < percentile(e.errors, 90));
  CHECK(percentile(d.errors, 90) + 2.0 <= percentile(n.errors, 90));
}
