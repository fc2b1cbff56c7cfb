// The wavelet pose classifier on generated turntable objects with exact poses: continuous pose
// between training poses, robustness, ambiguity, statuses, and the model file.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <tuple>
#include <fstream>
#include <sstream>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "activesense/classify/view_perturbation.hpp"
#include "activesense/classify/wavelet_classifier.hpp"
#include "support/turntable.hpp"

namespace as = activesense;
using as::classify::ClassifyStatus;

namespace {

const as::test::CylinderTexture object_a{1, 360.0}, object_b{2, 360.0}, symmetric_c{3, 180.0};

// A classifier trained every 10 degrees on three objects (classes 1, 2 and 3).
as::classify::WaveletPoseClassifier train_on_objects(const as::classify::WaveletClassifierParameters& parameters) {
  as::classify::WaveletPoseClassifier c(parameters);
  std::vector<as::classify::TrainingView> views;
  for (int deg = 0; deg < 360; deg += 10) {
    const double pose = as::core::deg_to_rad(double(deg));
    views.push_back({as::test::turntable_view(object_a, pose), 1, pose, {}});
    views.push_back({as::test::turntable_view(object_b, pose), 2, pose, {}});
    views.push_back({as::test::turntable_view(symmetric_c, pose), 3, pose, {}});
  }
  c.train(views);
  return c;
}

// The default classifier (shading-normalised features) of train_on_objects.
const as::classify::WaveletPoseClassifier& trained() {
  static const as::classify::WaveletPoseClassifier classifier = train_on_objects({});
  return classifier;
}

double pose_error_deg(double a_rad, double b_rad) {
  return std::abs(as::core::rad_to_deg(as::core::circular_difference(a_rad, b_rad)));
}

// The classifier of trained() without the alignment search (the region classified as it is).
const as::classify::WaveletPoseClassifier& trained_unaligned() {
  static const as::classify::WaveletPoseClassifier classifier = [] {
    as::classify::WaveletClassifierParameters parameters;
    parameters.alignment = as::classify::AlignmentSearch::none();
    return train_on_objects(parameters);
  }();
  return classifier;
}

// The classifier of trained(), with the paper's features (no shading normalisation).
const as::classify::WaveletPoseClassifier& trained_paper_features() {
  static const as::classify::WaveletPoseClassifier classifier = [] {
    as::classify::WaveletClassifierParameters parameters;
    parameters.normalise_shading = false;
    return train_on_objects(parameters);
  }();
  return classifier;
}

// `view` (8-bit) times `gain(x)` of its column x, in float (nothing clips).
template <typename Gain>
cv::Mat shaded(const cv::Mat& view, Gain gain) {
  cv::Mat out;
  view.convertTo(out, CV_32F);
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) out.at<float>(y, x) *= float(gain(x));
  }
  return out;
}

}  // namespace

TEST_CASE("wavelet classifier: the pose between training poses is recovered, not quantised") {
  // Quantised to the 10-degree training step the mean error would be about 2.6 degrees here.
  // Without the alignment search (the paper's classifier): within 2 degrees, a mean below 1. With
  // it the exactly centred view costs some of that (a turn of the cylinder moves its texture as
  // an offset does, and the prior lets a little of the one stand for the other): measured the
  // worst 2.1 and the mean 1.30 degrees; bounds 3 and 1.5, still half the quantised error.
  for (const auto& [classifier, worst, mean_bound] :
       {std::tuple{&trained_unaligned(), 2.0, 1.0}, std::tuple{&trained(), 3.0, 1.5}}) {
    CAPTURE(classifier->parameters().alignment.searches());
    std::vector<double> errors;
    for (const double deg : {3.0, 5.0, 7.5, 123.0, 245.0, 356.0}) {
      for (const auto& [texture, cls] : {std::pair{object_a, 1}, std::pair{object_b, 2}}) {
        const auto result = classifier->classify(as::test::turntable_view(texture, as::core::deg_to_rad(deg)));
        REQUIRE(result.ok());
        CHECK(result.best().object_class == cls);
        const double error = pose_error_deg(result.best().pose_rad, as::core::deg_to_rad(deg));
        CHECK(error < worst);
        errors.push_back(error);
      }
    }
    double mean = 0.0;
    for (const double e : errors) mean += e / double(errors.size());
    CHECK(mean < mean_bound);
  }
}

