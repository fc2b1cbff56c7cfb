#pragma once
/// \file
/// Pose classification (section 2.2): the interface and the wavelet-feature classifier.

#include "activesense/classify/haar_wavelet.hpp"
#include "activesense/classify/pose_classifier.hpp"
#include "activesense/classify/wavelet_classifier.hpp"
