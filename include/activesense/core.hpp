#pragma once
/// \file
/// The core module: angles, time stamps, Gaussian helpers, checks and exception types.

#include "activesense/core/angles.hpp"
#include "activesense/core/check.hpp"
#include "activesense/core/error.hpp"
#include "activesense/core/gaussian.hpp"
#include "activesense/core/monotone_cubic.hpp"
#include "activesense/core/time.hpp"
