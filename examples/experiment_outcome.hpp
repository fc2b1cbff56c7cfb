// grip_experiment's runs and what each came to, and their CSV file (experiments.csv; the grip
// planning sessions' poses in planning.csv): one row
// per run with every field the figures are computed from, written so that reading it back gives
// the same values (17 significant digits for the figures' fields, 10 for the start and yaws),
// so that `grip_experiment --merge` of shards' files makes the same figures and the same file as
// one unsharded run. Only grip_experiment includes it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "activesense/core/angles.hpp"
#include "activesense/core/error.hpp"
#include "activesense/hw/base.hpp"
#include "activesense/task/phase.hpp"
#include "study_statistics.hpp"

namespace study {

namespace as = activesense;

/// One gripping run of the experiment: its series, run and attempt (an early loss is repeated),
/// the object (an index into the experiment's objects), the arm (an index into the study's arms:
/// how it zooms, what it switches off), the start and the object's yaw, and the seed of its
/// world's noise.
struct Experiment {
  int series = 0, run = 0, attempt = 0;
  std::size_t object = 0, arm = 0;
  as::hw::Pose2 start;
  double object_yaw_rad = 0.0;
  std::uint64_t seed = 0;
};

/// What a run came to, measured as the paper measured it (docs/experiment.md).
struct Outcome {
  Experiment experiment;
  bool success = false, lost = false, early_loss = false, grip_attempted = false, knocked_over = false;
  int classified_class = -1;  ///< -1: not classified
  std::string failure;
  as::task::Phase lost_in = as::task::Phase::select_target;
  double true_distance_m = not_measured, measured_distance_m = not_measured;
  double pose_error_deg = not_measured, planning_error_deg = not_measured, grip_angle_error_deg = not_measured,
         grip_position_mm = not_measured;
  /// Summed over the stereo frames before classification: the estimated axis against the true
  /// one (the tracked point plus the nominal radius), and the tracked point against the true
  /// surface point the left camera's tracked pixel sees (Scene::trace).
  double squared_position_error_m2 = 0.0, squared_surface_error_m2 = 0.0;
  int position_frames = 0, surface_frames = 0, frames = 0;

