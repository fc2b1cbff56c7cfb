// The report of a simulated gripping run: every frame's estimate beside the ground truth
// (frames.csv, from which examples/python/plot_figures.py draws the zoom levels, the position
// uncertainty and the distance over time, and with summary.json's scene the top view of the
// robot's path), the camera views with the tracker's regions at key moments (PNG), and
// summary.json.
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "activesense/activesense.hpp"
#include "activesense/sim/world.hpp"

namespace demo {

namespace as = activesense;

// A number for summary.json: 6 significant digits, null when not finite.
inline std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

struct FrameRow {
  as::task::FrameRecord record;
  as::sim::GroundTruth truth;
};

// Records a run frame by frame; writes the report folder at the end.
class RunRecorder {
 public:
  RunRecorder(as::sim::World& world, std::string folder) : world_(world), folder_(std::move(folder)) {}

  void add(const as::task::FrameRecord& r, const as::hw::StereoFrame& frame) {
    rows_.push_back({r, world_.truth()});
    // Key moments: the first tracked frame, and the first frame of every later phase.
    if (r.phase != last_phase_ || rows_.size() == 1) {
      last_phase_ = r.phase;
      snapshot(r, frame, std::to_string(snapshots_++) + "_" + as::task::to_string(r.phase));
    }
  }

  const std::vector<FrameRow>& rows() const { return rows_; }

  // summary.json's "scene", for the top view: the object's centre, yaw and semi-axes on its
  // stand, the headings from which the base sees each grippable pose, where the object is at the
  // end (carried and placed, or knocked over), and the robot's start pose.
  std::string scene_json() const {
    const auto number = json_number;
    const auto& parameters = world_.parameters();
    const auto& object = parameters.object;
    const double yaw = parameters.object_pose.yaw_rad;
    std::string grip_from;
    for (const double g : object.grip_poses_rad) {
      // The base sees pose g when its heading is yaw - g: it stands on the opposite side.
      grip_from += (grip_from.empty() ? "" : ", ") + number(as::core::rad_to_deg(yaw - g + as::core::pi<double>));
    }
    const Eigen::Vector2d end = world_.scene().object_xy();
    const auto start = parameters.robot_start;
    return "{\"object_x_m\": " + number(parameters.object_pose.x_m) + ", \"object_y_m\": " +
           number(parameters.object_pose.y_m) + ", \"object_yaw_deg\": " + number(as::core::rad_to_deg(yaw)) +
           ", \"semi_axis_x_m\": " + number(object.semi_axis_x_m) + ", \"semi_axis_y_m\": " +
           number(object.semi_axis_y_m) + ", \"grip_from_deg\": [" + grip_from + "], \"object_end_x_m\": " +
           number(end.x()) + ", \"object_end_y_m\": " + number(end.y()) + ", \"start_x_m\": " + number(start.x_m) +
           ", \"start_y_m\": " + number(start.y_m) + ", \"start_yaw_deg\": " +
           number(as::core::rad_to_deg(start.yaw_rad)) + "}";
  }

