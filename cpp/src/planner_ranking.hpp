// Private: how grasps are ranked (the rank key of an objective) and the branch-and-bound screen
// that bounds a grasp's rank key from its primitive wrenches, before any hull is built.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include <taskwrench/coverage.hpp>
#include <taskwrench/grasp_planner.hpp>

namespace taskwrench::detail {

// The rank key (grasp_planner.hpp, inline there so the hot sort comparisons stay inlined) of a
// scored grasp; Python ranks with the same function (taskwrench._core.rank_key).
using taskwrench::RankKey;
using taskwrench::rank_key;

inline RankKey rank_key(Objective o, const GraspResult& r) {
  return rank_key(o, r.q, r.k_m, r.epsilon, r.volume, r.robust_q, r.robust_q_p10, r.robust_fc,
                  r.robust_epsilon);
}

// Whether (a, ia) ranks strictly before (b, ib).
inline bool ranks_before(const RankKey& a, std::size_t ia, const RankKey& b, std::size_t ib) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return a[i] > b[i];
  return ia < ib;
}

// Certified bounds on a grasp's metrics without its hull. The UGWS (the hull of the origin and
// the primitive wrenches p_j, scaled space) lies in every half-space {y : d . y <= h(d)} with
// h(d) = max(0, max_j d . p_j), so for unit directions d:
//   gauge(x) >= max_d (d . S x) / h(d)     (x = -w physical, S = diag(1, 1, 1, 1/rho, ...)),
//   Q(k) <= share of those lower bounds <= k,  k_m >= their maximum,  epsilon <= min_d h(d).
// Safety margins: the planner's hulls are joggled (Qhull's QJ moves each coordinate by up to
// ~4e-11 relative by default, x10 per repeated precision error), so h gets + 1e-6 * max|p_j|,
// which covers the joggle up to four such escalations; k, k_m and epsilon get a relative 1e-6
// (far above rounding). A point set that needs more joggle than that has metrics that are
// artefacts of the joggle at the 1e-6 level anyway. A grasp whose best possible rank key still
// ranks after the current N-th grasp cannot be in the top N and is not hulled (RankKey order:
// each true component <= its bound implies the true key ranks no earlier than the bound key).
// A grasp's best possible rank key for an objective: rank_key of (Q upper, k_m lower, epsilon
// upper, volume +inf).
struct Bounds {
  double q = 0.0, k_m = 0.0, epsilon = 0.0;  // Q(k) upper, k_m lower, epsilon upper
  RankKey key(Objective o) const {
    return rank_key(o, q, k_m, epsilon, std::numeric_limits<double>::infinity());
  }
};

class Screen {
 public:
  // Directions: a coarse set for every valid grasp (it orders the grasps, best bound first) and
  // a fine one for the grasps the coarse bound could not rule out. Sizes from measurement on
  // the bundled pencil (bench_plan): 256 coarse directions leave ~12 % of the grasps to the fine
  // bound, 2,048 fine ones ~7 % to Qhull; each bound costs ~0.8 us per direction at L = 5,000.
  static constexpr int kCoarse = 256 - 12, kFine = 2048 - 12;

  // The bounds serve every objective; `epsilon` asks for the tighter (descended) epsilon bound,
  // worth its cost only when some ranked objective puts epsilon first.
  Screen(const Disturbances& task, bool epsilon, double k0, double torque_scale);

  Bounds coarse(const Wrenches& primitives) const { return bound(coarse_, primitives); }
  Bounds fine(const Wrenches& primitives) const { return bound(fine_, primitives); }

 private:
  static double thinnest_support(const Wrenches& dirs, const VectorX& support, const Wrenches& p);
  Bounds bound(const Wrenches& dirs, const Wrenches& p) const;

  const Disturbances& task_;
  bool epsilon_;
  double k0_, rho_;
  Wrenches coarse_, fine_;
};

// The objective's value of a result (taskwrench::objective_score).
inline double objective_score(Objective o, const GraspResult& r) {
  return taskwrench::objective_score(o, r.q, r.k_m, r.epsilon, r.volume, r.robust_q,
                                     r.robust_q_p10, r.robust_fc, r.robust_epsilon);
}

}  // namespace taskwrench::detail
