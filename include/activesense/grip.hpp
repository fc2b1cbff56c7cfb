#pragma once
/// \file
/// The grip module: movement cost, kernel-regression Q-function, Monte Carlo learning, policy
/// search, exploration and persistence (section 2.2 of the paper, eq. (6)-(15)).

#include "activesense/grip/action_value.hpp"
#include "activesense/grip/exploration.hpp"
#include "activesense/grip/kernel_q.hpp"
#include "activesense/grip/monte_carlo.hpp"
#include "activesense/grip/movement_cost.hpp"
#include "activesense/grip/policy.hpp"
#include "activesense/grip/sample_file.hpp"
#include "activesense/grip/trial_learning.hpp"
