// Task coverage (paper eqs. 8-10): the gauge of a batch of disturbances, Q(k), the Q-k curve, k_m.
#pragma once

#include <memory>
#include <taskwrench/grasp_wrench_space.hpp>
#include <taskwrench/types.hpp>

namespace taskwrench {

/// A task's disturbance wrenches, laid out once for the hot kernel and reused for every grasp.
/// A disturbance is the wrench the environment applies to the object (DESIGN.md), physical units
/// ([N, N, N, N*m, N*m, N*m]) about the task's reference point; a grasp covers w at scale k when
/// -w is in k * UGWS.
class Disturbances {
 public:
  /// wrenches: (L, 6), L >= 1, finite. weights: empty (every sample counts 1) or (L,), finite,
  /// >= 0, with a positive sum. Throws InvalidArgument otherwise.
  explicit Disturbances(const Eigen::Ref<const Wrenches>& wrenches,
                        const Eigen::Ref<const VectorX>& weights = VectorX());

  Eigen::Index size() const { return wrenches_.rows(); }
  /// The wrenches as given, (L, 6).
  const Wrenches& wrenches() const { return wrenches_; }
  /// Sample weights; empty when unweighted.
  const VectorX& weights() const { return weights_; }
  /// max_i ||f_i||, the task side of eq. 10.
  double max_force_norm() const { return max_force_norm_; }

  /// Structure-of-arrays copy of -w: component c (0..5) of sample i is at negated(c)[i].
  /// Each component holds padded_size() >= size() values (padding is 0), 64-byte aligned.
  const double* negated(int component) const { return soa_.get() + component * padded_; }
  Eigen::Index padded_size() const { return padded_; }

 private:
  struct Free {
    void operator()(double* p) const;
  };
  Wrenches wrenches_;
  VectorX weights_;
  double max_force_norm_ = 0.0;
  Eigen::Index padded_ = 0;
  std::unique_ptr<double[], Free> soa_;
};

/// gamma(w) = min { k >= 0 : -w in k * UGWS } per disturbance, +inf where no k works.
/// out must hold disturbances.size() values.
void gauge(const GraspWrenchSpace& gws, const Disturbances& disturbances, double* out);
VectorX gauge(const GraspWrenchSpace& gws, const Disturbances& disturbances);

/// The empirical (weighted) distribution of the gauge: Q(k) for every k from one pass (eq. 9).
class CoverageCurve {
 public:
  /// gauges: (L,) values >= 0 or +inf. weights: empty or (L,) (already validated).
  CoverageCurve(const VectorX& gauges, const VectorX& weights);
  CoverageCurve(const GraspWrenchSpace& gws, const Disturbances& disturbances);

  /// Q(k): the weighted fraction of disturbances with gamma <= k. k must be finite and > 0.
  double coverage(double k) const;
  /// Q at each k; every k finite and > 0.
  VectorX coverage(const VectorX& ks) const;
  /// k_m = max gamma (eq. 6): the smallest k covering every disturbance, +inf if none does.
  double k_m() const { return sorted_.size() ? sorted_[sorted_.size() - 1] : 0.0; }
  /// The gauges in ascending order.
  const VectorX& sorted_gauges() const { return sorted_; }

 private:
  VectorX sorted_;      // ascending gauges
  VectorX cumulative_;  // cumulative weight fraction at each sorted gauge
};

/// Q(k) of one grasp (eq. 9).
double coverage(const GraspWrenchSpace& gws, const Disturbances& disturbances, double k);

/// k0 = min(max_i ||f_i||, f_max) (eq. 10). f_max must be finite and > 0.
double select_k(const Disturbances& disturbances, double f_max);

/// Throws InvalidArgument unless k is finite and > 0 (name is used in the message).
void check_scale(double k, const char* name = "k");

}  // namespace taskwrench