  /// The run's RMS 3-D error at the true surface point before classification, m.
  double surface_error_m() const {
    return surface_frames > 0 ? std::sqrt(squared_surface_error_m2 / surface_frames) : not_measured;
  }
};

inline constexpr const char* outcome_columns =
    "series,run,attempt,object,classified_class,arm,start_x_m,start_y_m,start_yaw_deg,object_yaw_deg,seed,"
    "success,early_loss,late_loss,lost_in,true_distance_m,measured_distance_m,pose_error_deg,planning_error_deg,"
    "grip_angle_error_deg,grip_position_mm,knocked_over,grip_attempted,position_frames,squared_position_error_m2,"
    "surface_frames,squared_surface_error_m2,surface_error_m,frames,failure";

namespace detail {

inline std::string number(double value, int digits) {
  if (std::isnan(value)) return "nan";
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

// The CSV fields of one line: comma-separated, the last one (the failure) in double quotes with
// "" for a quote.
inline std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

}  // namespace detail

/// Writes the header and one row per outcome; `object_names[o.experiment.object]` names the
/// object, `arm_names[o.experiment.arm]` the arm.
inline void write_outcomes(std::ostream& csv, const std::vector<Outcome>& outcomes,
                           const std::vector<std::string>& object_names, const std::vector<std::string>& arm_names) {
  using detail::number;
  csv << outcome_columns << "\n";
  for (const auto& o : outcomes) {
    const auto& e = o.experiment;
    std::string failure;
    for (const char c : o.failure) failure += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    csv << e.series + 1 << ',' << e.run + 1 << ',' << e.attempt << ',' << object_names.at(e.object) << ','
        << o.classified_class << ',' << arm_names.at(e.arm) << ',' << number(e.start.x_m, 10) << ','
        << number(e.start.y_m, 10) << ',' << number(as::core::rad_to_deg(e.start.yaw_rad), 10) << ','
        << number(as::core::rad_to_deg(e.object_yaw_rad), 10) << ',' << e.seed << ',' << int(o.success) << ','
        << int(o.early_loss) << ',' << int(o.lost && !o.early_loss) << ','
        << (o.lost ? as::task::to_string(o.lost_in) : "") << ',' << number(o.true_distance_m, 17) << ','
        << number(o.measured_distance_m, 17) << ',' << number(o.pose_error_deg, 17) << ','
        << number(o.planning_error_deg, 17) << ',' << number(o.grip_angle_error_deg, 17) << ','
        << number(o.grip_position_mm, 17) << ',' << int(o.knocked_over) << ',' << int(o.grip_attempted) << ','
        << o.position_frames << ',' << number(o.squared_position_error_m2, 17) << ',' << o.surface_frames << ','
        << number(o.squared_surface_error_m2, 17) << ',' << number(o.surface_error_m(), 17) << ',' << o.frames
        << ",\"" << failure << "\"\n";
  }
}

/// The outcomes of a file write_outcomes() wrote, their objects looked up in `object_names` and
/// their arms in `arm_names`. Throws core::ParseError naming the file and line for anything else.
inline std::vector<Outcome> read_outcomes(const std::string& file, const std::vector<std::string>& object_names,
                                          const std::vector<std::string>& arm_names) {
  std::ifstream in(file);
  if (!in) throw as::core::ParseError(file, 0, "cannot be opened");
  std::string line;
  if (!std::getline(in, line) || line != outcome_columns) {
    throw as::core::ParseError(file, 1, "is not an experiments.csv of this version (its header differs)");
  }
  std::vector<Outcome> outcomes;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto fields = detail::split_line(line);
    const auto fail = [&](const std::string& why) { throw as::core::ParseError(file, number, why); };
    if (fields.size() != 30) fail("has " + std::to_string(fields.size()) + " fields, not 30");
    std::size_t k = 0;
    const auto real = [&]() {
      const std::string& f = fields[k++];
      if (f == "nan") return not_measured;
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || *end != '\0' || !std::isfinite(v)) fail("field " + std::to_string(k) + " is not a number: '" + f + "'");
      return v;
    };
    const auto integer = [&](long long lo, long long hi) {
      const double v = real();
      if (!(v >= double(lo) && v <= double(hi)) || v != std::floor(v)) {
        fail("field " + std::to_string(k) + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      }
      return (long long)v;
    };
    const auto flag = [&]() { return integer(0, 1) == 1; };
    Outcome o;
    auto& e = o.experiment;
    e.series = int(integer(1, 1000000)) - 1;
    e.run = int(integer(1, 1000000)) - 1;
    e.attempt = int(integer(0, 1000));
    const auto index_of = [&](const std::vector<std::string>& names, const char* what) {
      const std::string& name = fields[k++];
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) fail(std::string("names ") + what + " not in the experiment: '" + name + "'");
      return std::size_t(it - names.begin());
    };
    e.object = index_of(object_names, "an object");
    o.classified_class = int(integer(-1, 1000000));
    e.arm = index_of(arm_names, "an arm");
    e.start.x_m = real();
    e.start.y_m = real();
    e.start.yaw_rad = as::core::deg_to_rad(real());
    e.object_yaw_rad = as::core::deg_to_rad(real());
    {
      const std::string& f = fields[k++];
      char* end = nullptr;
      e.seed = std::strtoull(f.c_str(), &end, 10);
      if (f.empty() || *end != '\0' || f[0] == '-') fail("the seed is not an unsigned integer: '" + f + "'");
    }
    o.success = flag();
    o.early_loss = flag();
    const bool late_loss = flag();
    const std::string& lost_in = fields[k++];
    o.lost = !lost_in.empty();
    if (o.lost) {
      bool known = false;
      for (int p = 0; p <= int(as::task::Phase::failed); ++p) {
        if (lost_in == as::task::to_string(as::task::Phase(p))) o.lost_in = as::task::Phase(p), known = true;
      }
      if (!known) fail("lost_in names no phase: '" + lost_in + "'");
    }
    if (late_loss != (o.lost && !o.early_loss)) fail("late_loss disagrees with lost_in and early_loss");
    o.true_distance_m = real();
    o.measured_distance_m = real();
    o.pose_error_deg = real();
    o.planning_error_deg = real();
    o.grip_angle_error_deg = real();
    o.grip_position_mm = real();
    o.knocked_over = flag();
    o.grip_attempted = flag();
    o.position_frames = int(integer(0, 100000000));
    o.squared_position_error_m2 = real();
    o.surface_frames = int(integer(0, 100000000));
    o.squared_surface_error_m2 = real();
    ++k;  // surface_error_m: computed from the two before it
    o.frames = int(integer(0, 100000000));
    o.failure = fields[k++];
    outcomes.push_back(std::move(o));
  }
  return outcomes;
}

