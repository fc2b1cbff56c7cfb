#pragma once
/// \file
/// Images between numpy and OpenCV without a copy. In: a 2-D numpy array (uint8 or float32) seen
/// as a cv::Mat header on the same memory; its rows must be contiguous (element stride = item
/// size) with a positive row stride, as C-contiguous arrays and row/column slices of them are;
/// anything else raises. Out: a cv::Mat's buffer as a numpy array that keeps the Mat alive.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace activesense::python {

/// The cv::Mat header (CV_8UC1 or CV_32FC1) over `image`'s buffer; valid while `image` lives.
/// Raises TypeError for an object that is not a numpy array or has another dtype, ValueError for
/// a shape that is not 2-D or rows that are not contiguous. `what` names the argument.
inline cv::Mat image_view(const pybind11::object& image, const char* what) {
  namespace py = pybind11;
  if (!py::isinstance<py::array>(image)) {
    throw py::type_error(std::string(what) + " must be a numpy array (2-D, uint8 or float32), got " +
                         std::string(py::str(py::type::of(image).attr("__name__"))));
  }
  const auto array = py::reinterpret_borrow<py::array>(image);
  int type = -1;
  if (array.dtype().is(py::dtype::of<std::uint8_t>())) type = CV_8UC1;
  if (array.dtype().is(py::dtype::of<float>())) type = CV_32FC1;
  if (type < 0) {
    throw py::type_error(std::string(what) + " must have dtype uint8 or float32, got " +
                         std::string(py::str(array.dtype())));
  }
  if (array.ndim() != 2) {
    throw py::value_error(std::string(what) + " must be 2-D (rows, columns), got " + std::to_string(array.ndim()) +
                          " dimensions");
  }
  const auto item = array.itemsize();
  const auto rows = array.shape(0), cols = array.shape(1);
  const auto row_stride = array.strides(0), column_stride = array.strides(1);
  if ((cols > 1 && column_stride != item) || (rows > 1 && (row_stride < cols * item || row_stride % item != 0))) {
    throw py::value_error(std::string(what) +
                          " must have contiguous rows (a C-contiguous array or a slice of rows and columns of "
                          "one); use numpy.ascontiguousarray()");
  }
  const auto step = rows > 1 ? std::size_t(row_stride) : std::size_t(cols * item);
  // The tracker only reads the image: the const_cast never leads to a write.
  return cv::Mat(int(rows), int(cols), type, const_cast<void*>(array.data()), step);
}

/// The image as a numpy array on the same buffer (rows x columns, or rows x columns x channels),
/// which holds a reference to the cv::Mat's data: no copy. Raises TypeError for a depth other than
/// 8-bit unsigned or 32-bit float; an empty image gives a 0 x 0 array.
inline pybind11::array to_numpy(const cv::Mat& image) {
  namespace py = pybind11;
  if (image.empty()) return py::array_t<std::uint8_t>(std::vector<py::ssize_t>{0, 0});
  if (image.depth() != CV_8U && image.depth() != CV_32F) {
    throw py::type_error("images of OpenCV depth " + std::to_string(image.depth()) + " have no numpy conversion");
  }
  auto* held = new cv::Mat(image);  // shares the buffer; the capsule releases it with the array
  py::capsule owner(held, [](void* mat) { delete static_cast<cv::Mat*>(mat); });
  const auto item = py::ssize_t(image.elemSize1());
  std::vector<py::ssize_t> shape{image.rows, image.cols}, strides{py::ssize_t(image.step[0]), py::ssize_t(image.elemSize())};
  if (image.channels() > 1) {
    shape.push_back(image.channels());
    strides.push_back(item);
  }
  const py::dtype dtype = image.depth() == CV_8U ? py::dtype::of<std::uint8_t>() : py::dtype::of<float>();
  return py::array(dtype, shape, strides, held->data, owner);
}

}  // namespace activesense::python
