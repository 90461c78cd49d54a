// Private: the hot loop of task coverage, a fused "max-plus" product chosen at run time by CPU.
#pragma once

#include <Eigen/Core>

namespace taskwrench::detail {

/// For every sample i in [0, count): acc[i] = max(acc[i], max_j coeffs_j . x_i), where x_i is
/// (x[0][i], ..., x[5][i]) and coeffs is (rows, 6) row-major. count must be a multiple of
/// kGaugeBlock; x and acc hold at least count values.
void max_dot(const double* const x[6], Eigen::Index count, const double* coeffs, Eigen::Index rows,
             double* acc);

/// Samples are processed in blocks of this many (the SoA layout pads to it).
inline constexpr Eigen::Index kGaugeBlock = 16;

/// Name of the kernel variant this CPU runs ("x86-64-v4", "x86-64-v3" or "portable").
const char* gauge_kernel_variant();

}  // namespace taskwrench::detail
