// The extension module activesense._activesense: one submodule per C++ namespace, each bound in
// its own source file (bindings.hpp). The package's __init__.py makes them importable as
// activesense.<namespace>.
#include <string>

#include "activesense/version.hpp"
#include "bindings.hpp"

namespace {

namespace py = pybind11;

// A submodule whose classes report the public name activesense.<name> as their module.
py::module_ submodule(py::module_& parent, const char* name, const char* doc) {
  py::module_ m = parent.def_submodule(name, doc);
  m.attr("__name__") = std::string("activesense.") + name;
  return m;
}

}  // namespace

PYBIND11_MODULE(_activesense, m) {
  namespace ap = activesense::python;
  m.doc() = "ActiveSense: active vision for mobile robots (the compiled part of the package activesense)";
  m.attr("__version__") = activesense::version_string();
  auto core = submodule(m, "core", "The library's exception types and angle helpers (activesense::core).");
  ap::bind_core(core);
  auto geometry = submodule(m, "geometry",
                            "Intrinsics, zoom lens model, stereo head kinematics, projection, triangulation "
                            "(activesense::geometry, section 2.1 of the paper). SI units: metres, radians, pixels.");
  ap::bind_geometry(geometry);
  auto vision = submodule(m, "vision", "The hierarchical region tracker (activesense::vision, section 2.1).");
  ap::bind_vision(vision);
  auto estimation = submodule(m, "estimation",
                              "The 9-state EKF of the paper (activesense::estimation, section 2.1): "
                              "constant-acceleration model, stereo and one-camera updates, NEES/NIS.");
  ap::bind_estimation(estimation);
  auto zoom = submodule(m, "zoom", "Visibility, the information-gain criterion and the zoom planner "
                                   "(activesense::zoom, eq. (3)-(5), (16)).");
  ap::bind_zoom(zoom);
  auto grip = submodule(m, "grip", "Grip learning (activesense::grip, eq. (6)-(15)): samples, the Monte Carlo "
                                   "learner, the policy, the sample file.");
  ap::bind_grip(grip);
  auto classify = submodule(m, "classify", "The pose classifier (activesense::classify, section 2.2).");
  ap::bind_classify(classify);
#ifdef ACTIVESENSE_PYTHON_SIM
  auto hw = submodule(m, "hw", "Device types (activesense::hw) as far as a simulated run uses them.");
  auto sim = submodule(m, "sim", "The simulated robot (the sim component): stereo frames as numpy arrays, device "
                                 "commands, ground truth.");
  auto task = submodule(m, "task", "The gripping task (activesense::task, section 2.3) run on the simulated robot "
                                   "with a per-frame callback.");
  ap::bind_sim(hw, sim, task);
#endif
}
