// activesense.classify: the wavelet pose classifier trained from and applied to numpy images.
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "activesense/classify/pose_classifier.hpp"
#include "activesense/classify/region_alignment.hpp"
#include "activesense/classify/wavelet_classifier.hpp"
#include "bindings.hpp"
#include "numpy_image.hpp"

namespace activesense::python {

void bind_classify(py::module_& m) {
  using namespace classify;
  py::enum_<ClassifyStatus>(m, "ClassifyStatus", "Why a classification has no hypotheses.")
      .value("ok", ClassifyStatus::ok)
      .value("empty_model", ClassifyStatus::empty_model)
      .value("wrong_size", ClassifyStatus::wrong_size)
      .value("invalid_image", ClassifyStatus::invalid_image);
  py::class_<RegionAlignment>(m, "RegionAlignment",
                              "Where the object lies in a region against the training views: its centre offset_px "
                              "(x, y) from the region's centre and scale times as large.")
      .def_property_readonly("offset_px",
                             [](const RegionAlignment& a) { return py::make_tuple(a.offset_px.x, a.offset_px.y); })
      .def_readonly("scale", &RegionAlignment::scale);
  py::class_<AlignmentSearch>(m, "AlignmentSearch",
                              "The misalignments the wavelet classifier searches (ours): whole-pixel offsets within "
                              "+-shift_px, scales 1 + k scale_step for |k| <= scale_steps, under a normal prior of "
                              "deviation prior_sd_px pixels; AlignmentSearch.none() searches nothing.")
      .def(keyword_init<AlignmentSearch>())
      .def_readwrite("shift_px", &AlignmentSearch::shift_px)
      .def_readwrite("scale_step", &AlignmentSearch::scale_step)
      .def_readwrite("scale_steps", &AlignmentSearch::scale_steps)
      .def_readwrite("prior_sd_px", &AlignmentSearch::prior_sd_px)
      .def_static("none", &AlignmentSearch::none)
      .def("validate", &AlignmentSearch::validate);
  py::class_<PoseHypothesis>(m, "PoseHypothesis",
                             "One answer: class, pose (radians in [0, 2 pi), the rotation about the vertical axis "
                             "relative to the line of sight), score (log-likelihood), confidence in [0, 1] and the "
                             "region's alignment.")
      .def_readonly("object_class", &PoseHypothesis::object_class)
      .def_readonly("pose_rad", &PoseHypothesis::pose_rad)
      .def_readonly("score", &PoseHypothesis::score)
      .def_readonly("confidence", &PoseHypothesis::confidence)
      .def_readonly("alignment", &PoseHypothesis::alignment);
  py::class_<Classification>(m, "Classification", "Ranked hypotheses, best first.")
      .def_readonly("status", &Classification::status)
      .def_readonly("hypotheses", &Classification::hypotheses)
      .def("ok", &Classification::ok)
      .def("best", &Classification::best, "The first hypothesis (only when ok()).");
  py::class_<TrainingView>(m, "TrainingView",
                           "A turntable view of one object at a known pose (radians); the optional mask (uint8, "
                           "same size, non-zero on the object) says which pixels are the object.")
      .def(py::init([](const py::object& image, int object_class, double pose_rad, const py::object& mask) {
             TrainingView view{image_view(image, "image").clone(), object_class, pose_rad, cv::Mat()};
             if (!mask.is_none()) view.mask = image_view(mask, "mask").clone();
             return view;
           }),
           py::arg("image"), py::arg("object_class") = 0, py::arg("pose_rad") = 0.0, py::arg("mask") = py::none(),
           "Copies the image and the mask (numpy, 2-D uint8 or float32).")
      .def_property_readonly("image", [](const TrainingView& v) { return to_numpy(v.image); })
      .def_property_readonly("mask", [](const TrainingView& v) { return to_numpy(v.mask); })
      .def_readwrite("object_class", &TrainingView::object_class)
      .def_readwrite("pose_rad", &TrainingView::pose_rad);

  py::class_<WaveletClassifierParameters>(m, "WaveletClassifierParameters",
                                          "Settings of the wavelet classifier; WaveletClassifierParameters(field=value).")
      .def(keyword_init<WaveletClassifierParameters>())
      .def_readwrite("region_px", &WaveletClassifierParameters::region_px, "the square region classified, pixels")
      .def_readwrite("scale", &WaveletClassifierParameters::scale, "wavelet scale s: cells of 2^s x 2^s pixels")
      .def_readwrite("augment_shift_px", &WaveletClassifierParameters::augment_shift_px,
                     "training variants shifted by up to this many pixels each way")
      .def_readwrite("min_sigma", &WaveletClassifierParameters::min_sigma, "floor on every feature's sd, log units")
      .def_readwrite("object_fraction", &WaveletClassifierParameters::object_fraction)
      .def_readwrite("refine_steps", &WaveletClassifierParameters::refine_steps)
      .def_readwrite("max_hypotheses", &WaveletClassifierParameters::max_hypotheses)
      .def_readwrite("confidence_cells", &WaveletClassifierParameters::confidence_cells)
      .def_readwrite("normalise_shading", &WaveletClassifierParameters::normalise_shading,
                     "ours: features relative to their 3 x 3 cell neighbourhood; False: the paper's features")
      .def_readwrite("alignment", &WaveletClassifierParameters::alignment,
                     "ours: the region's misalignments searched (an AlignmentSearch)")
      .def("validate", &WaveletClassifierParameters::validate);

  py::class_<WaveletPoseClassifier>(m, "WaveletPoseClassifier",
                                    "The wavelet pose classifier of section 2.2 (Grzegorzek et al.): Haar cell "
                                    "features, normal densities per pose, continuous pose by interpolation.")
      .def(py::init<WaveletClassifierParameters>(), py::arg("parameters") = WaveletClassifierParameters{},
           "Raises InvalidArgument for parameters out of range.")
      .def("train", &WaveletPoseClassifier::train, py::arg("views"), py::call_guard<py::gil_scoped_release>(),
           "Learns from turntable views (a list of TrainingView); raises InvalidArgument for views it cannot use.")
      .def(
          "classify",
          [](const WaveletPoseClassifier& c, const py::object& region) {
            const cv::Mat image = image_view(region, "region");
            py::gil_scoped_release unlocked;
            return c.classify(image);
          },
          py::arg("region"), "Classifies one region (numpy, region_size()); bad input is a status, not an exception.")
      .def("region_size", [](const WaveletPoseClassifier& c) {
        const cv::Size size = c.region_size();
        return py::make_tuple(size.width, size.height);
      }, "(width, height) in pixels")
      .def("save", &WaveletPoseClassifier::save, py::arg("file"), "Writes the model (versioned YAML).")
      .def("load", &WaveletPoseClassifier::load, py::arg("file"),
           "Reads a model written by save(); raises ParseError for a missing or malformed file.");
}

}  // namespace activesense::python
