// Private: the Bullet backend of the execution protocol (bullet_backend.cpp).
#pragma once

#include <memory>
#include <taskwrench/execution_protocol.hpp>

namespace taskwrench {

/// A fresh Bullet world for one run, built from the protocol's setup (the hand at the wrist,
/// preopened; the object static at its perturbed pose). The backend keeps references to `hand`
/// and `setup`: both must outlive it.
std::unique_ptr<ExecutionBackend> make_bullet_backend(const HandModel& hand,
                                                      const PlanningObject& object,
                                                      const ExecutionSetup& setup,
                                                      const ExecutionRequest& request);

}  // namespace taskwrench
