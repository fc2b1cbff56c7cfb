// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/geometry/stereo_cameras.hpp"

template struct activesense::geometry::CameraView<float>;
template struct activesense::geometry::CameraView<double>;
template struct activesense::geometry::StereoCameras<float>;
template struct activesense::geometry::StereoCameras<double>;
