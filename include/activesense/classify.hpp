#pragma once
/// \file
/// Pose classification (section 2.2): the interface, the wavelet-feature classifier, and the
/// parametric eigenspace classifier (its peer).

#include "activesense/classify/haar_wavelet.hpp"
#include "activesense/classify/parametric_eigenspace.hpp"
#include "activesense/classify/pose_classifier.hpp"
#include "activesense/classify/wavelet_classifier.hpp"
