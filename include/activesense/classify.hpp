#pragma once
/// \file
/// Pose classification (section 2.2): the interface, the wavelet-feature classifier, and the
/// parametric eigenspace classifier (its peer); the search over a region's small misalignments, and a robot's view made from a turntable view
/// to evaluate them.

#include "activesense/classify/haar_wavelet.hpp"
#include "activesense/classify/parametric_eigenspace.hpp"
#include "activesense/classify/pose_classifier.hpp"
#include "activesense/classify/region_alignment.hpp"
#include "activesense/classify/view_perturbation.hpp"
#include "activesense/classify/wavelet_classifier.hpp"
