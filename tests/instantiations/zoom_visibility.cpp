// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/zoom/visibility.hpp"

template struct activesense::zoom::SensorWindow<float>;
template struct activesense::zoom::SensorWindow<double>;
template struct activesense::zoom::ObservationPrediction<float>;
template struct activesense::zoom::ObservationPrediction<double>;
template struct activesense::zoom::Visibility<float>;
template struct activesense::zoom::Visibility<double>;
template class activesense::zoom::VisibilityEstimator<float>;
template class activesense::zoom::VisibilityEstimator<double>;
