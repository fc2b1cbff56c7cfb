// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/geometry/triangulation.hpp"

template struct activesense::geometry::Triangulation<float>;
template struct activesense::geometry::Triangulation<double>;
