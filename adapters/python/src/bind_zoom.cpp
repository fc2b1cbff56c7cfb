// activesense.zoom: the double instantiations of visibility, the criterion and the planner.
#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>
#include <pybind11/eigen.h>

#include "activesense/zoom/criterion.hpp"
#include "activesense/zoom/planner.hpp"
#include "activesense/zoom/visibility.hpp"
#include "bindings.hpp"

namespace activesense::python {

void bind_zoom(py::module_& m) {
  using namespace zoom;
  using Window = SensorWindow<double>;
  using Prediction = ObservationPrediction<double>;
  using Parameters = ZoomPlannerParameters<double>;
  using Input = ZoomPlanningInput<double>;
  using Evaluation = ZoomEvaluation<double>;
  using Decision = ZoomDecision<double>;

  py::class_<Window>(m, "SensorWindow", "Where a point must project to be tracked: the sensor shrunk by a margin, "
                                        "pixels.")
      .def(py::init([](double u_min, double u_max, double v_min, double v_max) {
             return Window{u_min, u_max, v_min, v_max};
           }),
           py::arg("u_min"), py::arg("u_max"), py::arg("v_min"), py::arg("v_max"))
      .def_static("of", &Window::of, py::arg("intrinsics"), py::arg("margin_px"))
      .def_readwrite("u_min", &Window::u_min)
      .def_readwrite("u_max", &Window::u_max)
      .def_readwrite("v_min", &Window::v_min)
      .def_readwrite("v_max", &Window::v_max)
      .def("contains", &Window::contains, py::arg("u"), py::arg("v"));
  py::class_<Prediction>(m, "ObservationPrediction", "N(mean, covariance) over (uL, vL, uR, vR), pixels.")
      .def(py::init([](const Eigen::Vector4d& mean, const Eigen::Matrix4d& covariance) {
             return Prediction{mean, covariance};
           }),
           py::arg("mean"), py::arg("covariance"))
      .def_readwrite("mean", &Prediction::mean)
      .def_readwrite("covariance", &Prediction::covariance);
  py::enum_<VisibilityMethod>(m, "VisibilityMethod", "How a visibility was computed.")
      .value("paired", VisibilityMethod::paired)
      .value("monte_carlo", VisibilityMethod::monte_carlo)
      .value("invalid", VisibilityMethod::invalid);
  py::class_<Visibility<double>>(m, "Visibility",
                                 "The four visibility cases of eq. (5) (both = w1), summing to 1; all NaN with "
                                 "method invalid for invalid input.")
      .def_readonly("both", &Visibility<double>::both)
      .def_readonly("left_only", &Visibility<double>::left_only)
      .def_readonly("right_only", &Visibility<double>::right_only)
      .def_readonly("none", &Visibility<double>::none)
      .def_readonly("cross_coupling", &Visibility<double>::cross_coupling, "max |corr(u_i, v_j)|")
      .def_readonly("method", &Visibility<double>::method)
      .def("ok", &Visibility<double>::ok)
      .def("left", &Visibility<double>::left)
      .def("right", &Visibility<double>::right);
  m.def("paired_visibility", &paired_visibility<double>, py::arg("prediction"), py::arg("left"), py::arg("right"),
        "The paired-bivariate visibility of a predicted observation in two windows.");

  py::class_<VisibilityEstimator<double>>(m, "VisibilityEstimator",
                                          "Visibility by Monte Carlo with common random numbers: `samples` "
                                          "standard-normal 7-vectors drawn once, from std::mt19937_64(seed) as the "
                                          "planner does, and reused for every candidate; paired when the "
                                          "cross-coupling is at most coupling_limit.")
      .def(py::init([](int samples, std::uint64_t seed, double coupling_limit) {
             std::mt19937_64 rng(seed);
             return VisibilityEstimator<double>(samples, rng, coupling_limit);
           }),
           py::arg("samples"), py::arg("seed"), py::arg("coupling_limit") = 0.05,
           "Raises InvalidArgument for samples < 1 or a coupling limit outside [0, 1].")
      .def("samples", &VisibilityEstimator<double>::samples)
      .def("coupling_limit", &VisibilityEstimator<double>::coupling_limit)
      .def("estimate", &VisibilityEstimator<double>::estimate, py::arg("prediction"), py::arg("left"),
           py::arg("right"), "Paired when the cross-coupling is at most the limit, Monte Carlo otherwise.")
      .def("monte_carlo", &VisibilityEstimator<double>::monte_carlo, py::arg("prediction"), py::arg("left"),
           py::arg("right"), "Monte Carlo on the linearised observation.")
      .def("monte_carlo_nonlinear", &VisibilityEstimator<double>::monte_carlo_nonlinear, py::arg("position"),
           py::arg("position_covariance"), py::arg("cameras"), py::arg("sigma_left_px"), py::arg("sigma_right_px"),
           py::arg("left"), py::arg("right"),
           "Monte Carlo on the nonlinear projection of head-frame positions (m) plus pixel noise (px).");

  py::class_<CaseGains<double>>(m, "CaseGains", "Information gains (nats) of the cases that bring an observation.")
      .def(py::init([](double both, double left, double right) { return CaseGains<double>{both, left, right}; }),
           py::arg("both") = 0.0, py::arg("left") = 0.0, py::arg("right") = 0.0)
      .def_readonly("both", &CaseGains<double>::both)
      .def_readonly("left", &CaseGains<double>::left)
      .def_readonly("right", &CaseGains<double>::right);
  py::enum_<VisibilityCases>(m, "VisibilityCases", "Which cases count as an observation.")
      .value("paper", VisibilityCases::paper, "eq. (5): both cameras or nothing")
      .value("four", VisibilityCases::four, "both, left only, right only, none");
  m.def("expected_information_gain", &expected_information_gain<double>, py::arg("visibility"), py::arg("gains"),
        py::arg("cases"), "Eq. (5): E[g](a) = log|P-| - E[log|P+|] of an action, nats.");
  m.def("zoom_score", &zoom_score<double>, py::arg("expected_gain"), py::arg("classifier_weight"),
        "The score the planner maximises: E[g](a) / w_c(a) (eq. (16)).");
  py::class_<ClassifierWeight<double>>(m, "ClassifierWeight",
                                       "Eq. (16): the classifier weight w_c; ClassifierWeight(field=value, ...).")
      .def(keyword_init<ClassifierWeight<double>>())
      .def_readwrite("pending", &ClassifierWeight<double>::pending, "a classification is pending")
      .def_readwrite("preferred_left_position", &ClassifierWeight<double>::preferred_left_position,
                     "the classifier's left motor position, lens units")
      .def_readwrite("tolerance", &ClassifierWeight<double>::tolerance, "lens units")
      .def_readwrite("penalty", &ClassifierWeight<double>::penalty, "w_c outside the tolerance (the paper's 1000)")
      .def("validate", &ClassifierWeight<double>::validate)
      .def("__call__", &ClassifierWeight<double>::operator(), py::arg("left_position"));

  py::class_<Parameters>(m, "ZoomPlannerParameters",
                         "Planner settings (grid + pattern search, options beyond the paper); "
                         "ZoomPlannerParameters(field=value, ...) sets fields by name.")
      .def(keyword_init<Parameters>())
      .def_readwrite("grid_size", &Parameters::grid_size, "candidates per lens")
      .def_readwrite("refine_iterations", &Parameters::refine_iterations, "pattern-search steps (0: grid only)")
      .def_readwrite("shared_zoom", &Parameters::shared_zoom, "one motor position for both lenses")
      .def_readwrite("max_position_step", &Parameters::max_position_step, "reachable per decision, motor units")
      .def_readwrite("cases", &Parameters::cases, "VisibilityCases")
      .def_readwrite("covariance_inflation", &Parameters::covariance_inflation,
                     "k >= 1: visibility of N(h, k^2 H P H^T + R)")
      .def_readwrite("min_visibility", &Parameters::min_visibility, "w1 floor for a candidate")
      .def_readwrite("template_half_size_px", &Parameters::template_half_size_px,
                     "tracker template half size at the current zoom, pixels")
      .def_readwrite("coupling_limit", &Parameters::coupling_limit, "above it, visibility by Monte Carlo")
      .def_readwrite("monte_carlo_samples", &Parameters::monte_carlo_samples)
      .def_readwrite("seed", &Parameters::seed, "of the Monte Carlo samples")
      .def("validate", &Parameters::validate);

  py::class_<Input>(m, "ZoomPlanningInput",
                    "Per decision: the predicted position (head frame, m) and its 3x3 covariance (m^2), the joint "
                    "angles, the lenses' motor positions now, how far each lens gets before the next frame (motor "
                    "units), the largest focal lengths allowed (px), the classifier's request.")
      .def(py::init([](const Eigen::Vector3d& position, const Eigen::Matrix3d& position_covariance,
                       const geometry::HeadJointState<double>& joints, double left_position, double right_position,
                       const ClassifierWeight<double>& classifier) {
             Input in;
             in.position = position;
             in.position_covariance = position_covariance;
             in.joints = joints;
             in.left_position = left_position;
             in.right_position = right_position;
             in.classifier = classifier;
             return in;
           }),
           py::arg("position"), py::arg("position_covariance"), py::arg("joints") = geometry::HeadJointState<double>{},
           py::arg("left_position") = 0.0, py::arg("right_position") = 0.0,
           py::arg("classifier") = ClassifierWeight<double>{})
      .def_readwrite("left_reach", &Input::left_reach, "motor units the left lens gets before the next frame")
      .def_readwrite("right_reach", &Input::right_reach, "motor units the right lens gets before the next frame")
      .def_readwrite("max_left_focal_px", &Input::max_left_focal_px, "no left candidate beyond, px")
      .def_readwrite("max_right_focal_px", &Input::max_right_focal_px, "no right candidate beyond, px")
      .def_readwrite("position", &Input::position)
      .def_readwrite("position_covariance", &Input::position_covariance)
      .def_readwrite("joints", &Input::joints)
      .def_readwrite("left_position", &Input::left_position)
      .def_readwrite("right_position", &Input::right_position)
      .def_readwrite("classifier", &Input::classifier);

  py::enum_<ZoomStatus>(m, "ZoomStatus", "The outcome of a decision.")
      .value("ok", ZoomStatus::ok)
      .value("below_visibility_floor", ZoomStatus::below_visibility_floor)
      .value("invalid_input", ZoomStatus::invalid_input)
      .value("behind_cameras", ZoomStatus::behind_cameras);
  py::class_<Evaluation>(m, "ZoomEvaluation", "One evaluated action (left and right motor positions).")
      .def_readonly("left_position", &Evaluation::left_position)
      .def_readonly("right_position", &Evaluation::right_position)
      .def_readonly("expected_gain", &Evaluation::expected_gain, "E[g] = log|P-| - E[log|P+|], nats")
      .def_readonly("score", &Evaluation::score, "E[g] / w_c")
      .def_readonly("gains", &Evaluation::gains)
      .def_readonly("visibility", &Evaluation::visibility);
  auto bound = py::enum_<ZoomBound>(m, "ZoomBound", "Which constraint decided a decision.");
  for (ZoomBound b : {ZoomBound::none, ZoomBound::classifier, ZoomBound::visibility, ZoomBound::texture, ZoomBound::reach}) {
    bound.value(to_string(b), b);
  }
  py::class_<Decision, Evaluation>(m, "ZoomDecision", "The chosen action, the decision's status and what decided it.")
      .def_readonly("status", &Decision::status)
      .def_readonly("bound", &Decision::bound)
      .def("ok", &Decision::ok);

  py::class_<ZoomPlanner<double>>(m, "ZoomPlanner",
                                  "The zoom planner (eq. (4)-(5), (16)): the pair of motor positions maximising the "
                                  "expected information gain weighted by visibility and the classifier weight.")
      .def(py::init<geometry::StereoHead<double>, geometry::ZoomLensModel<double>, geometry::ZoomLensModel<double>,
                    Parameters>(),
           py::arg("head"), py::arg("left_lens"), py::arg("right_lens"), py::arg("parameters") = Parameters{},
           "Raises InvalidArgument for parameters out of range.")
      .def("parameters", &ZoomPlanner<double>::parameters)
      .def("lens", &ZoomPlanner<double>::lens, py::arg("side"))
      .def("plan", &ZoomPlanner<double>::plan, py::arg("input"), py::call_guard<py::gil_scoped_release>(),
           "The best action for the next frame (the GIL is released while it plans).")
      .def("evaluate",
           py::overload_cast<const Input&, double, double>(&ZoomPlanner<double>::evaluate, py::const_),
           py::arg("input"), py::arg("left_position"), py::arg("right_position"), "Evaluates one action.");
}

}  // namespace activesense::python
