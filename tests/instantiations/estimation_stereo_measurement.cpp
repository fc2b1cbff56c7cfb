// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/estimation/stereo_measurement.hpp"

template struct activesense::estimation::ImageMeasurement<float, 2>;
template struct activesense::estimation::ImageMeasurement<double, 2>;
template struct activesense::estimation::ImageMeasurement<float, 4>;
template struct activesense::estimation::ImageMeasurement<double, 4>;
