#pragma once
/// \file
/// The estimation module: the generic EKF, the paper's 9-D constant-acceleration target model,
/// the stereo measurement model, consistency statistics (section 2.1 of the paper).

#include "activesense/estimation/consistency.hpp"
#include "activesense/estimation/constant_acceleration.hpp"
#include "activesense/estimation/ekf.hpp"
#include "activesense/estimation/stereo_measurement.hpp"
