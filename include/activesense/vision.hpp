#pragma once
/// \file
/// The vision module: the ROI pyramid, the single-level region tracker and the hierarchical
/// tracker (section 2.1 of the paper).

#include "activesense/vision/hierarchical_tracker.hpp"
#include "activesense/vision/region_tracker.hpp"
#include "activesense/vision/roi_pyramid.hpp"
