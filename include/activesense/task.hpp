#pragma once
/// \file
/// The task layer: gaze control, stereo target tracking, the gripping task and its training.

#include "activesense/task/gaze_controller.hpp"
#include "activesense/task/gripping_task.hpp"
#include "activesense/task/stereo_target_tracker.hpp"