  void finish() {
    namespace fs = std::filesystem;
    fs::create_directories(folder_);
    std::ofstream csv(folder_ + "/frames.csv");
    csv << "t_s,phase,target,est_x_m,est_y_m,est_z_m,true_x_m,true_y_m,true_z_m,error_mm,sd_mm,distance_est_m,"
           "distance_true_m,focal_left_px,focal_right_px,robot_x_m,robot_y_m,robot_yaw_deg,zoom_bound,odometry_x_m,"
           "odometry_y_m\n";
    // The odometry in the world's frame: from the start pose, where it began.
    const auto start = world_.parameters().robot_start;
    for (const auto& row : rows_) {
      const auto& r = row.record;
      const Eigen::Vector3d truth = row.truth.object_in_head;
      const double e = (r.position - truth).norm();
      const double true_distance = std::hypot(truth.x(), truth.y());
      const auto& o = r.odometry;
      const double odometry_x = start.x_m + std::cos(start.yaw_rad) * o.x_m - std::sin(start.yaw_rad) * o.y_m;
      const double odometry_y = start.y_m + std::sin(start.yaw_rad) * o.x_m + std::cos(start.yaw_rad) * o.y_m;
      char line[512];
      std::snprintf(line, sizeof line,
                    "%.3f,%s,%s,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.2f,%.2f,%.4f,%.4f,%.1f,%.1f,%.4f,%.4f,%.2f,%s,%.4f,%.4f\n",
                    r.stamp.seconds(), as::task::to_string(r.phase), as::task::to_string(r.target), r.position.x(),
                    r.position.y(), r.position.z(), truth.x(), truth.y(), truth.z(), 1000.0 * e,
                    1000.0 * r.position_sd_m, r.distance_m, true_distance, r.focal_left_px, r.focal_right_px,
                    row.truth.robot.x_m, row.truth.robot.y_m, as::core::rad_to_deg(row.truth.robot.yaw_rad),
                    r.zoom_bound ? as::zoom::to_string(*r.zoom_bound) : "", odometry_x, odometry_y);
      csv << line;
    }
    // The charts: examples/python/plot_figures.py run frames.csv, top summary.json frames.csv.
  }

 private:
  void snapshot(const as::task::FrameRecord& r, const as::hw::StereoFrame& frame, const std::string& name) {
    std::array<cv::Mat, 2> views;
    const std::array<const cv::Mat*, 2> images{&frame.left, &frame.right};
    for (int i = 0; i < 2; ++i) {
      cv::cvtColor(*images[std::size_t(i)], views[std::size_t(i)], cv::COLOR_GRAY2BGR);
      const auto& p = r.image_position[std::size_t(i)];
      const double half = 0.5 * r.template_px;
      const cv::Scalar colour = r.tracking[std::size_t(i)] ? cv::Scalar(40, 200, 40) : cv::Scalar(40, 40, 220);
      cv::rectangle(views[std::size_t(i)], cv::Point2d(p.x() - half, p.y() - half), cv::Point2d(p.x() + half, p.y() + half),
                    colour, 2, cv::LINE_AA);
      char text[160];
      std::snprintf(text, sizeof text, "%s  %s  f=%.0f px  t=%.2f s", i == 0 ? "left" : "right", as::task::to_string(r.phase),
                    i == 0 ? r.focal_left_px : r.focal_right_px, r.stamp.seconds());
      cv::putText(views[std::size_t(i)], text, {10, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 255, 255), 2, cv::LINE_AA);
    }
    cv::Mat both;
    cv::hconcat(views[0], views[1], both);
    cv::imwrite(folder_ + "/views_" + name + ".png", both);
  }

