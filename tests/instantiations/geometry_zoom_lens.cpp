// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/geometry/zoom_lens.hpp"

template struct activesense::geometry::ZoomCalibrationPoint<float>;
template struct activesense::geometry::ZoomCalibrationPoint<double>;
template class activesense::geometry::ZoomLensModel<float>;
template class activesense::geometry::ZoomLensModel<double>;
