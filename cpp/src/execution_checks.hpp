// Private: the input checks of an execution that more than one source file needs (the protocol
// and the Bullet trials). Each throws InvalidArgument naming the argument.
#pragma once

#include <string>
#include <taskwrench/execution.hpp>

namespace taskwrench::detail {

void check_execution_request(const ExecutionRequest& request);
void check_disturbances(const Eigen::Ref<const Wrenches>& disturbances);
void check_execution_grasp(const HandModel& hand, const ExecutionGrasp& grasp, const std::string& name);

}  // namespace taskwrench::detail
