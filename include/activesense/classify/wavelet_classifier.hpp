#pragma once
/// \file
/// The wavelet-feature statistical pose classifier of the paper (section 2.2), after Grzegorzek
/// et al. (2003): each cell of a grid of local neighbourhoods over the region gives the Haar
/// features c = (ln |b_s|, ln sum |d_s|) (haar_wavelet.hpp); for every class kappa and training
/// pose phi_j each object cell's feature is a normal density N(mu, diag sigma^2) learned from the
/// training views (their lighting variants and shifts by +-1 pixel), background cells have the
/// uniform density p_b over the features' range. Classification maximises
///   ln p(c | kappa, phi) = sum_m max(ln N(c_m | mu_m(kappa, phi), sigma_m), ln p_b)
/// (the max makes clutter and occlusion cost no more than background) over classes and poses;
/// between training poses the means and deviations are interpolated linearly, so the pose is
/// refined continuously, not quantised to the training step. A gain change of the lighting adds
/// ln g to every feature; each hypothesis is scored at its most likely g (within 1/1.5..1.5).
/// Ours (issue #19, item 7; `normalise_shading`, on by default): each cell's features taken
/// relative to its neighbourhood, c' = (ln |b_s| - the mean of ln |b_s| over the 3 x 3 cells
/// around, ln sum |d_s| - ln |b_s|), which a gain that is constant over 3 x 3 cells leaves
/// unchanged: the shading of a room's lamps and window, which varies across the object with where
/// the robot stands, and any gain of the camera; no gain is then estimated.
/// Ours (issue #19, item 7; `alignment`, on by default): the region is classified under every
/// small misalignment of AlignmentSearch (region_alignment.hpp), each pose scored at its best
/// alignment, and the refinement between training poses maximises over the pose and the
/// alignment jointly (an alignment chosen at the training pose alone would turn the view toward
/// it: the texture moves as the object turns); the alignment's prior of deviation
/// prior_sd_px weighs in as -T d^2 / (2 sd^2), T = cells / confidence_cells the likelihood's
/// overconfidence (its cells are not independent). Each hypothesis says its alignment.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/classify/haar_wavelet.hpp"
#include "activesense/classify/pose_classifier.hpp"
#include "activesense/classify/region_alignment.hpp"
#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"
#include "activesense/core/error.hpp"
#include "activesense/core/yaml_file.hpp"

namespace activesense::classify {

/// Parameters of the wavelet classifier. Plain value type.
struct WaveletClassifierParameters {
  int region_px = 128;           ///< the square region classified (and trained on)
  int scale = 3;                 ///< wavelet scale s: cells of 2^s x 2^s pixels
  int augment_shift_px = 1;      ///< training variants shifted by up to this many pixels each way
  float min_sigma = 0.03f;      ///< floor on every feature's standard deviation (log units)
  float object_fraction = 0.5f;  ///< a cell is object when at least this share of it is object
  int refine_steps = 32;         ///< interpolated poses per training interval in the refinement
  int max_hypotheses = 4;        ///< hypotheses returned at most
  double confidence_cells = 16.0;  ///< effectively independent cells, for the confidence
  /// Ours: features relative to their 3 x 3 cell neighbourhood (see the file's comment); false
  /// is the paper's features (Grzegorzek et al.) with one gain per hypothesis.
  bool normalise_shading = true;
  /// Ours: the misalignments of the region searched in classify() (see the file's comment);
  /// AlignmentSearch::none() searches none, as the paper's classifier.
  AlignmentSearch alignment;