TEST_CASE("wavelet classifier: the alignment search finds where the object lies in the region") {
  const auto& classifier = trained();
  REQUIRE(classifier.parameters().alignment.searches());
  // A view at a training pose with the object moved by (2, -1) whole pixels: found exactly.
  const double pose = as::core::deg_to_rad(40.0);
  const cv::Mat view = as::test::turntable_view(object_a, pose);
  cv::Mat off, larger;
  cv::warpAffine(view, off, cv::Matx23d(1, 0, 2, 0, 1, -1), view.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  const auto found = classifier.classify(off);
  REQUIRE(found.ok());
  CHECK(found.best().object_class == 1);
  CHECK(found.best().alignment.offset_px == cv::Point2d(2, -1));
  CHECK(found.best().alignment.scale == 1.0);
  CHECK(pose_error_deg(found.best().pose_rad, pose) < 1.0);
  // The object 3 % larger about the centre: the scale step found.
  cv::warpAffine(view, larger, cv::getRotationMatrix2D(cv::Point2f(63.5f, 63.5f), 0.0, 1.03), view.size(),
                 cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const auto scaled = classifier.classify(larger);
  REQUIRE(scaled.ok());
  CHECK(scaled.best().alignment.scale == Approx(1.03));
  CHECK(scaled.best().alignment.offset_px == cv::Point2d(0, 0));
  // Without the search every hypothesis is the aligned region.
  CHECK(trained_unaligned().classify(off).best().alignment.offset_px == cv::Point2d(0, 0));
}

TEST_CASE("wavelet classifier: on a robot's views (offset and scale and gain and noise) the alignment search halves the errors") {
  // 48 views between the training poses of objects 1 and 2, each perturbed as
  // classify::ViewPerturbation's defaults (offsets to 3 px, scales to 5 %, gains to 15 %, noise
  // sd 3), seeded per view. Measured: with the search p90 2.25 and the worst 3.39 degrees, every
  // class right; without it p90 5.46 and the worst 6.88. Bounds: with the search p90 <= 3.5, the
  // worst <= 5 and every class right; without it a p90 at least twice the search's
  // (deterministic: the views and seeds are fixed).
  const auto p90 = [](const as::classify::WaveletPoseClassifier& classifier, int& wrong_class, double& worst) {
    std::vector<double> errors;
    wrong_class = 0;
    worst = 0.0;
    for (int k = 0; k < 24; ++k) {
      const double deg = 5.0 + 15.0 * k;
      for (const auto& [texture, cls] : {std::pair{object_a, 1}, std::pair{object_b, 2}}) {
        const cv::Mat view = as::classify::perturbed_view(
            as::test::turntable_view(texture, as::core::deg_to_rad(deg)), {}, std::uint64_t(100 * cls + k));
        const auto result = classifier.classify(view);
        REQUIRE(result.ok());
        wrong_class += result.best().object_class != cls;
        errors.push_back(pose_error_deg(result.best().pose_rad, as::core::deg_to_rad(deg)));
        worst = std::max(worst, errors.back());
      }
    }
    std::sort(errors.begin(), errors.end());
    return errors[std::size_t(0.9 * double(errors.size() - 1))];
  };
  int wrong_aligned = 0, wrong_unaligned = 0;
  double worst_aligned = 0.0, worst_unaligned = 0.0;
  const double aligned = p90(trained(), wrong_aligned, worst_aligned);
  const double unaligned = p90(trained_unaligned(), wrong_unaligned, worst_unaligned);
  INFO("with the search p90 " << aligned << " worst " << worst_aligned << " wrong classes " << wrong_aligned);
  INFO("without p90 " << unaligned << " worst " << worst_unaligned << " wrong classes " << wrong_unaligned);
  CHECK(wrong_aligned == 0);
  CHECK(aligned <= 3.5);
  CHECK(worst_aligned <= 5.0);
  CHECK(unaligned >= 2.0 * aligned);
}

TEST_CASE("wavelet classifier: robust to a gain change of 20 %, pixel noise and background clutter") {
  // Both feature sets: the shading-normalised ones and the paper's (a gain per hypothesis), with
  // the alignment search and without. These views are centred exactly as in training, where the
  // search costs precision (see "the pose between training poses"): the worst error measured 3.21
  // (normalised) and 2.92 degrees (the paper's features) with it, 0.43 without; bounds 4 and 1.
  for (const auto* classifier : {&trained(), &trained_paper_features(), &trained_unaligned()}) {
    CAPTURE(classifier->parameters().normalise_shading);
    CAPTURE(classifier->parameters().alignment.searches());
    double worst = 0.0;
    cv::RNG rng(5);
    for (const double deg : {15.0, 95.0, 205.0}) {
      const double pose = as::core::deg_to_rad(deg);
      const cv::Mat clean = as::test::turntable_view(object_a, pose);
      std::vector<cv::Mat> variants;
      for (const double gain : {0.8, 1.2}) {
        cv::Mat g;
        clean.convertTo(g, CV_8U, gain);
        variants.push_back(g);
      }
      cv::Mat noisy;
      cv::Mat noise(clean.size(), CV_32F);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 5.0);
      cv::Mat f;
      clean.convertTo(f, CV_32F);
      cv::Mat(f + noise).convertTo(noisy, CV_8U);
      variants.push_back(noisy);
      // Clutter: a textured background where the training views had a dark one.
      cv::Mat clutter(clean.size(), CV_8U);
      rng.fill(clutter, cv::RNG::UNIFORM, 0, 120);
      cv::GaussianBlur(clutter, clutter, cv::Size(0, 0), 2.0);
      cv::Mat cluttered = clean.clone();
      clutter.copyTo(cluttered, clean <= 10);
      variants.push_back(cluttered);
      for (const auto& image : variants) {
        const auto result = classifier->classify(image);
        REQUIRE(result.ok());
        CHECK(result.best().object_class == 1);
        worst = std::max(worst, pose_error_deg(result.best().pose_rad, pose));
      }
    }
    CHECK(worst < (classifier->parameters().alignment.searches() ? 4.0 : 1.0));
  }
}

TEST_CASE("wavelet classifier: shading-normalised features ignore a gain of 3 and a shading ramp across the object") {
  const auto& normalised = trained();
  const auto& paper = trained_paper_features();
  REQUIRE(normalised.parameters().normalise_shading);
  REQUIRE_FALSE(paper.parameters().normalise_shading);
  for (const double deg : {15.0, 95.0, 205.0}) {
    CAPTURE(deg);
    const double pose = as::core::deg_to_rad(deg);
    const cv::Mat clean = as::test::turntable_view(object_a, pose);
    const auto reference = normalised.classify(clean);
    REQUIRE(reference.ok());
    // A gain of 3, beyond the paper's features' 1/1.5..1.5: every feature is unchanged but for
    // the logarithms' epsilon (1e-3 against coefficients of hundreds), so the answer is too.
    const auto bright = normalised.classify(shaded(clean, [](int) { return 3.0; }));
    REQUIRE(bright.ok());
    CHECK(bright.best().object_class == 1);
    CHECK(bright.best().pose_rad == Approx(reference.best().pose_rad).margin(1e-4));
  }
  // A lamp on one side: the light falls from 2 to 0.5 across the region, by 10 % a cell
  // (exponentially). The gain within a cell changes its detail too, so the normalised features
  // move a little (measured 4.9 to 11.1 degrees over these poses); the paper's features, one gain
  // per hypothesis, lose the pose or the class (measured 4 of 7 beyond 20 degrees, 3 of them
  // another class).
  int normalised_wrong = 0, paper_wrong = 0;
  for (const double deg : {15.0, 55.0, 95.0, 145.0, 205.0, 275.0, 325.0}) {
    const double pose = as::core::deg_to_rad(deg);
    const cv::Mat clean = as::test::turntable_view(object_a, pose);
    const cv::Mat lit = shaded(clean, [&](int x) { return 2.0 * std::pow(0.25, double(x) / double(clean.cols - 1)); });
    const auto wrong = [&](const as::classify::Classification& r) {
      return !r.ok() || r.best().object_class != 1 || pose_error_deg(r.best().pose_rad, pose) > 20.0;
    };
    const auto with_normalised = normalised.classify(lit);
    normalised_wrong += wrong(with_normalised);
    CHECK(pose_error_deg(with_normalised.best().pose_rad, pose) < 15.0);
    paper_wrong += wrong(paper.classify(lit));
  }
  CHECK(normalised_wrong == 0);
  CHECK(paper_wrong >= 3);
}

TEST_CASE("wavelet classifier: an object that looks alike from opposite sides gives both poses") {
  const auto& classifier = trained();
  const double pose = as::core::deg_to_rad(40.0);
  const auto result = classifier.classify(as::test::turntable_view(symmetric_c, pose));
  REQUIRE(result.ok());
  REQUIRE(result.hypotheses.size() >= 2);
  CHECK(result.hypotheses[0].object_class == 3);
  CHECK(result.hypotheses[1].object_class == 3);
  const double e0 = pose_error_deg(result.hypotheses[0].pose_rad, pose);
  const double e1 = pose_error_deg(result.hypotheses[1].pose_rad, pose);
  // One at 40, the other at 220 degrees, with about the same confidence.
  CHECK(std::min(e0, e1) < 2.0);
  CHECK(std::max(e0, e1) == Approx(180.0).margin(2.0));
  CHECK(result.hypotheses[1].confidence > 0.2);
  // A distinct object's best hypothesis takes nearly all the confidence.
  const auto clear = classifier.classify(as::test::turntable_view(object_a, pose));
  CHECK(clear.best().confidence > 0.9);
  double total = 0.0;
  for (const auto& h : clear.hypotheses) total += h.confidence;
  CHECK(total <= 1.0 + 1e-9);
}

TEST_CASE("wavelet classifier: bad input gets a status, never a crash") {
  as::classify::WaveletPoseClassifier empty;
  CHECK(empty.classify(cv::Mat::zeros(128, 128, CV_8U)).status == ClassifyStatus::empty_model);
  const auto& classifier = trained();
  CHECK(classifier.classify(cv::Mat::zeros(64, 64, CV_8U)).status == ClassifyStatus::wrong_size);
  CHECK(classifier.classify(cv::Mat()).status == ClassifyStatus::invalid_image);
  CHECK(classifier.classify(cv::Mat::zeros(128, 128, CV_8UC3)).status == ClassifyStatus::invalid_image);
  cv::Mat nan(128, 128, CV_32F, cv::Scalar(100.0f));
  nan.at<float>(5, 5) = std::numeric_limits<float>::quiet_NaN();
  CHECK(classifier.classify(nan).status == ClassifyStatus::invalid_image);
  CHECK_FALSE(classifier.classify(nan).ok());
  // An all-black region is valid input and gets an answer.
  CHECK(classifier.classify(cv::Mat::zeros(128, 128, CV_8U)).ok());
  // Training input is checked.
  as::classify::WaveletPoseClassifier c;
  CHECK_THROWS_WITH(c.train({}), Catch::Contains("views"));
  CHECK_THROWS_WITH(c.train({{cv::Mat::zeros(64, 64, CV_8U), 1, 0.0, {}}}), Catch::Contains("region_px"));
  CHECK_THROWS_WITH(c.train({{cv::Mat::zeros(128, 128, CV_8U), 1, std::nan(""), {}}}), Catch::Contains("pose_rad"));
  as::classify::WaveletClassifierParameters p;
  p.scale = 7;
  CHECK_THROWS_WITH(as::classify::WaveletPoseClassifier(p), Catch::Contains("scale"));
}

TEST_CASE("wavelet classifier: a saved model loads back to the same answers, malformed files are rejected") {
  const std::string file = "test_wavelet_model.yml";
  trained().save(file);
  as::classify::WaveletPoseClassifier loaded;
  loaded.load(file);
  CHECK(loaded.classes() == std::vector<int>{1, 2, 3});
  for (const double deg : {12.0, 200.0}) {
    const cv::Mat image = as::test::turntable_view(object_b, as::core::deg_to_rad(deg));
    const auto a = trained().classify(image), b = loaded.classify(image);
    REQUIRE(b.ok());
    CHECK(a.best().object_class == b.best().object_class);
    CHECK(a.best().pose_rad == b.best().pose_rad);
    CHECK(a.best().score == b.best().score);
  }
  CHECK(loaded.parameters().normalise_shading);
  const auto& alignment = loaded.parameters().alignment;
  CHECK(alignment.shift_px == trained().parameters().alignment.shift_px);
  CHECK(alignment.scale_step == trained().parameters().alignment.scale_step);
  CHECK(alignment.scale_steps == trained().parameters().alignment.scale_steps);
  CHECK(alignment.prior_sd_px == trained().parameters().alignment.prior_sd_px);
  // A version-1 model (saved before the switch: no normalise_shading) holds the paper's features;
  // in version 2 the key must be there, 0 or 1.
  trained_paper_features().save(file);
  const std::string version_2 = [&] {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }();
  const auto edited = [&](std::string yaml, const std::string& from, const std::string& to) {
    const auto at = yaml.find(from);
    REQUIRE(at != std::string::npos);
    return yaml.replace(at, from.size(), to);
  };
  const std::string version_1 =
      edited(edited(version_2, "normalise_shading: 0\n", ""), "format_version: 2", "format_version: 1");
  std::ofstream(file, std::ios::trunc) << version_1;
  as::classify::WaveletPoseClassifier old;
  old.load(file);
  CHECK_FALSE(old.parameters().normalise_shading);
  const cv::Mat image = as::test::turntable_view(object_a, as::core::deg_to_rad(40.0));
  CHECK(old.classify(image).best().score == trained_paper_features().classify(image).best().score);
  // A model saved before the alignment search (no alignment keys) classifies as it did: no search.
  {
    std::string before = version_2;
    for (const char* key : {"alignment_shift_px", "alignment_scale_step", "alignment_scale_steps",
                            "alignment_prior_sd_px"}) {
      const auto at = before.find(std::string(key) + ":");
      REQUIRE(at != std::string::npos);
      before.erase(at, before.find('\n', at) + 1 - at);
    }
    std::ofstream(file, std::ios::trunc) << before;
    as::classify::WaveletPoseClassifier c;
    c.load(file);
    CHECK_FALSE(c.parameters().alignment.searches());
  }
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"alignment_shift_px: 2", "alignment_shift_px: 9"},
                                 {"alignment_scale_steps: 1", "alignment_scale_steps: -1"},
                                 {"alignment_prior_sd_px: 1.5", "alignment_prior_sd_px: 0"},
                                 {"alignment_prior_sd_px: 1.5\n", ""}}) {
    CAPTURE(to);
    std::ofstream(file, std::ios::trunc) << edited(version_2, from, to);
    as::classify::WaveletPoseClassifier c;
    CHECK_THROWS_AS(c.load(file), as::core::ParseError);
    CHECK(c.empty());
  }
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"normalise_shading: 0\n", ""},
                                 {"normalise_shading: 0", "normalise_shading: 2"},
                                 {"normalise_shading: 0", "normalise_shading: true"},
                                 {"normalise_shading: 0", "normalise_shading: ~"}}) {
    CAPTURE(to);
    std::ofstream(file, std::ios::trunc) << edited(version_2, from, to);
    as::classify::WaveletPoseClassifier c;
    CHECK_THROWS_WITH(c.load(file), Catch::Contains("normalise_shading"));
  }
  const auto rejects = [&](const std::string& text, const std::string& reason) {
    { std::ofstream(file, std::ios::trunc) << text; }
    as::classify::WaveletPoseClassifier c;
    CHECK_THROWS_WITH(c.load(file), Catch::Contains(reason));
    CHECK(c.empty());
  };
  rejects("%YAML:1.0\nformat: other\n", "not an activesense-wavelet-model");
  rejects("%YAML:1.0\nformat: activesense-wavelet-model\nformat_version: 3\n", "format_version 3");
  rejects("%YAML:1.0\nformat: activesense-wavelet-model\nformat_version: 1\nregion_px: 128\nscale: 9\n", "scale");
  rejects("{{{{", "malformed");
  // A model whose pose has a mean of the wrong size.
  {
    cv::FileStorage fs(file, cv::FileStorage::WRITE);
    fs << "format" << "activesense-wavelet-model" << "format_version" << 1 << "region_px" << 128 << "scale" << 3
       << "augment_shift_px" << 1 << "min_sigma" << 0.02 << "object_fraction" << 0.5 << "refine_steps" << 8
       << "max_hypotheses" << 4 << "confidence_cells" << 16.0 << "log_background" << -3.0;
    fs << "classes" << "[" << "{" << "class" << 1 << "poses" << "[" << "{" << "pose_rad" << 0.0 << "mean"
       << cv::Mat::zeros(1, 511, CV_32F) << "sigma" << cv::Mat::ones(1, 512, CV_32F) << "object"
       << cv::Mat::ones(1, 256, CV_8U) << "}" << "]" << "}" << "]";
  }
  {
    as::classify::WaveletPoseClassifier c;
    CHECK_THROWS_WITH(c.load(file), Catch::Contains("wrong size"));
  }
  as::classify::WaveletPoseClassifier c;
  CHECK_THROWS_WITH(c.load("does/not/exist.yml"), Catch::Contains("cannot be opened"));
  std::remove(file.c_str());
}

