// Built with -O3 -ffp-contract=fast (see cpp/CMakeLists.txt) so the block loop vectorises and fuses
// multiply-adds. The shipped build stays portable: GCC's target_clones compiles the loop for
// several instruction sets and picks one when the library loads.
#include "gauge_kernel.hpp"

namespace taskwrench::detail {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define TASKWRENCH_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define TASKWRENCH_CLONES
#endif

TASKWRENCH_CLONES
void max_dot(const double* const x[6], Eigen::Index count, const double* coeffs, Eigen::Index rows,
             double* acc) {
  constexpr Eigen::Index B = kGaugeBlock;
  const double* __restrict x0 = x[0];
  const double* __restrict x1 = x[1];
  const double* __restrict x2 = x[2];
  const double* __restrict x3 = x[3];
  const double* __restrict x4 = x[4];
  const double* __restrict x5 = x[5];
  for (Eigen::Index i = 0; i < count; i += B) {
    // One block of samples stays in registers while every facet streams past it.
    double a0[B], a1[B], a2[B], a3[B], a4[B], a5[B], best[B];
    for (Eigen::Index l = 0; l < B; ++l) {
      a0[l] = x0[i + l];
      a1[l] = x1[i + l];
      a2[l] = x2[i + l];
      a3[l] = x3[i + l];
      a4[l] = x4[i + l];
      a5[l] = x5[i + l];
      best[l] = acc[i + l];
    }
    for (Eigen::Index j = 0; j < rows; ++j) {
      const double* c = coeffs + 6 * j;
      const double c0 = c[0], c1 = c[1], c2 = c[2], c3 = c[3], c4 = c[4], c5 = c[5];
      for (Eigen::Index l = 0; l < B; ++l) {
        const double s = c0 * a0[l] + c1 * a1[l] + c2 * a2[l] + c3 * a3[l] + c4 * a4[l] + c5 * a5[l];
        best[l] = s > best[l] ? s : best[l];
      }
    }
    for (Eigen::Index l = 0; l < B; ++l) acc[i + l] = best[l];
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
const char* gauge_kernel_variant() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return "x86-64-v4";
  if (__builtin_cpu_supports("x86-64-v3")) return "x86-64-v3";
  return "portable";
}
#else
const char* gauge_kernel_variant() { return "portable"; }
#endif

}  // namespace taskwrench::detail
