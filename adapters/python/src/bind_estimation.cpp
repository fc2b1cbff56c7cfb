// activesense.estimation: the double instantiations of the 9-state target filter and its models.
#include <string>

#include <Eigen/Core>
#include <pybind11/eigen.h>

#include "activesense/estimation/consistency.hpp"
#include "activesense/estimation/constant_acceleration.hpp"
#include "activesense/estimation/ekf.hpp"
#include "activesense/estimation/stereo_measurement.hpp"
#include "bindings.hpp"

namespace activesense::python {

namespace {

template <int M>
void bind_image_measurement(py::module_& m, const char* name, const char* doc) {
  using Measurement = estimation::ImageMeasurement<double, M>;
  py::class_<Measurement>(m, name, doc)
      .def_readonly("predicted", &Measurement::predicted, "h(x), pixels")
      .def_readonly("jacobian", &Measurement::jacobian, "H = dh/dx, pixels per metre (zero beyond the position)")
      .def_readonly("status", &Measurement::status)
      .def("ok", &Measurement::ok);
}

}  // namespace

void bind_estimation(py::module_& m) {
  using namespace estimation;
  using Filter = TargetFilter<double>;
  using Vector9 = Eigen::Matrix<double, 9, 1>;
  using Matrix9 = Eigen::Matrix<double, 9, 9>;

  py::enum_<UpdateStatus>(m, "UpdateStatus", "The outcome of an update.")
      .value("accepted", UpdateStatus::accepted)
      .value("gated_out", UpdateStatus::gated_out)
      .value("invalid_input", UpdateStatus::invalid_input)
      .value("numerical_failure", UpdateStatus::numerical_failure);
  m.def(
      "to_string", [](UpdateStatus status) { return std::string(to_string(status)); }, py::arg("status"));
  py::enum_<PredictStatus>(m, "PredictStatus", "The outcome of a predict step.")
      .value("ok", PredictStatus::ok)
      .value("invalid_input", PredictStatus::invalid_input);
  py::class_<UpdateResult<double>>(m, "UpdateResult",
                                   "What an update did: its status and the normalised innovation squared NIS.")
      .def_readonly("status", &UpdateResult<double>::status)
      .def_readonly("nis", &UpdateResult<double>::nis, "y^T S^-1 y (NaN when S could not be factorised)")
      .def("accepted", &UpdateResult<double>::accepted);

  py::class_<Filter>(m, "TargetFilter",
                     "The paper's 9-state EKF (ExtendedKalmanFilter<double, 9>): position, velocity, acceleration "
                     "of the target in the head frame (m, m/s, m/s^2); Joseph-form update, S solved by Cholesky.")
      .def(py::init<const Vector9&, const Matrix9&>(), py::arg("x0"), py::arg("p0"),
           "Starts from N(x0, P0); raises InvalidArgument for a non-finite state or a P0 that is not symmetric "
           "positive definite.")
      .def("reset", &Filter::reset, py::arg("x0"), py::arg("p0"))
      .def("state", &Filter::state, "x (9), SI units")
      .def("covariance", &Filter::covariance, "P (9x9)")
      .def("predict", py::overload_cast<const Matrix9&, const Matrix9&>(&Filter::predict), py::arg("f"),
           py::arg("q"), "Linear process model: x <- F x, P <- F P F^T + Q.")
      .def("predict_to", &Filter::predict_to, py::arg("predicted_state"), py::arg("predicted_covariance"))
      .def("transform", &Filter::transform, py::arg("t"), py::arg("offset"),
           "x <- T x + b, P <- T P T^T; False (state kept) for non-finite input.");

  py::class_<ConstantAccelerationModel<double>>(m, "ConstantAccelerationModel",
                                                "The white-jerk constant-acceleration process model, exact "
                                                "discretisation per axis.")
      .def(py::init([](double jerk_psd) {
             ConstantAccelerationModel<double> model{jerk_psd};
             model.validate();
             return model;
           }),
           py::arg("jerk_psd") = 0.1, "jerk power spectral density, m^2/s^5; raises InvalidArgument when negative")
      .def_readwrite("jerk_psd", &ConstantAccelerationModel<double>::jerk_psd, "m^2/s^5")
      .def("validate", &ConstantAccelerationModel<double>::validate)
      .def_static("transition", &ConstantAccelerationModel<double>::transition, py::arg("dt"), "F_9 for dt seconds")
      .def("process_noise", &ConstantAccelerationModel<double>::process_noise, py::arg("dt"), "Q_9 for dt seconds")
      .def("predict", &ConstantAccelerationModel<double>::predict, py::arg("filter"), py::arg("dt"),
           "Predicts the filter by dt seconds; dt <= 0 or non-finite gives invalid_input, the filter untouched.");
  m.def("apply_ego_motion", &apply_ego_motion<double>, py::arg("filter"), py::arg("rotation"),
        py::arg("translation"),
        "Re-expresses the belief in a head frame that moved: p' = R p + t (metres), v' = R v, a' = R a.");

  bind_image_measurement<4>(m, "StereoMeasurement", "ImageMeasurement<double, 4>: (uL, vL, uR, vR) and its 4x9 H.");
  bind_image_measurement<2>(m, "MonoMeasurement", "ImageMeasurement<double, 2>: (u, v) and its 2x9 H.");
  m.def("stereo_measurement", &stereo_measurement<double>, py::arg("cameras"), py::arg("state"));
  m.def("mono_measurement", &mono_measurement<double>, py::arg("camera"), py::arg("state"));
  m.def("stereo_noise", &stereo_noise<double>, py::arg("sigma_left_px"), py::arg("sigma_right_px"),
        "R of a stereo measurement, pixels^2.");
  m.def("update_stereo", &update_stereo<double>, py::arg("filter"), py::arg("cameras"), py::arg("z"), py::arg("r"),
        py::arg("gate_chi2") = 0.0,
        "Updates with both cameras' pixels z = (uL, vL, uR, vR) and noise R (pixels^2); gate_chi2 > 0 gates "
        "the NIS.");
  m.def("update_mono", &update_mono<double>, py::arg("filter"), py::arg("camera"), py::arg("z"), py::arg("r"),
        py::arg("gate_chi2") = 0.0, "Updates with one camera's pixel z = (u, v).");

  m.def(
      "normalised_error_squared",
      [](const Eigen::VectorXd& error, const Eigen::MatrixXd& covariance) {
        return normalised_error_squared(error, covariance);
      },
      py::arg("error"), py::arg("covariance"), "NEES/NIS e^T P^-1 e by Cholesky, as a core.ScalarResult.");
  m.def("chi_square_quantile", &chi_square_quantile, py::arg("probability"), py::arg("dof"),
        "The chi-square quantile; raises InvalidArgument for dof < 1 or a probability outside (0, 1).");
  py::class_<ConsistencyBand>(m, "ConsistencyBand", "An acceptance band [lower, upper] for an averaged NEES or NIS.")
      .def_readonly("lower", &ConsistencyBand::lower)
      .def_readonly("upper", &ConsistencyBand::upper)
      .def("contains", &ConsistencyBand::contains, py::arg("average"));
  m.def("average_consistency_band", &average_consistency_band, py::arg("dim"), py::arg("runs"),
        py::arg("confidence") = 0.95);
}

}  // namespace activesense::python
