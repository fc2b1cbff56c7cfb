#pragma once
/// \file
/// The device interfaces: Camera, Lens, Head, Base, Gripper, the ReadingTime their readings are
/// asked at, the synchronised StereoRig, and a Head put together from three Joints.

#include "activesense/hw/base.hpp"
#include "activesense/hw/camera.hpp"
#include "activesense/hw/device.hpp"
#include "activesense/hw/gripper.hpp"
#include "activesense/hw/head.hpp"
#include "activesense/hw/joint.hpp"
#include "activesense/hw/joint_head.hpp"
#include "activesense/hw/lens.hpp"
#include "activesense/hw/on_request.hpp"
#include "activesense/hw/reading_time.hpp"
#include "activesense/hw/status.hpp"
#include "activesense/hw/stereo_rig.hpp"
