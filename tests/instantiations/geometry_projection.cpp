// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/geometry/projection.hpp"

template struct activesense::geometry::Projection<float>;
template struct activesense::geometry::Projection<double>;
template struct activesense::geometry::StereoProjection<float>;
template struct activesense::geometry::StereoProjection<double>;
