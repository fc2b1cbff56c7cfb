// activesense.grip: the double instantiations of the grip learner, its action values and policy.
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "activesense/grip/action_value.hpp"
#include "activesense/grip/kernel_q.hpp"
#include "activesense/grip/monte_carlo.hpp"
#include "activesense/grip/movement_cost.hpp"
#include "activesense/grip/policy.hpp"
#include "activesense/grip/sample_file.hpp"
#include "activesense/grip/trial_learning.hpp"
#include "bindings.hpp"

namespace activesense::python {

void bind_grip(py::module_& m) {
  using namespace grip;
  using Step = GripStep<double>;
  using Learner = MonteCarloLearner<double>;

  py::class_<MovementCost<double>>(m, "MovementCost", "Eq. (8): the movement cost; MovementCost(field=value, ...).")
      .def(keyword_init<MovementCost<double>>())
      .def_readwrite("weight", &MovementCost<double>::weight, "m in [0, 1]")
      .def_readwrite("max_reward", &MovementCost<double>::max_reward, "MAX, the best rating")
      .def("validate", &MovementCost<double>::validate)
      .def("__call__", &MovementCost<double>::operator(), py::arg("delta_phi_rad"),
           "m MAX min(delta, 2 pi - delta) / (2 pi) for a move of delta_phi_rad radians.");
  py::class_<KernelParameters<double>>(m, "KernelParameters",
                                       "The kernel K(x) = exp(-x^2 / D^2) of eq. (12); KernelParameters(field=value).")
      .def(keyword_init<KernelParameters<double>>())
      .def_readwrite("width_rad", &KernelParameters<double>::width_rad, "D, radians, in (0, pi]")
      .def_readwrite("weight_floor", &KernelParameters<double>::weight_floor, "weights below it are dropped")
      .def("validate", &KernelParameters<double>::validate)
      .def("cutoff_rad", &KernelParameters<double>::cutoff_rad);
  py::enum_<CostHandling>(m, "CostHandling", "Where the movement cost enters Q^.")
      .value("in_returns", CostHandling::in_returns)
      .value("decoupled", CostHandling::decoupled);
  py::class_<LearnerParameters<double>>(m, "LearnerParameters",
                                        "Learning parameters (eq. (9)-(12)); LearnerParameters(field=value, ...).")
      .def(keyword_init<LearnerParameters<double>>())
      .def_readwrite("discount", &LearnerParameters<double>::discount, "gamma in [0, 1] of eq. (9)")
      .def_readwrite("cost", &LearnerParameters<double>::cost, "MovementCost")
      .def_readwrite("cost_handling", &LearnerParameters<double>::cost_handling, "CostHandling")
      .def_readwrite("kernel", &LearnerParameters<double>::kernel, "KernelParameters")
      .def("validate", &LearnerParameters<double>::validate);

  py::class_<Step>(m, "GripStep", "One step of an episode: class, pose (rad), action (rad), rating (0 .. MAX).")
      .def(py::init([](int object_class, double pose_rad, double action_rad, double rating) {
             return Step{object_class, pose_rad, action_rad, rating};
           }),
           py::arg("object_class") = 0, py::arg("pose_rad") = 0.0, py::arg("action_rad") = 0.0, py::arg("rating") = 0.0)
      .def_readwrite("object_class", &Step::object_class)
      .def_readwrite("pose_rad", &Step::pose_rad)
      .def_readwrite("action_rad", &Step::action_rad)
      .def_readwrite("rating", &Step::rating);
  py::class_<StateActionValue<double>>(m, "StateActionValue", "Q(s, a) of eq. (10): the mean return of one pair.")
      .def_readonly("object_class", &StateActionValue<double>::object_class)
      .def_readonly("pose_rad", &StateActionValue<double>::pose_rad)
      .def_readonly("action_rad", &StateActionValue<double>::action_rad)
      .def_readonly("mean_return", &StateActionValue<double>::mean_return)
      .def_readonly("count", &StateActionValue<double>::count);
  py::class_<BandwidthScore<double>>(m, "BandwidthScore", "Leave-one-out score of one kernel width.")
      .def_readonly("width_rad", &BandwidthScore<double>::width_rad)
      .def_readonly("mean_squared_error", &BandwidthScore<double>::mean_squared_error)
      .def_readonly("scored", &BandwidthScore<double>::scored);

  py::class_<GripState<double>>(m, "GripState", "The state: object class and pose (rad).")
      .def(py::init([](int object_class, double pose_rad) { return GripState<double>{object_class, pose_rad}; }),
           py::arg("object_class") = 0, py::arg("pose_rad") = 0.0)
      .def_readwrite("object_class", &GripState<double>::object_class)
      .def_readwrite("pose_rad", &GripState<double>::pose_rad);
  py::enum_<EvaluationStatus>(m, "EvaluationStatus", "Why an evaluation of Q^ has no value.")
      .value("ok", EvaluationStatus::ok)
      .value("unknown_class", EvaluationStatus::unknown_class)
      .value("no_support", EvaluationStatus::no_support)
      .value("not_finite", EvaluationStatus::not_finite);
  py::class_<Estimate<double>>(m, "Estimate", "A value of Q^ with its truncation bound.")
      .def_readonly("value", &Estimate<double>::value)
      .def_readonly("weight_sum", &Estimate<double>::weight_sum)
      .def_readonly("error_bound", &Estimate<double>::error_bound)
      .def_readonly("neighbours", &Estimate<double>::neighbours)
      .def_readonly("status", &Estimate<double>::status)
      .def("ok", &Estimate<double>::ok);
  py::class_<ActionValueFunction<double>>(m, "ActionValueFunction", "Q^(s, a) of eq. (12) (immutable).")
      .def("__call__", &ActionValueFunction<double>::operator(), py::arg("state"), py::arg("action_rad"))
      .def("pose_value", &ActionValueFunction<double>::pose_value, py::arg("object_class"), py::arg("theta_rad"))
      .def("cost", &ActionValueFunction<double>::cost)
      .def("handling", &ActionValueFunction<double>::handling);

  py::class_<PolicyParameters<double>>(m, "PolicyParameters", "Grid and refinement of the policy search.")
      .def(keyword_init<PolicyParameters<double>>())
      .def_readwrite("grid_points", &PolicyParameters<double>::grid_points, "theta grid over [0, 2 pi), >= 360")
      .def_readwrite("refined_candidates", &PolicyParameters<double>::refined_candidates)
      .def_readwrite("tie_tolerance", &PolicyParameters<double>::tie_tolerance)
      .def("validate", &PolicyParameters<double>::validate);
  py::enum_<DecisionStatus>(m, "DecisionStatus", "Why a decision has no action.")
      .value("ok", DecisionStatus::ok)
      .value("no_samples", DecisionStatus::no_samples)
      .value("no_support", DecisionStatus::no_support)
      .value("not_finite", DecisionStatus::not_finite);
  py::class_<Decision<double>>(m, "Decision", "The chosen action in [0, 2 pi) (rad) and its value.")
      .def_readonly("action_rad", &Decision<double>::action_rad)
      .def_readonly("value", &Decision<double>::value)
      .def_readonly("status", &Decision<double>::status)
      .def("ok", &Decision<double>::ok);
  py::class_<GripPolicy<double>>(m, "GripPolicy", "The greedy policy of eq. (15) (immutable).")
      .def(py::init<ActionValueFunction<double>, PolicyParameters<double>>(), py::arg("q"),
           py::arg("parameters") = PolicyParameters<double>{})
      .def("q", &GripPolicy<double>::q)
      .def("decide", &GripPolicy<double>::decide, py::arg("state"), "pi(s): the action maximising Q^(s, .).");

  py::class_<Learner>(m, "MonteCarloLearner", "Every-visit Monte Carlo learner of eq. (9)-(10).")
      .def(py::init<LearnerParameters<double>>(), py::arg("parameters") = LearnerParameters<double>{},
           "Raises InvalidArgument for parameters out of range.")
      .def("parameters", &Learner::parameters)
      .def("add_episode", &Learner::add_episode, py::arg("steps"),
           "Records an episode (a list of GripStep); raises InvalidArgument for an empty one, non-finite values "
           "or a rating outside [0, MAX].")
      .def("episodes", &Learner::episodes, "The training log.")
      .def("state_action_values", &Learner::state_action_values)
      .def("action_value", py::overload_cast<>(&Learner::action_value, py::const_))
      .def("action_value", py::overload_cast<const KernelParameters<double>&>(&Learner::action_value, py::const_),
           py::arg("kernel"))
      .def("policy", &Learner::policy, py::arg("parameters") = PolicyParameters<double>{},
           py::call_guard<py::gil_scoped_release>(), "The greedy policy over the current Q^ (GIL released).")
      .def("choose_width_by_cross_validation", &Learner::choose_width_by_cross_validation,
           py::arg("candidates_rad"), py::call_guard<py::gil_scoped_release>(),
           "Leave-one-out choice of the kernel width D; sets it and returns every score.");
  py::class_<TrialLearningParameters<double>>(m, "TrialLearningParameters",
                                              "How a training session's trials are learnt: the learner's parameters "
                                              "and the kernel widths cross-validated; TrialLearningParameters(field=value).")
      .def(keyword_init<TrialLearningParameters<double>>())
      .def_readwrite("learner", &TrialLearningParameters<double>::learner, "LearnerParameters (cost weight 0.1)")
      .def_readwrite("candidate_widths_rad", &TrialLearningParameters<double>::candidate_widths_rad, "radians")
      .def("validate", &TrialLearningParameters<double>::validate);
  m.def("learn_from_trials", &learn_from_trials<double>, py::arg("trials"),
        py::arg("parameters") = TrialLearningParameters<double>{}, py::call_guard<py::gil_scoped_release>(),
        "The learner of a training session's trials (one-step episodes), the kernel width cross-validated; "
        "raises InvalidArgument for no trials.");
  m.def("save_learner", &save_learner<double>, py::arg("learner"), py::arg("path"),
        "Writes the learner (parameters and training log, activesense-grip-samples 1).");
  m.def("load_learner", &load_learner<double>, py::arg("path"),
        "Reads a learner written by save_learner(); raises ParseError (file, line, reason) for anything malformed.");
}

}  // namespace activesense::python
