#pragma once
/// \file
/// A 2-D numpy array (uint8 or float32) seen as a cv::Mat header on the same memory, without a
/// copy. The array's rows must be contiguous (element stride = item size) with a positive row
/// stride, as C-contiguous arrays and row/column slices of them are; anything else raises.

#include <string>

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

}  // namespace activesense::python
