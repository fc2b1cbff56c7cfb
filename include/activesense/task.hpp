#pragma once
/// \file
/// The task layer: the stereo target tracker, gaze and zoom (the active-vision step), the
/// base controllers, the pose search, the grip-training session and the gripping task.

#include "activesense/task/active_vision.hpp"
#include "activesense/task/base_controllers.hpp"
#include "activesense/task/ego_motion.hpp"
#include "activesense/task/gaze_controller.hpp"
#include "activesense/task/gripping_task.hpp"
#include "activesense/task/phase.hpp"
#include "activesense/task/pose_search.hpp"
#include "activesense/task/stereo_target_tracker.hpp"
#include "activesense/task/target_geometry.hpp"
#include "activesense/task/target_status.hpp"
#include "activesense/task/task_failure.hpp"
#include "activesense/task/task_report.hpp"
#include "activesense/task/training_session.hpp"
