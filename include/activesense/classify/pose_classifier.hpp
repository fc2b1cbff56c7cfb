#pragma once
/// \file
/// The pose classifier's interface (section 2.2 of the paper): an image region of the object in
/// -> ranked hypotheses of its class and its pose, the rotation about the vertical axis relative
/// to the line of sight. The paper uses the wavelet classifier of Grzegorzek et al. (2003) and
/// says that others can be used: implement PoseClassifier.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "activesense/classify/region_alignment.hpp"

namespace activesense::classify {

/// Why a classification has no hypotheses.
enum class ClassifyStatus {
  ok,
  empty_model,    ///< nothing was trained
  wrong_size,     ///< the region is not the size the model was trained at
  invalid_image,  ///< empty, not single-channel 8-bit or float, or with non-finite pixels
};

inline const char* to_string(ClassifyStatus status) {
  switch (status) {
    case ClassifyStatus::ok: return "ok";
    case ClassifyStatus::empty_model: return "empty_model";
    case ClassifyStatus::wrong_size: return "wrong_size";
    case ClassifyStatus::invalid_image: return "invalid_image";
  }
  return "unknown";
}

/// One answer: class, pose (radians, [0, 2 pi)), the classifier's score (higher is better; for
/// the wavelet classifier the log-likelihood), and a confidence in [0, 1] (the share of the
/// posterior mass this hypothesis holds among all that were scored), and where the object lies
/// in the region against the training views (the aligned default from a classifier that does
/// not search alignments).
struct PoseHypothesis {
  int object_class = -1;
  double pose_rad = 0.0;
  double score = 0.0;
  double confidence = 0.0;
  RegionAlignment alignment;
};

/// Ranked hypotheses, best first. Several when the object looks alike from several sides
/// (the grip planner must know about such ambiguity).
struct Classification {
  ClassifyStatus status = ClassifyStatus::empty_model;
  std::vector<PoseHypothesis> hypotheses;

  bool ok() const { return status == ClassifyStatus::ok && !hypotheses.empty(); }
  const PoseHypothesis& best() const { return hypotheses.front(); }
};

/// A training image: a turntable view of one object at a known pose. `mask` (optional, 8-bit,
/// same size, non-zero on the object) says which pixels are the object; without it the
/// classifier separates object from background itself.
struct TrainingView {
  cv::Mat image;
  int object_class = 0;
  double pose_rad = 0.0;
  cv::Mat mask;
};

/// A classifier of object class and pose.
class PoseClassifier {
 public:
  virtual ~PoseClassifier() = default;
  /// Learns from turntable views; replaces what was learned before. Throws
  /// core::InvalidArgument for views it cannot use (empty, wrong size, non-finite pose).
  virtual void train(const std::vector<TrainingView>& views) = 0;
  /// Classifies one region; never throws for bad input (a status says what was wrong).
  virtual Classification classify(const cv::Mat& region) const = 0;
  /// The region size the classifier expects.
  virtual cv::Size region_size() const = 0;
};

}  // namespace activesense::classify
