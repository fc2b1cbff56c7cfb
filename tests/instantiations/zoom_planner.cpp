// Every member of the header's templates compiles for both scalars, also those no test calls:
// instantiated in a unit that includes the header alone (a compile check, tests/CMakeLists.txt).
#include "activesense/zoom/planner.hpp"

template struct activesense::zoom::ZoomPlannerParameters<float>;
template struct activesense::zoom::ZoomPlannerParameters<double>;
template struct activesense::zoom::ZoomPlanningInput<float>;
template struct activesense::zoom::ZoomPlanningInput<double>;
template struct activesense::zoom::ZoomEvaluation<float>;
template struct activesense::zoom::ZoomEvaluation<double>;
template struct activesense::zoom::ZoomDecision<float>;
template struct activesense::zoom::ZoomDecision<double>;
template class activesense::zoom::ZoomPlanner<float>;
template class activesense::zoom::ZoomPlanner<double>;