namespace test_wavelet_classifier_load {

// A small model file (region 64 px, scale 3: 64 cells) with one class and the poses given, every
// mean `mean`, every sigma `sigma`; `matrix_rows` overrides the rows the mean's header declares.
void write_model(const std::string& file, const std::vector<double>& poses, float sigma = 0.5f,
                 double log_background = -3.0, int region_px = 64, float mean = 0.0f, int matrix_rows = 0) {
  cv::FileStorage fs(file, cv::FileStorage::WRITE);
  fs << "format" << "activesense-wavelet-model" << "format_version" << 1 << "region_px" << region_px << "scale" << 3
     << "augment_shift_px" << 1 << "min_sigma" << 0.03 << "object_fraction" << 0.5 << "refine_steps" << 8
     << "max_hypotheses" << 4 << "confidence_cells" << 16.0 << "log_background" << log_background;
  fs << "classes" << "[" << "{" << "class" << 1 << "poses" << "[";
  for (const double pose : poses) {
    fs << "{" << "pose_rad" << pose << "mean" << cv::Mat(128, 1, CV_32F, cv::Scalar(mean)) << "sigma"
       << cv::Mat(128, 1, CV_32F, cv::Scalar(sigma)) << "object" << cv::Mat::ones(64, 1, CV_8U) << "}";
  }
  fs << "]" << "}" << "]";
  fs.release();
  if (matrix_rows > 0) {  // the first "rows: 128" becomes the declared rows
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    s.replace(s.find("rows: 128"), 9, "rows: " + std::to_string(matrix_rows));
    std::ofstream(file, std::ios::trunc) << s;
  }
}

void require_rejected(const std::string& file, const std::string& reason) {
  as::classify::WaveletPoseClassifier c;
  CHECK_THROWS_AS(c.load(file), as::core::ParseError);
  CHECK_THROWS_WITH(c.load(file), Catch::Contains(reason));
  CHECK(c.empty());
}

}  // namespace test_wavelet_classifier_load

