#pragma once
/// \file
/// The vision module: the ROI pyramid, the single-level region tracker and the hierarchical
/// tracker (section 2.1 of the paper), and the stereo patch match.

#include "activesense/vision/hierarchical_tracker.hpp"
#include "activesense/vision/region_tracker.hpp"
#include "activesense/vision/roi_pyramid.hpp"
#include "activesense/vision/stereo_match.hpp"