  void validate() const {
    core::require(scale >= 1 && scale <= 5, "scale", scale, "must be in [1, 5]");
    core::require(region_px >= (4 << scale) && region_px <= 4096 && region_px % (1 << scale) == 0, "region_px",
                  region_px, "must be a multiple of 2^scale in [4 * 2^scale, 4096]");
    core::require(augment_shift_px >= 0 && augment_shift_px <= 4, "augment_shift_px", augment_shift_px,
                  "must be in [0, 4]");
    core::require(min_sigma > 0.0f && std::isfinite(min_sigma), "min_sigma", min_sigma, "must be positive");
    core::require(object_fraction > 0.0f && object_fraction <= 1.0f, "object_fraction", object_fraction,
                  "must be in (0, 1]");
    core::require(refine_steps >= 1 && refine_steps <= 64, "refine_steps", refine_steps, "must be in [1, 64]");
    core::require(max_hypotheses >= 1, "max_hypotheses", max_hypotheses, "must be at least 1");
    core::require_positive("confidence_cells", confidence_cells);
    alignment.validate();
  }
};

/// The wavelet pose classifier. classify() is const and safe to call from several threads;
/// train() and load() are not.
class WaveletPoseClassifier final : public PoseClassifier {
 public:
  explicit WaveletPoseClassifier(WaveletClassifierParameters parameters = {}) : parameters_(parameters) {
    parameters_.validate();
  }

  const WaveletClassifierParameters& parameters() const { return parameters_; }
  cv::Size region_size() const override { return {parameters_.region_px, parameters_.region_px}; }
  bool empty() const { return classes_.empty(); }
  /// The trained classes, in increasing order.
  std::vector<int> classes() const {
    std::vector<int> out;
    for (const auto& c : classes_) out.push_back(c.object_class);
    return out;
  }

  void train(const std::vector<TrainingView>& views) override {
    core::require(!views.empty(), "views", 0, "must not be empty");
    std::map<std::pair<int, double>, std::vector<const TrainingView*>> groups;
    for (const auto& v : views) {
      core::require(std::isfinite(v.pose_rad), "pose_rad", v.pose_rad, "must be finite");
      core::require(v.image.size() == region_size(), "training image width", v.image.cols,
                    "must equal region_px = " + std::to_string(parameters_.region_px));
      core::require(v.mask.empty() || v.mask.size() == v.image.size(), "training mask width", v.mask.cols,
                    "must equal the image's");
      groups[{v.object_class, quantise(core::wrap_two_pi(v.pose_rad))}].push_back(&v);
    }
    std::vector<ClassModel> classes;
    float low_min = std::numeric_limits<float>::max(), low_max = -low_min, high_min = low_min, high_max = -low_min;
    for (const auto& [key, members] : groups) {
      if (classes.empty() || classes.back().object_class != key.first) classes.push_back({key.first, {}});
      PoseModel pose = learn_pose(key.second, members);
      for (int m = 0; m < cells(); ++m) {
        low_min = std::min(low_min, pose.mean[2 * m]), low_max = std::max(low_max, pose.mean[2 * m]);
        high_min = std::min(high_min, pose.mean[2 * m + 1]), high_max = std::max(high_max, pose.mean[2 * m + 1]);
      }
      classes.back().poses.push_back(std::move(pose));
    }
    classes_ = std::move(classes);
    // The uniform background density over the range the features take (widened by 1 each way).
    log_background_ = -std::log(double(low_max - low_min) + 2.0) - std::log(double(high_max - high_min) + 2.0);
  }