TEST_CASE("wavelet classifier: a hostile model file is a ParseError naming the key before any arithmetic") {
  using namespace test_wavelet_classifier_load;
  const std::string file = "test_wavelet_hostile.yml";
  write_model(file, {0.0, 1.0});
  {
    as::classify::WaveletPoseClassifier c;
    REQUIRE_NOTHROW(c.load(file));  // the well-formed base of every case below
    const auto result = c.classify(cv::Mat(64, 64, CV_8U, cv::Scalar(100)));
    REQUIRE(result.ok());
    CHECK(std::isfinite(result.best().score));
  }
  // A header declaring 100000 x 100000 elements, refused before OpenCV allocates 40 GB.
  write_model(file, {0.0}, 0.5f, -3.0, 64, 0.0f, 100000);
  require_rejected(file, "declares");
  // region_px 2^20 would overflow (region_px >> scale)^2.
  write_model(file, {0.0}, 0.5f, -3.0, 1 << 20);
  require_rejected(file, "region_px");
  // A sigma of 1e-40 (below min_sigma) made 1 / sigma infinite and classify() NaN.
  write_model(file, {0.0}, 1e-40f);
  require_rejected(file, "sigma");
  // A log_background finite as a double is -inf as a float.
  write_model(file, {0.0}, 0.5f, -1e300);
  require_rejected(file, "log_background");
  // Poses out of order, out of [0, 2 pi], and a mean beyond any logarithm of a float.
  write_model(file, {1.0, 0.5});
  require_rejected(file, "increase strictly");
  write_model(file, {1e300});
  require_rejected(file, "pose_rad");
  write_model(file, {0.0}, 0.5f, -3.0, 64, 1e30f);
  require_rejected(file, "mean");
  // OpenCV's own exceptions other than cv::Exception are translated too (any malformed text).
  { std::ofstream(file, std::ios::trunc) << "%YAML:1.0\nformat: [\n"; }
  require_rejected(file, "malformed");
  std::remove(file.c_str());
}
