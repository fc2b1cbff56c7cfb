// activesense_head_description: prints the stereo head's URDF (head_description.hpp) for
// robot_description, from the same figures activesense_node reads: its parameter file, and
// options that override it. In a launch file (rosrun finds the program in the build tree's
// package folder and in an installed lib/activesense alike; $(find) names only share/):
//   <param name="robot_description"
//          command="rosrun activesense activesense_head_description --parameters $(arg parameters)"/>
// Exit status: 0 done, 1 a file that cannot be read or a head that cannot be described, 2 a
// usage error (as the programs of examples/).

#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "activesense/core/angles.hpp"
#include "activesense/core/yaml_file.hpp"
#include "activesense/ros/head_description.hpp"
#include "activesense/version.hpp"

namespace as = activesense;

namespace {

// The head's keys of activesense_node's parameter file (rosparam YAML: a map of the node's
// private parameters), where present.
struct HeadFigures {
  double baseline_m = 0.30;
  as::geometry::HeadJointLimits<double> limits;
};

void read_parameters(const std::string& file, HeadFigures& figures) {
  as::core::read_yaml_file(file, [&](const YAML::Node& root) {
    const as::core::FileKey key{file, ""};
    if (!root.IsMap()) key.fail("(the file)", "must be a map of activesense_node's parameters");
    figures.baseline_m = key.number_or(root, "head_baseline_m", figures.baseline_m, 1e-3, 10.0);
    auto& l = figures.limits;
    const auto degrees = [&](const char* name, double& rad) {
      rad = as::core::deg_to_rad(key.number_or(root, name, as::core::rad_to_deg(rad), -180.0, 180.0));
    };
    degrees("tilt_min_deg", l.tilt_min_rad);
    degrees("tilt_max_deg", l.tilt_max_rad);
    degrees("vergence_min_deg", l.vergence_min_rad);
    degrees("vergence_max_deg", l.vergence_max_rad);
    return 0;
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Prints the ActiveSense stereo head's URDF (robot_description)."};
  app.set_version_flag("--version", "ActiveSense " + as::version_string());
  std::string parameters, output, prefix;
  std::optional<double> baseline, tilt_min, tilt_max, vergence_min, vergence_max;
  double speed_deg_s = 90.0;
  app.add_option("--parameters", parameters, "activesense_node's parameter file (YAML): its head_baseline_m, "
                                             "tilt_min_deg, tilt_max_deg, vergence_min_deg, vergence_max_deg")
      ->check(CLI::ExistingFile);
  app.add_option("--baseline-m", baseline, "distance between the vergence axes [0.30]")
      ->check(CLI::Range(1e-3, 10.0));
  app.add_option("--tilt-min-deg", tilt_min, "[-60]")->check(CLI::Range(-180.0, 180.0));
  app.add_option("--tilt-max-deg", tilt_max, "[60]")->check(CLI::Range(-180.0, 180.0));
  app.add_option("--vergence-min-deg", vergence_min, "[-45]")->check(CLI::Range(-180.0, 180.0));
  app.add_option("--vergence-max-deg", vergence_max, "[45]")->check(CLI::Range(-180.0, 180.0));
  app.add_option("--max-speed-deg-s", speed_deg_s, "the joints' speed limit (URDF's velocity)")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 1e4));
  app.add_option("--prefix", prefix, "put before every link name (several robots in one TF tree)");
  app.add_option("-o,--output", output, "write to this file instead of the standard output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    HeadFigures figures;
    if (!parameters.empty()) read_parameters(parameters, figures);
    const auto set = [](const std::optional<double>& deg, double& rad) {
      if (deg) rad = as::core::deg_to_rad(*deg);
    };
    if (baseline) figures.baseline_m = *baseline;
    set(tilt_min, figures.limits.tilt_min_rad);
    set(tilt_max, figures.limits.tilt_max_rad);
    set(vergence_min, figures.limits.vergence_min_rad);
    set(vergence_max, figures.limits.vergence_max_rad);
    as::ros::HeadDescriptionOptions options;
    options.links = options.links.with_prefix(prefix);
    options.max_joint_speed_rad_s = as::core::deg_to_rad(speed_deg_s);
    const std::string urdf =
        as::ros::head_urdf(as::geometry::StereoHead<double>(figures.baseline_m, figures.limits), options);
    if (output.empty()) {
      std::cout << urdf << std::flush;
      return std::cout ? 0 : 1;
    }
    std::ofstream out(output);
    out << urdf;
    out.close();
    if (!out) throw as::core::ParseError(output, 0, "cannot be written");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "activesense_head_description: %s\n", e.what());
    return 1;
  }
}