  Classification classify(const cv::Mat& region) const override {
    Classification result;
    if (classes_.empty()) return result;
    if (region.empty() || region.channels() != 1 || (region.depth() != CV_8U && region.depth() != CV_32F)) {
      result.status = ClassifyStatus::invalid_image;
      return result;
    }
    if (region.size() != region_size()) {
      result.status = ClassifyStatus::wrong_size;
      return result;
    }
    cv::Mat pixels;
    region.convertTo(pixels, CV_32F);
    if (!cv::checkRange(pixels)) {
      result.status = ClassifyStatus::invalid_image;
      return result;
    }
    // The features under every searched alignment (only the aligned one without a search).
    const std::vector<RegionAlignment> alignments = parameters_.alignment.alignments();
    std::vector<std::vector<float>> c(alignments.size());
    std::vector<double> log_prior(alignments.size());
    const double overconfidence = double(cells()) / parameters_.confidence_cells;
    const double variance = parameters_.alignment.prior_sd_px * parameters_.alignment.prior_sd_px;
    for (std::size_t a = 0; a < alignments.size(); ++a) {
      features(aligned_region(pixels, alignments[a]), c[a]);
      log_prior[a] = -overconfidence * squared_displacement_px(alignments[a], parameters_.region_px) / (2.0 * variance);
    }
    // Every training pose of every class at its best alignment, then refinement of the best
    // local maxima.
    struct Coarse { std::size_t cls, pose; double ll; std::size_t alignment; };
    std::vector<Coarse> coarse;
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < classes_.size(); ++k) {
      for (std::size_t j = 0; j < classes_[k].poses.size(); ++j) {
        Coarse e{k, j, -std::numeric_limits<double>::infinity(), 0};
        for (std::size_t a = 0; a < alignments.size(); ++a) {
          const double ll = log_likelihood(c[a], classes_[k].poses[j]) + log_prior[a];
          if (ll > e.ll) e.ll = ll, e.alignment = a;
        }
        coarse.push_back(e);
        best = std::max(best, e.ll);
      }
    }
    double mass = 0.0;
    for (const auto& e : coarse) mass += std::exp((e.ll - best) / overconfidence);
    std::vector<Coarse> maxima;
    std::size_t offset = 0;
    for (std::size_t k = 0; k < classes_.size(); ++k) {
      const std::size_t n = classes_[k].poses.size();
      for (std::size_t j = 0; j < n; ++j) {
        const double ll = coarse[offset + j].ll;
        const double prev = coarse[offset + (j + n - 1) % n].ll, next = coarse[offset + (j + 1) % n].ll;
        // Local maxima on the circle of poses; of a plateau, its first pose.
        if (n == 1 || (ll >= prev && ll >= next && (ll > prev || j == 0))) maxima.push_back(coarse[offset + j]);
      }
      offset += n;
    }
    std::sort(maxima.begin(), maxima.end(), [](const Coarse& a, const Coarse& b) { return a.ll > b.ll; });
    if (maxima.size() > std::size_t(parameters_.max_hypotheses)) maxima.resize(std::size_t(parameters_.max_hypotheses));
    for (const auto& m : maxima) {
      PoseHypothesis h = refine(c, log_prior, alignments, m.cls, m.pose, m.alignment);
      h.confidence = std::exp((m.ll - best) / overconfidence) / mass;
      result.hypotheses.push_back(h);
    }
    std::stable_sort(result.hypotheses.begin(), result.hypotheses.end(),
                     [](const PoseHypothesis& a, const PoseHypothesis& b) { return a.score > b.score; });
    result.status = ClassifyStatus::ok;
    return result;
  }

