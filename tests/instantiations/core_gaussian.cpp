// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/core/gaussian.hpp"

template struct activesense::core::ScalarResult<float>;
template struct activesense::core::ScalarResult<double>;
