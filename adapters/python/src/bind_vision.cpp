// activesense.vision: the hierarchical tracker on numpy images (no copy; the GIL released while
// a frame is tracked).
#include <array>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "activesense/vision/hierarchical_tracker.hpp"
#include "bindings.hpp"
#include "numpy_image.hpp"

namespace activesense::python {

void bind_vision(py::module_& m) {
  using namespace vision;
  py::enum_<RobustLoss>(m, "RobustLoss", "Robust weighting of the residuals.")
      .value("none", RobustLoss::none)
      .value("huber", RobustLoss::huber)
      .value("tukey", RobustLoss::tukey);

  py::class_<RegionTrackerParameters>(m, "RegionTrackerParameters",
                                      "Iteration control of one pyramid level; RegionTrackerParameters(field=value, "
                                      "...) sets fields by name.")
      .def(keyword_init<RegionTrackerParameters>())
      .def_readwrite("max_iterations", &RegionTrackerParameters::max_iterations, "iteration cap per level")
      .def_readwrite("stop_px", &RegionTrackerParameters::stop_px,
                     "stop when the template border moves less, the level's pixels")
      .def_readwrite("coarse_stop_px", &RegionTrackerParameters::coarse_stop_px,
                     "the same on the coarser levels, pixels")
      .def_readwrite("gain_bias", &RegionTrackerParameters::gain_bias, "compensate an affine change of brightness")
      .def_readwrite("robust", &RegionTrackerParameters::robust, "robust weighting (RobustLoss)")
      .def_readwrite("huber_k", &RegionTrackerParameters::huber_k, "Huber's constant, robust standard deviations")
      .def_readwrite("tukey_c", &RegionTrackerParameters::tukey_c, "Tukey's constant, robust standard deviations")
      .def_readwrite("robust_sigma_max", &RegionTrackerParameters::robust_sigma_max,
                     "cap on the residuals' robust sd, grey levels")
      .def("validate", &RegionTrackerParameters::validate, "Raises InvalidArgument for a value out of range.");

  py::class_<TrackerParameters>(m, "TrackerParameters",
                                "Settings of the hierarchical tracker; TrackerParameters(field=value, ...) sets "
                                "fields by name.")
      .def(keyword_init<TrackerParameters>())
      .def_readwrite("levels", &TrackerParameters::levels, "k of the paper, pyramid levels in [1, 6]")
      .def_readwrite("region", &TrackerParameters::region, "per-level iteration control (RegionTrackerParameters)")
      .def_readwrite("search_margin_px", &TrackerParameters::search_margin_px,
                     "level-0 pixels around the predicted region in the pyramid")
      .def_readwrite("min_zncc", &TrackerParameters::min_zncc, "below it the target is lost (low correlation)")
      .def_readwrite("min_scale", &TrackerParameters::min_scale, "relative to the template")
      .def_readwrite("max_scale", &TrackerParameters::max_scale, "relative to the template")
      .def_readwrite("max_scale_capacity", &TrackerParameters::max_scale_capacity,
                     "the pyramid buffers hold regions up to this scale without reallocating")
      .def_readwrite("min_scale_template_px", &TrackerParameters::min_scale_template_px,
                     "levels whose template is smaller (pixels) estimate translation only")
      .def_readwrite("coarse_search_px", &TrackerParameters::coarse_search_px,
                     "whole-pixel search radius on the coarsest level, pixels (0: none)")
      .def_readwrite("coarse_search_below_zncc", &TrackerParameters::coarse_search_below_zncc,
                     "the search runs when the coarsest level's ZNCC ends below this")
      .def("validate", &TrackerParameters::validate, "Raises InvalidArgument for a value out of range.");

  py::enum_<TrackStatus>(m, "TrackStatus", "The state of the target after a frame.")
      .value("tracking", TrackStatus::tracking)
      .value("lost_out_of_image", TrackStatus::lost_out_of_image)
      .value("lost_scale", TrackStatus::lost_scale)
      .value("lost_low_correlation", TrackStatus::lost_low_correlation)
      .value("lost_diverged", TrackStatus::lost_diverged)
      .value("not_initialised", TrackStatus::not_initialised)
      .value("invalid_image", TrackStatus::invalid_image);
  m.def(
      "to_string", [](TrackStatus status) { return std::string(to_string(status)); }, py::arg("status"),
      "The status as the C++ to_string() writes it (e.g. 'lost: low correlation').");

  py::class_<TrackResult>(m, "TrackResult",
                          "One frame's result: the region's centre (level-0 pixels), its scale relative to the "
                          "template, the status, the final ZNCC, iterations per level (index 0 = finest), the "
                          "robust inlier ratio.")
      .def_readonly("position", &TrackResult::position, "centre (x, y), level-0 pixels")
      .def_readonly("scale", &TrackResult::scale, "relative to the template")
      .def_readonly("status", &TrackResult::status)
      .def_readonly("zncc", &TrackResult::zncc, "zero-mean normalised cross-correlation at the result")
      .def_readonly("iterations", &TrackResult::iterations, "iterations per level, index 0 = finest")
      .def_readonly("inlier_ratio", &TrackResult::inlier_ratio)
      .def("tracking", &TrackResult::tracking);

  py::class_<HierarchicalTracker>(m, "HierarchicalTracker",
                                  "The k-level region tracker of section 2.1 (translation + scale, coarse to fine). "
                                  "Images are 2-D numpy arrays of uint8 or float32 with contiguous rows, read in "
                                  "place (no copy). Not safe for concurrent use; one per camera.")
      .def(py::init<TrackerParameters>(), py::arg("parameters") = TrackerParameters{},
           "Raises InvalidArgument for parameters out of range.")
      .def("parameters", &HierarchicalTracker::parameters)
      .def(
          "initialise",
          [](HierarchicalTracker& t, const py::object& image, const std::array<double, 4>& region) {
            const cv::Mat frame = image_view(image, "image");
            py::gil_scoped_release unlocked;
            return t.initialise(frame, cv::Rect2d(region[0], region[1], region[2], region[3]));
          },
          py::arg("image"), py::arg("region"),
          "Takes the template from region = (x, y, w, h), level-0 pixels (centre x + (w-1)/2, y + (h-1)/2). "
          "Returns False, leaving the tracker uninitialised, for a region outside the image or without texture.")
      .def("initialised", &HierarchicalTracker::initialised)
      .def("template_width", &HierarchicalTracker::template_width, "pixels, rounded to a multiple of 2^(k-1)")
      .def("template_height", &HierarchicalTracker::template_height, "pixels")
      .def("position", &HierarchicalTracker::position, "the current estimate's centre (x, y), pixels")
      .def("scale", &HierarchicalTracker::scale)
      .def("set_prediction", &HierarchicalTracker::set_prediction, py::arg("position"), py::arg("scale"),
           "Overrides the prediction for the next frame: centre (x, y) in pixels and scale (ignored when not "
           "finite or not positive).")
      .def("notify_zoom", &HierarchicalTracker::notify_zoom, py::arg("ratio"), py::arg("principal_before"),
           py::arg("principal_after"),
           "The focal length changed by `ratio` (new / old) and the principal point (pixels) moved: predicts the "
           "region's centre and scale for the next frame.")
      .def(
          "track",
          [](HierarchicalTracker& t, const py::object& image) {
            const cv::Mat frame = image_view(image, "image");
            py::gil_scoped_release unlocked;
            return t.track(frame);
          },
          py::arg("image"),
          "Tracks the region into the image from the current prediction; losses are statuses, not exceptions.");
}

}  // namespace activesense::python