  /// Saves the trained model (plain YAML, format "activesense-wavelet-model", version 2: version 1
  /// with `normalise_shading`, which older readers must not ignore; docs/classify.md). Throws
  /// core::ParseError when the file cannot be written.
  void save(const std::string& file) const {
    const auto& p = parameters_;
    YAML::Emitter out;
    const auto field = [&](const char* key, const auto& value) { out << YAML::Key << key << YAML::Value << value; };
    const auto vector = [&](const char* key, const auto& values, core::FileMatrixElement element) {
      out << YAML::Key << key << YAML::Value;
      core::emit_matrix(out, int(values.size()), 1, element, std::vector<double>(values.begin(), values.end()));
    };
    out << YAML::BeginMap;
    field("format", "activesense-wavelet-model");
    field("format_version", 2);
    field("region_px", p.region_px);
    field("scale", p.scale);
    field("augment_shift_px", p.augment_shift_px);
    field("min_sigma", core::yaml_number(p.min_sigma, 9));
    field("object_fraction", core::yaml_number(p.object_fraction, 9));
    field("refine_steps", p.refine_steps);
    field("max_hypotheses", p.max_hypotheses);
    field("confidence_cells", core::yaml_number(p.confidence_cells));
    field("normalise_shading", int(p.normalise_shading));
    field("alignment_shift_px", p.alignment.shift_px);
    field("alignment_scale_step", core::yaml_number(p.alignment.scale_step));
    field("alignment_scale_steps", p.alignment.scale_steps);
    field("alignment_prior_sd_px", core::yaml_number(p.alignment.prior_sd_px));
    field("log_background", core::yaml_number(log_background_));
    out << YAML::Key << "classes" << YAML::Value << YAML::BeginSeq;
    for (const auto& c : classes_) {
      out << YAML::BeginMap;
      field("class", c.object_class);
      out << YAML::Key << "poses" << YAML::Value << YAML::BeginSeq;
      for (const auto& pose : c.poses) {
        out << YAML::BeginMap;
        field("pose_rad", core::yaml_number(pose.pose_rad));
        vector("mean", pose.mean, core::FileMatrixElement::f32);
        vector("sigma", pose.sigma, core::FileMatrixElement::f32);
        vector("object", pose.object, core::FileMatrixElement::u8);
        out << YAML::EndMap;
      }
      out << YAML::EndSeq << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
    core::write_yaml_file(file, out);
  }

  /// Loads a model saved by save(). Throws core::ParseError (file, key, reason) for a missing or
  /// malformed file, another format or version, parameters validate() refuses, inconsistent
  /// sizes, a deviation below min_sigma, a feature mean or deviation beyond +-max_feature_abs,
  /// or poses not strictly increasing in [0, 2 pi]; the classifier is left as it was.
  void load(const std::string& file) {
    core::read_yaml_file(file, [&](const YAML::Node& root) { load_from(root, file); });
  }

  /// The largest magnitude a loaded feature mean or deviation may have: the features are natural
  /// logarithms of float magnitudes, which lie within [-104, 89].
  static constexpr double max_feature_abs = 1000.0;

 private:
  void load_from(const YAML::Node& root, const std::string& file) {
    const core::FileKey key{file, ""};
    if (key.text(root, "format") != "activesense-wavelet-model") {
      throw core::ParseError(file, 0, "not an activesense-wavelet-model file");
    }
    const int version = key.integer(root, "format_version", std::numeric_limits<int>::min(),
                                    std::numeric_limits<int>::max());
    if (version != 1 && version != 2) {
      throw core::ParseError(file, 0, "format_version " + std::to_string(version) +
                                          " is not supported (this library reads 1 and 2)");
    }
    constexpr int big = 1 << 20;
    WaveletClassifierParameters p;
    p.region_px = key.integer(root, "region_px", 0, big);
    p.scale = key.integer(root, "scale", 1, 5);
    p.augment_shift_px = key.integer(root, "augment_shift_px", 0, big);
    p.min_sigma = float(key.number(root, "min_sigma", 0.0, max_feature_abs));
    p.object_fraction = float(key.number(root, "object_fraction", 0.0, 1.0));
    p.refine_steps = key.integer(root, "refine_steps", 0, big);
    p.max_hypotheses = key.integer(root, "max_hypotheses", 0, big);
    p.confidence_cells = key.number(root, "confidence_cells", 0.0, 1e9);
    // Version 1 (before the switch) holds the paper's features; version 2 says which.
    p.normalise_shading = version == 2 && key.integer(root, "normalise_shading", 0, 1) == 1;
    // The alignment search is how classify() reads a region, not what the model holds: a file
    // without it (before the search existed) classifies as it did, searching nothing.
    p.alignment = AlignmentSearch::none();
    if (core::FileKey::has(root, "alignment_shift_px")) {
      p.alignment.shift_px = key.integer(root, "alignment_shift_px", 0, big);
      p.alignment.scale_step = key.number(root, "alignment_scale_step", 0.0, 1.0);
      p.alignment.scale_steps = key.integer(root, "alignment_scale_steps", 0, big);
      p.alignment.prior_sd_px = key.number(root, "alignment_prior_sd_px", 0.0, 1e9);
    }
    try {
      p.validate();
    } catch (const core::InvalidArgument& e) {
      throw core::ParseError(file, 0, std::string("parameters: ") + e.what());
    }
    // ln p_b = -ln(range of low + 2) - ln(range of high + 2) <= -2 ln 2 (train()).
    const double log_background = key.number(root, "log_background", -max_feature_abs, -2.0 * std::log(2.0));
    const std::size_t n = std::size_t(p.region_px >> p.scale) * std::size_t(p.region_px >> p.scale);
    const YAML::Node class_nodes = key.child(root, "classes");
    if (!class_nodes.IsSequence()) throw core::ParseError(file, 0, "'classes' must be a sequence");
    std::vector<ClassModel> classes;
    for (const auto& cls : class_nodes) {
      ClassModel model{key.integer(cls, "class", std::numeric_limits<int>::min(), std::numeric_limits<int>::max()),
                       {}};
      if (!classes.empty() && model.object_class <= classes.back().object_class) {
        throw core::ParseError(file, 0, "classes must be listed in increasing order");
      }
      const core::FileKey pose_key{file, "classes[" + std::to_string(classes.size()) + "].poses[]."};
      const YAML::Node pose_nodes = key.child(cls, "poses");
      if (!pose_nodes.IsSequence()) throw core::ParseError(file, 0, "a class's 'poses' must be a sequence");
      for (const auto& node : pose_nodes) {
        PoseModel pose;
        pose.pose_rad = pose_key.number(node, "pose_rad", 0.0, core::two_pi<double>);
        if (!model.poses.empty() && !(pose.pose_rad > model.poses.back().pose_rad)) {
          pose_key.fail("pose_rad", "of class " + std::to_string(model.object_class) +
                                        " must increase strictly from pose to pose");
        }
        const core::FileMatrix mean = pose_key.matrix(node, "mean", core::FileMatrixElement::f32);
        const core::FileMatrix sigma = pose_key.matrix(node, "sigma", core::FileMatrixElement::f32);
        const core::FileMatrix object = pose_key.matrix(node, "object", core::FileMatrixElement::u8);
        if (mean.data.size() != 2 * n || sigma.data.size() != 2 * n || object.data.size() != n) {
          throw core::ParseError(file, 0, "class " + std::to_string(model.object_class) +
                                              ": a pose's mean, sigma or object has the wrong size");
        }
        pose.mean.assign(mean.data.begin(), mean.data.end());
        pose.sigma.assign(sigma.data.begin(), sigma.data.end());
        pose.object.assign(object.data.begin(), object.data.end());
        const float limit = float(max_feature_abs);
        if (std::any_of(pose.mean.begin(), pose.mean.end(), [&](float v) { return !(std::fabs(v) <= limit); })) {
          pose_key.fail("mean", "must be finite and within +-" + std::to_string(int(max_feature_abs)));
        }
        if (std::any_of(pose.sigma.begin(), pose.sigma.end(),
                        [&](float v) { return !(v >= p.min_sigma && v <= limit); })) {
          pose_key.fail("sigma", "must lie in [min_sigma, " + std::to_string(int(max_feature_abs)) + "]");
        }
        if (std::any_of(pose.object.begin(), pose.object.end(), [](std::uint8_t v) { return v > 1; })) {
          pose_key.fail("object", "must hold 0 or 1 per cell");
        }
        pose.prepare();
        model.poses.push_back(std::move(pose));
      }
      if (model.poses.empty()) throw core::ParseError(file, 0, "class " + std::to_string(model.object_class) + " has no poses");
      classes.push_back(std::move(model));
    }
    if (classes.empty()) throw core::ParseError(file, 0, "holds no classes");
    parameters_ = p;
    classes_ = std::move(classes);
    log_background_ = log_background;
  }

  struct PoseModel {
    double pose_rad = 0.0;
    std::vector<float> mean, sigma;   // 2 per cell: low, high
    std::vector<std::uint8_t> object;  // 1 per cell
    std::vector<float> inv_sigma, inv_var, log_norm;  // derived
    void prepare() {
      inv_sigma.resize(sigma.size());
      inv_var.resize(sigma.size());
      log_norm.resize(sigma.size());
      for (std::size_t i = 0; i < sigma.size(); ++i) {
        inv_sigma[i] = 1.0f / sigma[i];
        inv_var[i] = inv_sigma[i] * inv_sigma[i];
        log_norm[i] = -std::log(sigma[i]) - 0.918938533f;  // -ln(sigma sqrt(2 pi))
      }
    }
  };
  struct ClassModel {
    int object_class;
    std::vector<PoseModel> poses;  // by increasing pose
  };

  int cells() const {
    const int n = parameters_.region_px >> parameters_.scale;
    return n * n;
  }
  // Poses equal to 1e-9 rad are one training pose.
  static double quantise(double pose) { return std::round(pose * 1e9) * 1e-9; }

  // The features of a region of finite CV_32F pixels.
  void features(const cv::Mat& pixels, std::vector<float>& c) const {
    cv::Mat low, high;
    haar_cell_features(pixels, parameters_.scale, low, high);
    c.resize(std::size_t(2 * cells()));
    const float* lo = low.ptr<float>();
    const float* hi = high.ptr<float>();
    if (!parameters_.normalise_shading) {
      for (int m = 0; m < cells(); ++m) {
        c[std::size_t(2 * m)] = lo[m];
        c[std::size_t(2 * m + 1)] = hi[m];
      }
      return;
    }
    cv::Mat around;  // ln |b_s| averaged over the 3 x 3 cells around each (the border replicated)
    cv::blur(low, around, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    const float* mean = around.ptr<float>();
    for (int m = 0; m < cells(); ++m) {
      c[std::size_t(2 * m)] = lo[m] - mean[m];
      c[std::size_t(2 * m + 1)] = hi[m] - lo[m];
    }
  }

  PoseModel learn_pose(double pose_rad, const std::vector<const TrainingView*>& views) const {
    const int n = cells(), shift = parameters_.augment_shift_px;
    std::vector<double> sum(std::size_t(2 * n), 0.0), sum2(std::size_t(2 * n), 0.0);
    std::vector<double> object_share(std::size_t(n), 0.0);
    int samples = 0;
    std::vector<float> c;
    for (const TrainingView* v : views) {
      cv::Mat pixels;
      v->image.convertTo(pixels, CV_32F);
      core::require(cv::checkRange(pixels), "training image", v->object_class, "has non-finite pixels");
      for (int dy = -shift; dy <= shift; ++dy) {
        for (int dx = -shift; dx <= shift; ++dx) {
          cv::Mat shifted;
          const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
          cv::warpAffine(pixels, shifted, m, pixels.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
          features(shifted, c);
          for (std::size_t i = 0; i < c.size(); ++i) {
            sum[i] += c[i];
            sum2[i] += double(c[i]) * c[i];
          }
          ++samples;
        }
      }
      // Object or background: the mask given, else Otsu's threshold of the grey values.
      cv::Mat mask = v->mask;
      if (mask.empty()) {
        cv::Mat grey;
        v->image.convertTo(grey, CV_8U);
        cv::threshold(grey, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
      }
      cv::Mat share;
      cv::resize(mask != 0, share, cv::Size(parameters_.region_px >> parameters_.scale, parameters_.region_px >> parameters_.scale),
                 0, 0, cv::INTER_AREA);
      for (int m = 0; m < n; ++m) object_share[std::size_t(m)] += share.ptr<std::uint8_t>()[m] / 255.0;
    }
    PoseModel pose;
    pose.pose_rad = pose_rad;
    pose.mean.resize(std::size_t(2 * n));
    pose.sigma.resize(std::size_t(2 * n));
    pose.object.resize(std::size_t(n));
    for (std::size_t i = 0; i < pose.mean.size(); ++i) {
      const double mean = sum[i] / samples;
      const double var = std::max(0.0, sum2[i] / samples - mean * mean);
      pose.mean[i] = float(mean);
      pose.sigma[i] = std::max(parameters_.min_sigma, float(std::sqrt(var)));
    }
    for (int m = 0; m < n; ++m) {
      pose.object[std::size_t(m)] = object_share[std::size_t(m)] / double(views.size()) >= parameters_.object_fraction;
    }
    pose.prepare();
    return pose;
  }

  // The unknown lighting gain g adds ln g to every feature (both are logarithms of linear
  // coefficients): its maximum-likelihood estimate over the object cells, clamped to +-ln 1.5;
  // 0 for the shading-normalised features, which no gain changes.
  float log_gain(const std::vector<float>& c, const std::vector<float>& mean, const std::vector<float>& inv_var,
                 const std::vector<std::uint8_t>& object) const {
    if (parameters_.normalise_shading) return 0.0f;
    double num = 0.0, den = 0.0;
    for (std::size_t m = 0; m < object.size(); ++m) {
      if (!object[m]) continue;
      for (std::size_t i = 2 * m; i < 2 * m + 2; ++i) {
        num += double(inv_var[i]) * (c[i] - mean[i]);
        den += inv_var[i];
      }
    }
    return den > 0.0 ? float(std::clamp(num / den, -0.405, 0.405)) : 0.0f;
  }

  // ln p(c | density) at the most likely gain, from the precomputed 1 / sigma and normalisers:
  // a training pose's (PoseModel) or one interpolated between two (Interpolated), which hold
  // the same members.
  template <typename Density>
  double log_likelihood(const std::vector<float>& c, const Density& d) const {
    const float lb = float(log_background_);
    const float g = log_gain(c, d.mean, d.inv_var, d.object);
    double ll = 0.0;
    for (std::size_t m = 0; m < d.object.size(); ++m) {
      if (!d.object[m]) {
        ll += lb;
        continue;
      }
      const std::size_t i = 2 * m;
      const float z0 = (c[i] - g - d.mean[i]) * d.inv_sigma[i];
      const float z1 = (c[i + 1] - g - d.mean[i + 1]) * d.inv_sigma[i + 1];
      ll += std::max(-0.5f * (z0 * z0 + z1 * z1) + d.log_norm[i] + d.log_norm[i + 1], lb);
    }
    return ll;
  }

  // The density a (1 - t) + b t between two training poses: means and deviations interpolated;
  // a cell is object when it is in both poses, or in the nearer one (whose density it takes).
  struct Interpolated {
    std::vector<float> mean, inv_sigma, inv_var, log_norm;
    std::vector<std::uint8_t> object;
  };
  void interpolate(const PoseModel& a, const PoseModel& b, double t, Interpolated& out) const {
    const float u = float(t), w = 1.0f - u;
    const PoseModel& nearer = t < 0.5 ? a : b;
    const std::size_t n = std::size_t(cells());
    out.mean.resize(2 * n), out.inv_sigma.resize(2 * n), out.inv_var.resize(2 * n), out.log_norm.resize(2 * n);
    out.object.resize(n);
    for (std::size_t m = 0; m < n; ++m) {
      const bool both = a.object[m] && b.object[m];
      out.object[m] = both || nearer.object[m];
      for (std::size_t i = 2 * m; i < 2 * m + 2; ++i) {
        out.mean[i] = both ? w * a.mean[i] + u * b.mean[i] : nearer.mean[i];
        const float sigma = both ? w * a.sigma[i] + u * b.sigma[i] : nearer.sigma[i];
        out.inv_sigma[i] = 1.0f / sigma;
        out.inv_var[i] = out.inv_sigma[i] * out.inv_sigma[i];
        out.log_norm[i] = -std::log(sigma) - 0.918938533f;
      }
    }
  }

  // The best pose between the neighbours of training pose j, by the interpolated densities and a
  // parabola through the best three, each interpolated pose at its best alignment (`aligned` is
  // the one pose j scored best at; c and log_prior hold every alignment's features and prior).
  // The score is the log-likelihood with the alignment's log-prior.
  PoseHypothesis refine(const std::vector<std::vector<float>>& c, const std::vector<double>& log_prior,
                        const std::vector<RegionAlignment>& alignments, std::size_t k, std::size_t j,
                        std::size_t aligned) const {
    const auto& poses = classes_[k].poses;
    const std::size_t n = poses.size();
    PoseHypothesis h;
    h.object_class = classes_[k].object_class;
    h.pose_rad = poses[j].pose_rad;
    h.score = log_likelihood(c[aligned], poses[j]) + log_prior[aligned];
    h.alignment = alignments[aligned];
    if (n < 2) return h;
    const int steps = parameters_.refine_steps;
    const std::size_t prev = (j + n - 1) % n, next = (j + 1) % n;
    const double span_prev = core::wrap_two_pi(poses[j].pose_rad - poses[prev].pose_rad);
    const double span_next = core::wrap_two_pi(poses[next].pose_rad - poses[j].pose_rad);
    // Offsets -steps..steps: negative toward prev, positive toward next.
    std::vector<double> ll(std::size_t(2 * steps + 1), -std::numeric_limits<double>::infinity());
    std::vector<std::size_t> at(ll.size(), aligned);
    // Every `stride`-th interpolated pose under every alignment, then the poses around the best of
    // those under its alignment (the alignments' scores change slowly with the pose).
    Interpolated density;
    const auto score = [&](int i, std::size_t first, std::size_t last) {
      interpolate(poses[j], i < 0 ? poses[prev] : poses[next], double(std::abs(i)) / steps, density);
      const auto s = std::size_t(i + steps);
      for (std::size_t a = first; a < last; ++a) {
        const double value = log_likelihood(c[a], density) + log_prior[a];
        if (value > ll[s]) ll[s] = value, at[s] = a;
      }
    };
    const int stride = c.size() > 1 ? std::min(4, steps) : 1;
    for (int i = -steps; i <= steps; i += stride) score(i, 0, c.size());
    if (steps % stride != 0) score(steps, 0, c.size());
    const auto coarse = std::size_t(std::max_element(ll.begin(), ll.end()) - ll.begin());
    const std::size_t a = at[coarse];
    const int around = int(coarse) - steps;
    for (int i = std::max(-steps, around - stride + 1); i <= std::min(steps, around + stride - 1); ++i) {
      if (!std::isfinite(ll[std::size_t(i + steps)])) score(i, a, a + 1);
    }
    const auto best = std::size_t(std::max_element(ll.begin(), ll.end()) - ll.begin());
    const int i = int(best) - steps;
    double offset = i;
    if (best > 0 && best + 1 < ll.size()) {
      const double y0 = ll[best - 1], y1 = ll[best], y2 = ll[best + 1];
      const double denominator = y0 - 2.0 * y1 + y2;
      if (denominator < 0.0) offset += std::clamp(0.5 * (y0 - y2) / denominator, -0.5, 0.5);
    }
    const double angle = offset < 0 ? offset / steps * span_prev : offset / steps * span_next;
    h.pose_rad = core::wrap_two_pi(poses[j].pose_rad + angle);
    h.score = ll[best];
    h.alignment = alignments[at[best]];
    return h;
  }

  WaveletClassifierParameters parameters_;
  std::vector<ClassModel> classes_;
  double log_background_ = 0.0;
};

}  // namespace activesense::classify
