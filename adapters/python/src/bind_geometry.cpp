// activesense.geometry: the double instantiations of the geometry module's types.
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "activesense/core/check.hpp"
#include "activesense/geometry/intrinsics.hpp"
#include "activesense/geometry/lens_distortion.hpp"
#include "activesense/geometry/projection.hpp"
#include "activesense/geometry/stereo_cameras.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/triangulation.hpp"
#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/geometry/zoom_lens_file.hpp"
#include "bindings.hpp"

namespace activesense::python {

namespace {

using Isometry = Eigen::Isometry3d;

// A 4x4 homogeneous matrix as an isometry: the last row must be (0, 0, 0, 1) and the rotation
// proper and orthonormal (to 1e-6); core::InvalidArgument otherwise.
Isometry isometry_from(const Eigen::Matrix4d& m, const char* name) {
  core::require_all_finite(name, m);
  const double last_row = (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  core::require(last_row == 0.0, name, last_row, "must have the last row (0, 0, 0, 1) (max deviation)");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double orthonormality = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  core::require(orthonormality < 1e-6 && r.determinant() > 0.0, name, orthonormality,
                "must hold a proper rotation (max |R R^T - I|)");
  Isometry t = Isometry::Identity();
  t.matrix() = m;
  return t;
}

}  // namespace

void bind_geometry(py::module_& m) {
  using namespace geometry;
  py::enum_<Side>(m, "Side", "Which camera of the stereo pair.")
      .value("left", Side::left)
      .value("right", Side::right);

  py::class_<PinholeIntrinsicsd>(m, "PinholeIntrinsics",
                                 "Pinhole intrinsics of one camera at one zoom setting: u = fx x/z + cx, "
                                 "v = fy y/z + cy in the optical frame (z forward, x right, y down); pixel (0, 0) "
                                 "is the centre of the top-left pixel.")
      .def(py::init([](double fx, double fy, double cx, double cy, int width, int height) {
             PinholeIntrinsicsd k{fx, fy, cx, cy, width, height};
             k.validate();
             return k;
           }),
           py::arg("fx") = 500.0, py::arg("fy") = 500.0, py::arg("cx") = 319.5, py::arg("cy") = 239.5,
           py::arg("width") = 640, py::arg("height") = 480,
           "Focal lengths and principal point in pixels, image size in pixels; raises InvalidArgument for a "
           "non-positive focal length, a non-finite principal point or an image below 1x1.")
      .def_readwrite("fx", &PinholeIntrinsicsd::fx, "focal length, horizontal, pixels")
      .def_readwrite("fy", &PinholeIntrinsicsd::fy, "focal length, vertical, pixels")
      .def_readwrite("cx", &PinholeIntrinsicsd::cx, "principal point, horizontal, pixels")
      .def_readwrite("cy", &PinholeIntrinsicsd::cy, "principal point, vertical, pixels")
      .def_readwrite("width", &PinholeIntrinsicsd::width, "image width, pixels")
      .def_readwrite("height", &PinholeIntrinsicsd::height, "image height, pixels")
      .def("validate", &PinholeIntrinsicsd::validate, "Raises InvalidArgument for invalid values.")
      .def("camera_matrix", &PinholeIntrinsicsd::camera_matrix, "The 3x3 camera matrix K.")
      .def("contains", &PinholeIntrinsicsd::contains, py::arg("u"), py::arg("v"), py::arg("margin_px") = 0.0,
           "True when pixel (u, v) lies at least margin_px inside the sensor's edges.")
      .def("__repr__", [](const PinholeIntrinsicsd& k) {
        return "PinholeIntrinsics(fx=" + std::to_string(k.fx) + ", fy=" + std::to_string(k.fy) +
               ", cx=" + std::to_string(k.cx) + ", cy=" + std::to_string(k.cy) +
               ", width=" + std::to_string(k.width) + ", height=" + std::to_string(k.height) + ")";
      });

  py::class_<PlumbBobDistortion<double>>(m, "PlumbBobDistortion",
                                         "Lens distortion, plumb_bob (camera_info's D = k1 k2 p1 p2 k3, as OpenCV's "
                                         "calibrateCamera); all zeros is a pinhole.")
      .def(py::init([](double k1, double k2, double p1, double p2, double k3) {
             const PlumbBobDistortion<double> d{k1, k2, p1, p2, k3};
             d.validate();
             return d;
           }),
           py::arg("k1") = 0.0, py::arg("k2") = 0.0, py::arg("p1") = 0.0, py::arg("p2") = 0.0, py::arg("k3") = 0.0)
      .def_readwrite("k1", &PlumbBobDistortion<double>::k1)
      .def_readwrite("k2", &PlumbBobDistortion<double>::k2)
      .def_readwrite("p1", &PlumbBobDistortion<double>::p1)
      .def_readwrite("p2", &PlumbBobDistortion<double>::p2)
      .def_readwrite("k3", &PlumbBobDistortion<double>::k3)
      .def("coefficients", &PlumbBobDistortion<double>::coefficients, "D in camera_info's order k1 k2 p1 p2 k3.")
      .def("is_zero", &PlumbBobDistortion<double>::is_zero)
      .def("distort_pixel", &PlumbBobDistortion<double>::distort_pixel, py::arg("intrinsics"), py::arg("pixel"),
           "The raw-image pixel of a pinhole-image pixel (as cv.projectPoints).")
      .def("undistort_pixel", &PlumbBobDistortion<double>::undistort_pixel, py::arg("intrinsics"), py::arg("pixel"),
           "The pinhole-image pixel of a raw-image pixel (as cv.undistortPoints with P = K); None where the model "
           "folds over or the pixel is not finite.");

  py::class_<ZoomCalibrationPoint<double>>(m, "ZoomCalibrationPoint",
                                           "One row of a lens calibration: the intrinsics measured at one motor "
                                           "position.")
      .def(py::init([](double motor_position, double fx, double fy, double cx, double cy, double sigma_px,
                       const PlumbBobDistortion<double>& distortion) {
             return ZoomCalibrationPoint<double>{motor_position, fx, fy, cx, cy, sigma_px, distortion};
           }),
           py::arg("motor_position"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"),
           py::arg("sigma_px") = 0.5, py::arg("distortion") = PlumbBobDistortion<double>{})
      .def_readwrite("motor_position", &ZoomCalibrationPoint<double>::motor_position, "the lens' own zoom units")
      .def_readwrite("fx", &ZoomCalibrationPoint<double>::fx, "pixels")
      .def_readwrite("fy", &ZoomCalibrationPoint<double>::fy, "pixels")
      .def_readwrite("cx", &ZoomCalibrationPoint<double>::cx, "pixels")
      .def_readwrite("cy", &ZoomCalibrationPoint<double>::cy, "pixels")
      .def_readwrite("sigma_px", &ZoomCalibrationPoint<double>::sigma_px,
                     "standard deviation of a tracked image position, pixels")
      .def_readwrite("distortion", &ZoomCalibrationPoint<double>::distortion, "the lens' distortion at this setting");

  py::class_<ZoomLensModeld>(m, "ZoomLensModel",
                             "Motor position <-> intrinsics and pixel noise of one zoom lens, a monotone cubic "
                             "(PCHIP) through a calibration table; positions outside it are clamped.")
      .def(py::init<const std::vector<ZoomCalibrationPoint<double>>&, int, int>(), py::arg("table"),
           py::arg("width"), py::arg("height"),
           "From calibration rows (motor positions and focal lengths strictly increasing) and the image size "
           "in pixels; raises InvalidArgument otherwise.")
      .def_static("parametric", &ZoomLensModeld::parametric, py::arg("wide"), py::arg("zoom_ratio"),
                  py::arg("max_position") = 1000.0, py::arg("rows") = 11, py::arg("sigma_px") = 0.5,
                  "A parametric lens: `rows` rows over motor positions [0, max_position], the focal length "
                  "growing geometrically from wide.fx to zoom_ratio * wide.fx.")
      .def("min_position", &ZoomLensModeld::min_position)
      .def("max_position", &ZoomLensModeld::max_position)
      .def("min_focal_px", &ZoomLensModeld::min_focal_px)
      .def("max_focal_px", &ZoomLensModeld::max_focal_px)
      .def("width", &ZoomLensModeld::width)
      .def("height", &ZoomLensModeld::height)
      .def("clamp_position", &ZoomLensModeld::clamp_position, py::arg("position"))
      .def("intrinsics", &ZoomLensModeld::intrinsics, py::arg("position"),
           "The intrinsics in force at a motor position (clamped to the calibrated range).")
      .def("distortion", &ZoomLensModeld::distortion, py::arg("position"),
           "The lens' distortion at a motor position (clamped); zeros when the table has none.")
      .def("has_distortion", &ZoomLensModeld::has_distortion)
      .def("sigma_px", &ZoomLensModeld::sigma_px, py::arg("position"),
           "The standard deviation of a tracked image position at a motor position, pixels.")
      .def("focal_to_position", &ZoomLensModeld::focal_to_position, py::arg("fx_px"),
           "The motor position whose horizontal focal length is fx_px (clamped).")
      .def("table", &ZoomLensModeld::table, "The calibration rows.");
  m.def("save_lens_calibration", &save_lens_calibration, py::arg("file"), py::arg("lens"),
        "Saves a lens calibration (format activesense-lens 1, YAML or JSON by the file's extension); raises "
        "ParseError when the file cannot be written.");
  m.def("load_lens_calibration", &load_lens_calibration, py::arg("file"),
        "Loads a file written by save_lens_calibration(); raises ParseError (file, line, reason) for a missing "
        "or malformed file.");

  py::class_<HeadJointState<double>>(m, "HeadJointState", "The head's joint angles at one instant, radians.")
      .def(py::init([](double tilt_rad, double vergence_left_rad, double vergence_right_rad) {
             return HeadJointState<double>{tilt_rad, vergence_left_rad, vergence_right_rad};
           }),
           py::arg("tilt_rad") = 0.0, py::arg("vergence_left_rad") = 0.0, py::arg("vergence_right_rad") = 0.0)
      .def_readwrite("tilt_rad", &HeadJointState<double>::tilt_rad, "shared tilt, radians, positive looks down")
      .def_readwrite("vergence_left_rad", &HeadJointState<double>::vergence_left_rad,
                     "radians, counter-clockwise seen from above")
      .def_readwrite("vergence_right_rad", &HeadJointState<double>::vergence_right_rad,
                     "radians, counter-clockwise seen from above")
      .def("all_finite", &HeadJointState<double>::all_finite);

  py::class_<HeadJointLimits<double>>(m, "HeadJointLimits", "Joint limits, radians (inclusive).")
      .def(py::init<>())
      .def_readwrite("tilt_min_rad", &HeadJointLimits<double>::tilt_min_rad)
      .def_readwrite("tilt_max_rad", &HeadJointLimits<double>::tilt_max_rad)
      .def_readwrite("vergence_min_rad", &HeadJointLimits<double>::vergence_min_rad)
      .def_readwrite("vergence_max_rad", &HeadJointLimits<double>::vergence_max_rad)
      .def("contains", &HeadJointLimits<double>::contains, py::arg("joints"));

  py::enum_<FixationStatus>(m, "FixationStatus", "The outcome of a fixation request.")
      .value("ok", FixationStatus::ok)
      .value("not_finite", FixationStatus::not_finite)
      .value("not_in_front", FixationStatus::not_in_front)
      .value("outside_limits", FixationStatus::outside_limits);
  py::class_<Fixation<double>>(m, "Fixation", "Joint angles that put a point on both optical axes.")
      .def_readonly("joints", &Fixation<double>::joints)
      .def_readonly("status", &Fixation<double>::status)
      .def("ok", &Fixation<double>::ok);

  py::class_<CameraView<double>>(m, "CameraView",
                                 "One camera at one instant: the pose of its optical frame in the head frame "
                                 "(4x4, metres) and the intrinsics in force.")
      .def(py::init([](const Eigen::Matrix4d& head_from_camera, const PinholeIntrinsicsd& intrinsics) {
             return CameraView<double>{isometry_from(head_from_camera, "head_from_camera"), intrinsics};
           }),
           py::arg("head_from_camera") = Eigen::Matrix4d::Identity().eval(), py::arg("intrinsics") = PinholeIntrinsicsd{})
      .def_property(
          "head_from_camera", [](const CameraView<double>& c) { return Eigen::Matrix4d(c.head_from_camera.matrix()); },
          [](CameraView<double>& c, const Eigen::Matrix4d& t) { c.head_from_camera = isometry_from(t, "head_from_camera"); },
          "The optical frame's pose in the head frame, a 4x4 homogeneous matrix (metres).")
      .def_readwrite("intrinsics", &CameraView<double>::intrinsics)
      .def("centre", &CameraView<double>::centre, "The optical centre in the head frame, metres.")
      .def("viewing_ray", &CameraView<double>::viewing_ray, py::arg("pixel"),
           "The unit direction (head frame) of the ray through a pixel.");

  py::class_<StereoCameras<double>>(m, "StereoCameras", "Both cameras of a stereo pair at one instant.")
      .def(py::init([](const CameraView<double>& left, const CameraView<double>& right) {
             return StereoCameras<double>{left, right};
           }),
           py::arg("left"), py::arg("right"))
      .def_readwrite("left", &StereoCameras<double>::left)
      .def_readwrite("right", &StereoCameras<double>::right);
  m.def("stereo_from_calibration", &stereo_from_calibration<double>, py::arg("rotation"), py::arg("translation"),
        py::arg("left"), py::arg("right"),
        "The stereo model of an OpenCV stereo calibration (X_right = R X_left + T, metres); the head frame is the "
        "left camera's optical frame. Raises InvalidArgument for a rotation that is not proper.");

  py::class_<StereoHeadd>(m, "StereoHead",
                          "A tilt + two-vergence stereo head (section 2.1, Fig. 1): head frame x forward, y left, "
                          "z up, the left camera at +y.")
      .def(py::init([](double baseline_m, const HeadJointLimits<double>& limits, const Eigen::Matrix4d& mount_left,
                       const Eigen::Matrix4d& mount_right) {
             return StereoHeadd(baseline_m, limits, isometry_from(mount_left, "mount_left"),
                                isometry_from(mount_right, "mount_right"));
           }),
           py::arg("baseline_m"), py::arg("limits") = HeadJointLimits<double>{},
           py::arg("mount_left") = Eigen::Matrix4d::Identity().eval(),
           py::arg("mount_right") = Eigen::Matrix4d::Identity().eval(),
           "baseline_m: metres between the vergence axes; mounts: 4x4 pose of each camera on its vergence link. "
           "Raises InvalidArgument for a non-positive baseline or inverted limits.")
      .def("baseline_m", &StereoHeadd::baseline_m)
      .def("limits", &StereoHeadd::limits)
      .def(
          "head_from_camera",
          [](const StereoHeadd& h, Side side, const HeadJointState<double>& q) {
            return Eigen::Matrix4d(h.head_from_camera(side, q).matrix());
          },
          py::arg("side"), py::arg("joints"), "The pose (4x4) of one camera's optical frame in the head frame.")
      .def("cameras", &StereoHeadd::cameras, py::arg("joints"), py::arg("left"), py::arg("right"),
           "Both cameras at the given joint angles with the intrinsics in force.")
      .def("fixate", &StereoHeadd::fixate, py::arg("point"),
           "The tilt and vergences that put a head-frame point (metres) on both optical axes.");

  py::enum_<ProjectionStatus>(m, "ProjectionStatus", "Why a projection has no pixel.")
      .value("ok", ProjectionStatus::ok)
      .value("behind_camera", ProjectionStatus::behind_camera)
      .value("not_finite", ProjectionStatus::not_finite);
  py::class_<Projection<double>>(m, "Projection", "A pixel of one camera and d(u, v)/d(point), 2x3, pixels/metre.")
      .def_readonly("pixel", &Projection<double>::pixel)
      .def_readonly("jacobian", &Projection<double>::jacobian)
      .def_readonly("depth", &Projection<double>::depth, "z in the optical frame, metres")
      .def_readonly("status", &Projection<double>::status)
      .def("ok", &Projection<double>::ok);
  py::class_<StereoProjection<double>>(m, "StereoProjection",
                                       "Both cameras' pixels (uL, vL, uR, vR) and the 4x3 Jacobian.")
      .def_readonly("pixels", &StereoProjection<double>::pixels)
      .def_readonly("jacobian", &StereoProjection<double>::jacobian)
      .def_readonly("status", &StereoProjection<double>::status)
      .def("ok", &StereoProjection<double>::ok);
  m.def("project", py::overload_cast<const CameraView<double>&, const Eigen::Vector3d&, double>(&project<double>),
        py::arg("camera"), py::arg("point"), py::arg("min_depth_m") = 1e-3,
        "Projects a head-frame point (metres) into one camera, with the analytic 2x3 Jacobian.");
  m.def("project", py::overload_cast<const StereoCameras<double>&, const Eigen::Vector3d&, double>(&project<double>),
        py::arg("cameras"), py::arg("point"), py::arg("min_depth_m") = 1e-3,
        "Projects a head-frame point (metres) into both cameras, with the 4x3 Jacobian.");

  py::enum_<TriangulationStatus>(m, "TriangulationStatus", "Why a triangulation has no point.")
      .value("ok", TriangulationStatus::ok)
      .value("not_finite", TriangulationStatus::not_finite)
      .value("parallel_rays", TriangulationStatus::parallel_rays)
      .value("behind_camera", TriangulationStatus::behind_camera)
      .value("not_converged", TriangulationStatus::not_converged);
  py::class_<Triangulation<double>>(m, "Triangulation",
                                    "A triangulated point (head frame, metres), its 3x3 covariance (m^2) and the "
                                    "RMS reprojection error (pixels).")
      .def_readonly("point", &Triangulation<double>::point)
      .def_readonly("covariance", &Triangulation<double>::covariance)
      .def_readonly("rms_reprojection_px", &Triangulation<double>::rms_reprojection_px)
      .def_readonly("status", &Triangulation<double>::status)
      .def("ok", &Triangulation<double>::ok);
  m.def("triangulate", &triangulate<double>, py::arg("cameras"), py::arg("left_px"), py::arg("right_px"),
        py::arg("sigma_left_px") = 1.0, py::arg("sigma_right_px") = 1.0,
        "Triangulates a stereo pair of pixels: the rays' midpoint refined by Gauss-Newton on the reprojection "
        "error; covariance (J^T W J)^-1 from the pixel noise (pixels).");
}

}  // namespace activesense::python
