#pragma once
/// \file
/// The zoom module: bivariate normal probabilities, visibility weights, the entropy criterion
/// with the classifier weight, and the zoom planner (eq. (3)-(5) and (16) of the paper).

#include "activesense/zoom/bivariate_normal.hpp"
#include "activesense/zoom/criterion.hpp"
#include "activesense/zoom/planner.hpp"
#include "activesense/zoom/visibility.hpp"
#include "activesense/zoom/zoom_bound.hpp"
