#pragma once
/// \file
/// What the binding sources of the Python package share: one bind function per submodule (each
/// in its own source file, so that they compile in parallel) and the numpy image view.

#include <string>

#include <pybind11/pybind11.h>

namespace activesense::python {

namespace py = pybind11;

/// A keyword constructor for a plain parameter struct T whose fields are bound by name:
/// T(field=value, ...) starts from T's defaults and sets each field given; a name that is not a
/// field raises TypeError. It does not validate: the C++ constructors that take T do.
template <typename T>
auto keyword_init() {
  return py::init([](const py::kwargs& fields) {
    T value{};
    py::object view = py::cast(&value, py::return_value_policy::reference);
    const py::object type = py::type::of(view), property = py::module_::import("builtins").attr("property");
    for (const auto& field : fields) {
      const auto name = field.first.cast<std::string>();
      // Fields are the properties (def_readwrite); methods such as validate are not.
      if (!py::hasattr(type, name.c_str()) || !py::isinstance(type.attr(name.c_str()), property)) {
        throw py::type_error(std::string(py::str(type.attr("__name__"))) + " has no field '" + name + "'");
      }
      view.attr(name.c_str()) = field.second;
    }
    return value;
  });
}

/// activesense.core: the library's exception types and angle helpers. Bound first: the others
/// rely on its exception translation.
void bind_core(py::module_& m);
/// activesense.geometry: intrinsics, the zoom lens model and its file, the stereo head,
/// projection with its Jacobian, triangulation.
void bind_geometry(py::module_& m);
/// activesense.vision: the hierarchical region tracker on numpy images.
void bind_vision(py::module_& m);
/// activesense.estimation: the 9-state EKF, the constant-acceleration model, the stereo and
/// one-camera updates, NEES/NIS and chi-square quantiles.
void bind_estimation(py::module_& m);
/// activesense.zoom: visibility, the criterion and the planner.
void bind_zoom(py::module_& m);
/// activesense.grip: samples, the Monte Carlo learner, the policy, the sample file.
void bind_grip(py::module_& m);
/// activesense.classify: the wavelet pose classifier on numpy images.
void bind_classify(py::module_& m);
/// activesense.hw, .sim and .task (with the sim component only): the simulated robot's frames as
/// numpy arrays, its device commands and ground truth, and the gripping task run on it.
void bind_sim(py::module_& hw, py::module_& sim, py::module_& task);

}  // namespace activesense::python
