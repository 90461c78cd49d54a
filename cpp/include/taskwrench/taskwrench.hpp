// Umbrella header of the taskwrench C++ core.
#pragma once

#include <taskwrench/batch.hpp>
#include <taskwrench/contact.hpp>
#include <taskwrench/coverage.hpp>
#include <taskwrench/errors.hpp>
#include <taskwrench/grasp_wrench_space.hpp>
#include <taskwrench/task_metrics.hpp>
#include <taskwrench/types.hpp>
#include <taskwrench/version.hpp>
