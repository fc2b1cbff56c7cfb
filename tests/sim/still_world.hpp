#pragma once
// A world without randomness in what the tests measure: no pixel noise, no change of the
// light, the head and lenses as calibrated, exact encoders, no slip.
#include "activesense/sim/world.hpp"

namespace activesense::sim::testing {

inline WorldParameters still_world() {
  WorldParameters p;
  p.render.noise_sd = 0.0;
  p.render.lighting_amplitude = 0.0;
  p.head_error = HeadCalibrationError::ideal();
  p.lens_error = LensCalibrationError::ideal();
  p.robot.encoder_noise_rad = 0.0;
  p.robot.slip_sd = p.robot.motion_noise_sd = 0.0;
  return p;
}

}  // namespace activesense::sim::testing
