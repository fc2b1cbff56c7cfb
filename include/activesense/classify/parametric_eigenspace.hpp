#pragma once
/// \file
/// A second pose classifier behind the PoseClassifier interface, and the wavelet classifier's
/// peer on turntable data (docs/classify.md): the parametric eigenspace of Murase and Nayar
/// (1995). Every view is resized to 64 x 64 and normalised to unit length (brightness
/// normalisation); the universal eigenspace is cv::PCA's first `dimensions` components; a region
/// is classified by the nearest training view in the eigenspace, and its pose refined on the
/// manifold: the nearest point on the two segments from that view to its neighbouring poses.
/// Not persistent (train it from the views).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"

namespace activesense::classify {

/// The parametric eigenspace classifier. Not thread-safe while training; classify() is const.
class ParametricEigenspace final : public PoseClassifier {
 public:
  explicit ParametricEigenspace(int dimensions = 20, cv::Size region = {128, 128})
      : dimensions_(dimensions), region_(region) {}

  cv::Size region_size() const override { return region_; }

  void train(const std::vector<TrainingView>& views) override {
    core::require(!views.empty(), "views", 0, "must not be empty");
    cv::Mat data(int(views.size()), side * side, CV_32F);
    entries_.clear();
    for (std::size_t i = 0; i < views.size(); ++i) {
      normalised(views[i].image).copyTo(data.row(int(i)));
      entries_.push_back({views[i].object_class, core::wrap_two_pi(views[i].pose_rad), {}});
    }
    pca_ = cv::PCA(data, cv::noArray(), cv::PCA::DATA_AS_ROW, std::min(dimensions_, data.rows));
    for (std::size_t i = 0; i < views.size(); ++i) entries_[i].point = pca_.project(data.row(int(i)));
    // Each class' views by pose, for the manifold's neighbours.
    by_class_.clear();
    for (std::size_t i = 0; i < entries_.size(); ++i) by_class_[entries_[i].object_class].push_back(i);
    for (auto& [c, list] : by_class_) {
      std::sort(list.begin(), list.end(), [&](std::size_t a, std::size_t b) { return entries_[a].pose < entries_[b].pose; });
    }
  }

  Classification classify(const cv::Mat& region) const override {
    Classification result;
    if (entries_.empty()) return result;
    if (region.empty() || region.channels() != 1) {
      result.status = ClassifyStatus::invalid_image;
      return result;
    }
    if (region.size() != region_) {
      result.status = ClassifyStatus::wrong_size;
      return result;
    }
    const cv::Mat point = pca_.project(normalised(region));
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const double d = cv::norm(point, entries_[i].point, cv::NORM_L2SQR);
      if (d < best_d) best_d = d, best = i;
    }
    // The nearest point on the segments to the neighbouring poses of the same class.
    const auto& list = by_class_.at(entries_[best].object_class);
    const std::size_t n = list.size();
    const std::size_t at = std::size_t(std::find(list.begin(), list.end(), best) - list.begin());
    double pose = entries_[best].pose, distance = best_d;
    for (const std::size_t neighbour : {list[(at + n - 1) % n], list[(at + 1) % n]}) {
      if (n < 2) break;
      const cv::Mat a = entries_[best].point, b = entries_[neighbour].point;
      const cv::Mat ab = b - a;
      const double t = std::clamp(cv::Mat(point - a).dot(ab) / std::max(ab.dot(ab), 1e-30), 0.0, 1.0);
      const double d = cv::norm(point, cv::Mat(a + t * ab), cv::NORM_L2SQR);
      if (d < distance) {
        distance = d;
        const double span = core::circular_difference(entries_[neighbour].pose, entries_[best].pose);
        pose = core::wrap_two_pi(entries_[best].pose + t * span);
      }
    }
    result.status = ClassifyStatus::ok;
    result.hypotheses.push_back({entries_[best].object_class, pose, -distance, 1.0, {}});
    return result;
  }

 private:
  static constexpr int side = 64;
  struct Entry {
    int object_class;
    double pose;
    cv::Mat point;
  };
  static cv::Mat normalised(const cv::Mat& image) {
    cv::Mat small, f;
    cv::resize(image, small, cv::Size(side, side), 0, 0, cv::INTER_AREA);
    small.convertTo(f, CV_32F);
    f = f.reshape(1, 1);
    const double norm = cv::norm(f);
    return norm > 0 ? cv::Mat(f / norm) : f;
  }
  int dimensions_;
  cv::Size region_;
  cv::PCA pca_;
  std::vector<Entry> entries_;
  std::map<int, std::vector<std::size_t>> by_class_;
};

}  // namespace activesense::classify
