#pragma once
/// \file
/// The geometry module: intrinsics, zoom lens model, stereo head kinematics, projection with
/// Jacobians, triangulation, fixation (section 2.1 of the paper); lens calibration files.

#include "activesense/geometry/camera_info_file.hpp"
#include "activesense/geometry/intrinsics.hpp"
#include "activesense/geometry/projection.hpp"
#include "activesense/geometry/stereo_cameras.hpp"
#include "activesense/geometry/stereo_head.hpp"
#include "activesense/geometry/triangulation.hpp"
#include "activesense/geometry/zoom_lens.hpp"
#include "activesense/geometry/zoom_lens_file.hpp"
