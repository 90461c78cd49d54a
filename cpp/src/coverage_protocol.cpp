// The coverage protocol's Bullet entry point and the snapshot defaults of ExecutionBackend (the
// protocol itself is written once, beside the phases it reuses, in execution_protocol.cpp).
#include <taskwrench/coverage_protocol.hpp>

#include <memory>

#include "bullet_backend.hpp"
#include "check.hpp"

namespace taskwrench {

void ExecutionBackend::save_state() {
  detail::fail("backend.save_state: this backend keeps no snapshot (the coverage protocol needs "
               "save_state and restore_state)");
}

void ExecutionBackend::restore_state() {
  detail::fail("backend.restore_state: this backend keeps no snapshot (the coverage protocol "
               "needs save_state and restore_state)");
}

CoverageResult measure_coverage(const HandModel& hand, const PlanningObject& object,
                                const ExecutionGrasp& grasp,
                                const Eigen::Ref<const Wrenches>& wrenches,
                                const ExecutionRequest& request, const CoverageRequest& coverage,
                                Progress* progress) {
  const ExecutionRequest r = coverage_execution_request(request);
  coverage.validate();
  const ExecutionSetup setup = execution_setup(hand, object, grasp, r, Perturbation{});
  const std::unique_ptr<ExecutionBackend> bullet = make_bullet_backend(hand, object, setup, r);
  return run_coverage(*bullet, hand, setup, wrenches, r, coverage, progress);
}

}  // namespace taskwrench