/// One pose of one grip-planning session (grip_experiment --planning-sessions): the session's
/// policy asked for the pose of one object, as a run asks it for the classified pose.
struct PlanningRow {
  int session = 0;
  std::size_t object = 0;
  double pose_deg = 0.0;
  bool planned = false;                ///< the policy had an action for the pose
  double error_deg = not_measured;     ///< the pose after the action less the nearest grip pose
  bool closer_side = false;            ///< the action goes to the grip pose the shorter way round
  double movement_deg = not_measured;  ///< |action|: how far round the object the robot goes
};

inline constexpr const char* planning_columns = "session,object,pose_deg,planned,error_deg,closer_side,movement_deg";

/// Writes the header and one row per pose (planning.csv), exactly as read_planning reads it.
inline void write_planning(std::ostream& csv, const std::vector<PlanningRow>& rows,
                           const std::vector<std::string>& object_names) {
  csv << planning_columns << "\n";
  for (const auto& r : rows) {
    csv << r.session + 1 << ',' << object_names.at(r.object) << ',' << detail::number(r.pose_deg, 17) << ','
        << int(r.planned) << ',' << detail::number(r.error_deg, 17) << ',' << int(r.closer_side) << ','
        << detail::number(r.movement_deg, 17) << "\n";
  }
}

/// The rows of a planning.csv; core::ParseError naming the file and line for anything else.
inline std::vector<PlanningRow> read_planning(const std::string& file, const std::vector<std::string>& object_names) {
  std::ifstream in(file);
  if (!in) throw as::core::ParseError(file, 0, "cannot be opened");
  std::string line;
  if (!std::getline(in, line) || line != planning_columns) {
    throw as::core::ParseError(file, 1, "is not a planning.csv of this version (its header differs)");
  }
  std::vector<PlanningRow> rows;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto fields = detail::split_line(line);
    const auto fail = [&](const std::string& why) { throw as::core::ParseError(file, number, why); };
    if (fields.size() != 7) fail("has " + std::to_string(fields.size()) + " fields, not 7");
    const auto real = [&](std::size_t k) {
      if (fields[k] == "nan") return not_measured;
      char* end = nullptr;
      const double v = std::strtod(fields[k].c_str(), &end);
      if (fields[k].empty() || *end != '\0' || !std::isfinite(v)) fail("field " + std::to_string(k + 1) + " is not a number");
      return v;
    };
    const auto flag = [&](std::size_t k) {
      if (fields[k] != "0" && fields[k] != "1") fail("field " + std::to_string(k + 1) + " must be 0 or 1");
      return fields[k] == "1";
    };
    PlanningRow r;
    const double session = real(0);
    if (!(session >= 1.0 && session <= 1000.0) || session != std::floor(session)) fail("the session must be in [1, 1000]");
    r.session = int(session) - 1;
    const auto it = std::find(object_names.begin(), object_names.end(), fields[1]);
    if (it == object_names.end()) fail("names an object not in the experiment: '" + fields[1] + "'");
    r.object = std::size_t(it - object_names.begin());
    r.pose_deg = real(2);
    r.planned = flag(3);
    r.error_deg = real(4);
    r.closer_side = flag(5);
    r.movement_deg = real(6);
    if (r.planned != std::isfinite(r.error_deg)) fail("a planned pose has an error, an unplanned one none");
    rows.push_back(r);
  }
  return rows;
}

}  // namespace study