  as::sim::World& world_;
  std::string folder_;
  std::vector<FrameRow> rows_;
  as::task::Phase last_phase_ = as::task::Phase::select_target;
  int snapshots_ = 0;
};

inline void print_summary(const as::task::TaskReport& report, const as::sim::GroundTruth& truth,
                          const as::sim::ObjectParameters& object, const RunRecorder& recorder, double wall_s) {
  std::printf("\n== summary ==\n%s after %d frames (%.1f s simulated, %.1f s wall)\n",
              report.success ? "SUCCESS: the object was gripped and placed" : ("FAILED: " + report.failure_message()).c_str(),
              report.frames, recorder.rows().empty() ? 0.0 : recorder.rows().back().record.stamp.seconds(), wall_s);
  std::printf("%-16s %10s\n", "phase", "duration_s");
  for (const auto& span : report.phases) {
    std::printf("%-16s %10.2f\n", as::task::to_string(span.phase), as::core::seconds_between(span.start, span.end));
  }
  if (report.target_lost()) {
    std::printf("target lost in phase %s (%s)\n", as::task::to_string(report.failure->phase),
                as::task::early_phase(report.failure->phase) ? "early" : "late");
  } else {
    std::printf("target not lost\n");
  }
  if (std::isfinite(report.classified_pose_rad)) {
    std::printf("classified pose %.1f deg (class %d, confidence %.2f; the object is the %s, class %d)\n",
                as::core::rad_to_deg(report.classified_pose_rad), report.object_class,
                report.classification.best().confidence, object.name.c_str(), object.object_class);
  }
  if (std::isfinite(report.planned_action_rad)) {
    std::printf("planned move around the object %.1f deg, moved %.1f deg\n",
                as::core::rad_to_deg(as::core::wrap_pi(report.planned_action_rad)),
                -as::core::rad_to_deg(report.circled_rad));
  }
  std::printf("final grip angle error (truth) %.1f deg (acceptable within %.0f); the object's axis %.1f mm inside the "
              "gripper's mouth (truth)\n",
              as::core::rad_to_deg(truth.grip_angle_error_rad), as::core::rad_to_deg(object.grip_acceptance_rad),
              1000.0 * truth.grip_position_m);
  if (report.gripper.holding || std::isfinite(report.gripper.grip_position_m)) {
    std::printf("grip position %.1f mm (ideal 80 mm)\n", 1000.0 * report.gripper.grip_position_m);
  }
  if (truth.knocked_over) std::printf("the robot knocked the object off its stand (truth)\n");
  if (truth.blocked_steps > 0) {
    std::printf("the stand or the object stopped the base in %llu steps (truth)\n",
                static_cast<unsigned long long>(truth.blocked_steps));
  }
}

// summary.json in the report folder: the figures print_summary prints, for scripts (numbers in
// degrees, millimetres and seconds; null where the run has none).
inline void write_summary_json(const std::string& folder, const as::task::TaskReport& report,
                               const as::sim::GroundTruth& truth, const as::sim::ObjectParameters& object,
                               const RunRecorder& recorder, double wall_s) {
  const auto number = json_number;
  const auto quoted = [](const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
      if (c == '"' || c == '\\') out += '\\';
      if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
    return out + "\"";
  };
  const auto deg = [](double rad) { return as::core::rad_to_deg(rad); };
  std::ofstream out(folder + "/summary.json");
  out << "{\n  \"success\": " << (report.success ? "true" : "false")
      << ",\n  \"failure\": " << (report.failure ? quoted(report.failure_message()) : "null")
      << ",\n  \"frames\": " << report.frames
      << ",\n  \"simulated_s\": " << number(recorder.rows().empty() ? 0.0 : recorder.rows().back().record.stamp.seconds())
      << ",\n  \"wall_s\": " << number(wall_s) << ",\n  \"phases\": [";
  for (std::size_t i = 0; i < report.phases.size(); ++i) {
    const auto& span = report.phases[i];
    out << (i ? ", " : "") << "{\"phase\": " << quoted(as::task::to_string(span.phase))
        << ", \"duration_s\": " << number(as::core::seconds_between(span.start, span.end)) << "}";
  }
  out << "],\n  \"target_lost_in\": "
      << (report.target_lost() ? quoted(as::task::to_string(report.failure->phase)) : "null")
      << ",\n  \"classified_pose_deg\": " << number(deg(report.classified_pose_rad))
      << ",\n  \"object_class\": " << report.object_class << ",\n  \"object\": " << quoted(object.name)
      << ",\n  \"true_class\": " << object.object_class
      << ",\n  \"planned_move_deg\": " << number(deg(as::core::wrap_pi(report.planned_action_rad)))
      << ",\n  \"moved_deg\": " << number(-deg(report.circled_rad))
      << ",\n  \"grip_angle_error_deg\": " << number(deg(truth.grip_angle_error_rad))
      << ",\n  \"axis_in_mouth_mm\": " << number(1000.0 * truth.grip_position_m)
      << ",\n  \"grip_position_mm\": " << number(1000.0 * report.gripper.grip_position_m)
      << ",\n  \"knocked_over\": " << (truth.knocked_over ? "true" : "false")
      << ",\n  \"blocked_steps\": " << truth.blocked_steps << ",\n  \"scene\": " << recorder.scene_json() << "\n}\n";
}

}  // namespace demo
