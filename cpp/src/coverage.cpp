#include <taskwrench/coverage.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <vector>

#include "check.hpp"
#include "gauge_kernel.hpp"

namespace taskwrench {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

void Disturbances::Free::operator()(double* p) const { std::free(p); }

Disturbances::Disturbances(const Eigen::Ref<const Wrenches>& wrenches,
                           const Eigen::Ref<const VectorX>& weights) {
  const Eigen::Index count = wrenches.rows();
  if (count < 1) detail::fail("disturbances: expected shape (L >= 1, 6), got an empty set");
  detail::require_finite(wrenches, "disturbances");
  if (weights.size() != 0) {
    if (weights.size() != count)
      detail::fail("weights: expected shape (", count, ",) to match disturbances, got (",
                   weights.size(), ",)");
    detail::require_finite(weights, "weights");
    for (Eigen::Index i = 0; i < count; ++i)
      if (weights[i] < 0.0) detail::fail("weights: expected values >= 0, got ", weights[i], " at ", i);
    if (!(weights.sum() > 0.0)) detail::fail("weights: expected a positive sum, got ", weights.sum());
  }
  wrenches_ = wrenches;
  weights_ = weights;
  // Coverage depends only on the weights' ratios; weights whose sum overflows (1e308 each) or
  // sinks into subnormals are divided by their largest, so every sum of them stays exact enough.
  if (weights.size() != 0) {
    const double sum = weights.sum();
    if (!std::isfinite(sum) || sum < 1e-290) weights_ = weights / weights.maxCoeff();
  }
  max_force_norm_ = wrenches_.leftCols<3>().rowwise().norm().maxCoeff();

  padded_ = (count + detail::kGaugeBlock - 1) / detail::kGaugeBlock * detail::kGaugeBlock;
  const std::size_t bytes = sizeof(double) * 6 * static_cast<std::size_t>(padded_);
  soa_.reset(static_cast<double*>(std::aligned_alloc(64, (bytes + 63) / 64 * 64)));
  if (!soa_) throw std::bad_alloc();
  std::fill(soa_.get(), soa_.get() + 6 * padded_, 0.0);
  for (int c = 0; c < 6; ++c)
    for (Eigen::Index i = 0; i < count; ++i) soa_[c * padded_ + i] = -wrenches_(i, c);
}

void gauge(const GraspWrenchSpace& gws, const Disturbances& d, double* out) {
  const GaugeTable& table = gws.gauge_table();
  const Eigen::Index count = d.size();
  const Eigen::Index padded = d.padded_size();
  const double* x[6];
  for (int c = 0; c < 6; ++c) x[c] = d.negated(c);

  // gamma >= 0 always (the origin is in every UGWS), so the running max starts at 0.
  std::vector<double> best(static_cast<std::size_t>(padded), 0.0);
  detail::max_dot(x, padded, table.over_offset.data(), table.over_offset.rows(), best.data());

  const bool through_origin = table.through_origin.rows() > 0;
  const bool off_span = table.off_span.rows() > 0;
  if (through_origin || off_span) {
    std::vector<double> beyond;
    if (through_origin) {
      beyond.assign(static_cast<std::size_t>(padded), -kInf);
      detail::max_dot(x, padded, table.through_origin.data(), table.through_origin.rows(),
                      beyond.data());
    }
    for (Eigen::Index i = 0; i < count; ++i) {
      Wrench xi;
      for (int c = 0; c < 6; ++c) xi[c] = x[c][i];
      const double size = xi.cwiseProduct(table.scale).norm();  // |-w| in the scaled space
      const double slack = tol::kSpan * size;
      if ((through_origin && beyond[i] > slack) ||
          (off_span && (table.off_span * xi).norm() > slack))
        best[i] = kInf;
    }
  }
  std::copy(best.begin(), best.begin() + count, out);
}

VectorX gauge(const GraspWrenchSpace& gws, const Disturbances& d) {
  VectorX out(d.size());
  gauge(gws, d, out.data());
  return out;
}

CoverageCurve::CoverageCurve(const VectorX& gauges, const VectorX& weights) {
  const Eigen::Index count = gauges.size();
  sorted_.resize(count);
  cumulative_.resize(count);
  if (weights.size() == 0) {
    // Unweighted, the k-th smallest gauge covers (k + 1) / L whichever of equal gauges comes
    // first, so the values alone are sorted: no index permutation, no indirect compares.
    std::copy(gauges.data(), gauges.data() + count, sorted_.data());
    std::sort(sorted_.data(), sorted_.data() + count);
    const double total = static_cast<double>(count);
    double running = 0.0;
    for (Eigen::Index k = 0; k < count; ++k) {
      running += 1.0;
      cumulative_[k] = running / total;
    }
    return;
  }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return gauges[a] < gauges[b]; });
  const double total = weights.sum();
  double running = 0.0;
  for (Eigen::Index k = 0; k < count; ++k) {
    const Eigen::Index i = order[static_cast<std::size_t>(k)];
    sorted_[k] = gauges[i];
    running += weights[i];
    cumulative_[k] = running / total;
  }
}

CoverageCurve::CoverageCurve(const GraspWrenchSpace& gws, const Disturbances& d)
    : CoverageCurve(gauge(gws, d), d.weights()) {}

double CoverageCurve::coverage(double k) const {
  check_scale(k);
  const double* begin = sorted_.data();
  const double* end = begin + sorted_.size();
  const Eigen::Index covered = std::upper_bound(begin, end, k) - begin;  // gamma <= k
  return covered == 0 ? 0.0 : std::min(1.0, cumulative_[covered - 1]);
}

VectorX CoverageCurve::coverage(const VectorX& ks) const {
  VectorX q(ks.size());
  for (Eigen::Index i = 0; i < ks.size(); ++i) q[i] = coverage(ks[i]);
  return q;
}

double coverage(const GraspWrenchSpace& gws, const Disturbances& d, double k) {
  check_scale(k);
  return CoverageCurve(gws, d).coverage(k);
}

double select_k(const Disturbances& d, double f_max) {
  detail::require_positive(f_max, "f_max");
  return std::min(d.max_force_norm(), f_max);
}

void check_scale(double k, const char* name) { detail::require_positive(k, name); }

}  // namespace taskwrench
