#pragma once
/// \file
/// The umbrella header: every module of ActiveSense.

#include "activesense/classify.hpp"
#include "activesense/core.hpp"
#include "activesense/estimation.hpp"
#include "activesense/geometry.hpp"
#include "activesense/grip.hpp"
#include "activesense/hw.hpp"
#include "activesense/task.hpp"
#include "activesense/version.hpp"
#include "activesense/vision.hpp"
#include "activesense/zoom.hpp"
