// Simulated grasp execution in Bullet: the protocol (execution_protocol.cpp) on the Bullet
// backend (bullet_backend.cpp), one run, and seeded trials over threads.
#include <taskwrench/execution.hpp>

#include <memory>
#include <taskwrench/errors.hpp>
#include <taskwrench/execution_protocol.hpp>
#include <utility>
#include <vector>

#include "bullet_backend.hpp"
#include "check.hpp"
#include "execution_checks.hpp"
#include "parallel.hpp"

namespace taskwrench {

using detail::fail;

ExecutionResult execute_grasp(const HandModel& hand, const PlanningObject& object,
                              const ExecutionGrasp& grasp,
                              const Eigen::Ref<const Wrenches>& disturbances,
                              const ExecutionRequest& request, const Perturbation& perturbation,
                              Progress* progress) {
  const ExecutionSetup setup = execution_setup(hand, object, grasp, request, perturbation);
  detail::check_disturbances(disturbances);
  const std::unique_ptr<ExecutionBackend> bullet = make_bullet_backend(hand, object, setup, request);
  return run_protocol(*bullet, hand, setup, disturbances, request, progress);
}

ClosingState closing_state(const HandModel& hand, const PlanningObject& object,
                           const ExecutionGrasp& grasp, const ExecutionRequest& request,
                           const Perturbation& perturbation) {
  const ExecutionSetup setup = execution_setup(hand, object, grasp, request, perturbation);
  const std::unique_ptr<ExecutionBackend> bullet = make_bullet_backend(hand, object, setup, request);
  return run_closing(*bullet, hand, setup, request);
}

std::vector<TrialsResult> run_trials(const HandModel& hand, const PlanningObject& object,
                                     const std::vector<ExecutionGrasp>& grasps,
                                     const Eigen::Ref<const Wrenches>& disturbances,
                                     const ExecutionRequest& request, const TrialRequest& trials,
                                     Progress* progress) {
  detail::check_execution_request(request);
  detail::check_disturbances(disturbances);
  if (grasps.empty()) fail("grasps: expected at least one grasp, got none");
  for (std::size_t g = 0; g < grasps.size(); ++g)
    detail::check_execution_grasp(hand, grasps[g], "grasps[" + std::to_string(g) + "]");
  trials.validate();

  const auto n_trials = static_cast<std::size_t>(trials.trials);
  std::vector<Perturbation> perturbations(n_trials);
  std::vector<std::uint64_t> seeds(n_trials);
  for (std::size_t t = 0; t < n_trials; ++t)
    perturbations[t] = trial_perturbation(trials, static_cast<int>(t), &seeds[t]);

  std::vector<TrialsResult> out(grasps.size());
  for (TrialsResult& r : out) {
    r.trials.resize(n_trials);
    r.seed = trials.seed;
  }
  // parallel_for counts finished items in progress->done; cancellation is checked per step by
  // execute_grasp (through the same Progress) and between items by parallel_for.
  Progress* inner = progress;
  detail::parallel_for(grasps.size() * n_trials, resolve_threads(trials.threads), progress,
                       [&](int, std::size_t item) {
                         const std::size_t g = item / n_trials, t = item % n_trials;
                         ExecutionResult r = execute_grasp(hand, object, grasps[g], disturbances,
                                                           request, perturbations[t], inner);
                         r.seed = seeds[t];
                         out[g].trials[t] = std::move(r);
                       });
  if (progress && progress->cancel) throw Cancelled("run_trials: cancelled");
  for (TrialsResult& r : out) {
    std::size_t ok = 0;
    for (const ExecutionResult& e : r.trials) ok += e.success ? 1 : 0;
    r.success_rate = static_cast<double>(ok) / static_cast<double>(n_trials);
  }
  return out;
}

}  // namespace taskwrench
