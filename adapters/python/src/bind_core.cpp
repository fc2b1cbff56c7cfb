// activesense.core: the library's exceptions as Python exceptions with the same message, and the
// angle helpers.
#include <exception>

#include <string>

#include <Eigen/Core>
#include <pybind11/eigen.h>

#include "activesense/core/angles.hpp"
#include "activesense/core/error.hpp"
#include "activesense/core/gaussian.hpp"
#include "bindings.hpp"

namespace activesense::python {

namespace {

// The Python exception types, created once when the module is imported and kept for the
// process (a type object; the translator below needs it after the module's initialisation).
PyObject* invalid_argument_type = nullptr;
PyObject* parse_error_type = nullptr;

}  // namespace

void bind_core(py::module_& m) {
  invalid_argument_type = PyErr_NewExceptionWithDoc(
      "activesense.core.InvalidArgument",
      "core::InvalidArgument: a parameter or argument outside its documented domain; the message names the "
      "parameter and its value. A ValueError.",
      PyExc_ValueError, nullptr);
  parse_error_type = PyErr_NewExceptionWithDoc(
      "activesense.core.ParseError",
      "core::ParseError: a file that could not be read or is malformed. Attributes: file, line (1-based; 0 when "
      "the file could not be opened), reason. A RuntimeError.",
      PyExc_RuntimeError, nullptr);
  if (invalid_argument_type == nullptr || parse_error_type == nullptr) throw py::error_already_set();
  m.attr("InvalidArgument") = py::handle(invalid_argument_type);
  m.attr("ParseError") = py::handle(parse_error_type);

  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const core::InvalidArgument& e) {
      PyErr_SetString(invalid_argument_type, e.what());
    } catch (const core::ParseError& e) {
      py::object error = py::handle(parse_error_type)(e.what());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("reason") = e.reason();
      PyErr_SetObject(parse_error_type, error.ptr());
    }
  });

  m.def("wrap_two_pi", &core::wrap_two_pi<double>, py::arg("radians"),
        "An angle wrapped to [0, 2 pi), radians (NaN for a non-finite input).");
  m.def("wrap_pi", &core::wrap_pi<double>, py::arg("radians"),
        "An angle wrapped to (-pi, pi], radians (NaN for a non-finite input).");
  m.def("circular_difference", &core::circular_difference<double>, py::arg("a"), py::arg("b"),
        "a - b wrapped to (-pi, pi], radians.");
  m.def("circular_distance", &core::circular_distance<double>, py::arg("a"), py::arg("b"),
        "|a - b| on the circle, in [0, pi], radians.");

  py::enum_<core::MatrixStatus>(m, "MatrixStatus", "Why a matrix is not a covariance.")
      .value("ok", core::MatrixStatus::ok)
      .value("empty", core::MatrixStatus::empty)
      .value("not_square", core::MatrixStatus::not_square)
      .value("not_finite", core::MatrixStatus::not_finite)
      .value("not_symmetric", core::MatrixStatus::not_symmetric)
      .value("not_positive_definite", core::MatrixStatus::not_positive_definite);
  m.def(
      "to_string", [](core::MatrixStatus status) { return std::string(core::to_string(status)); },
      py::arg("status"));
  py::class_<core::ScalarResult<double>>(m, "ScalarResult", "A scalar that exists only when status is ok (else NaN).")
      .def_readonly("value", &core::ScalarResult<double>::value)
      .def_readonly("status", &core::ScalarResult<double>::status)
      .def("ok", &core::ScalarResult<double>::ok);
  m.def(
      "log_det_spd", [](const Eigen::MatrixXd& a) { return core::log_det_spd(a); }, py::arg("matrix"),
      "log|A| of a symmetric positive definite matrix by Cholesky, or the reason it is not one.");
  m.def(
      "gaussian_entropy", [](const Eigen::MatrixXd& covariance) { return core::gaussian_entropy(covariance); },
      py::arg("covariance"), "Eq. (2): the differential entropy of N(mu, P), nats.");
}

}  // namespace activesense::python
