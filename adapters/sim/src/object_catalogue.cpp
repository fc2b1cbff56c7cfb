#include "activesense/sim/object_catalogue.hpp"

#include "activesense/core/angles.hpp"
#include "activesense/core/error.hpp"

namespace activesense::sim {

ObjectParameters bottle() { return ObjectParameters{}; }

ObjectParameters can() {
  ObjectParameters o;
  o.name = "can";
  o.object_class = 2;
  o.semi_axis_x_m = 0.038;
  o.semi_axis_y_m = 0.035;
  o.height_m = 0.12;
  o.grip_poses_rad = {0.0, core::pi<double>};
  o.grip_acceptance_rad = core::deg_to_rad(30.0);
  o.label = LabelDesign::banded;
  return o;
}

ObjectParameters flask() {
  ObjectParameters o;
  o.name = "flask";
  o.object_class = 3;
  o.semi_axis_x_m = 0.028;
  o.semi_axis_y_m = 0.050;
  o.height_m = 0.18;
  o.grip_poses_rad = {core::deg_to_rad(90.0), core::deg_to_rad(270.0)};
  o.grip_acceptance_rad = core::deg_to_rad(15.0);
  o.label = LabelDesign::plain;
  o.symmetry = 2;
  return o;
}

std::vector<ObjectParameters> object_catalogue() { return {bottle(), can(), flask()}; }

std::vector<std::string> object_names() {
  std::vector<std::string> names;
  for (const auto& o : object_catalogue()) names.push_back(o.name);
  return names;
}

ObjectParameters object_named(const std::string& name) {
  for (const auto& o : object_catalogue()) {
    if (o.name == name) return o;
  }
  std::string known;
  for (const auto& n : object_names()) known += (known.empty() ? "" : ", ") + n;
  throw core::InvalidArgument("unknown object '" + name + "' (known: " + known + ")");
}

}  // namespace activesense::sim
