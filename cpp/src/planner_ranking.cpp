#include "planner_ranking.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "gauge_kernel.hpp"
#include "seeded_rng.hpp"
#include "tolerances.hpp"

namespace taskwrench::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The 12 signed axes and then `random` directions uniform on the 5-sphere (Gaussian, Box-Muller),
// seeded: every platform draws the same directions.
Wrenches screen_directions(int random, std::uint64_t seed) {
  Wrenches d = Wrenches::Zero(12 + random, 6);
  for (int i = 0; i < 6; ++i) {
    d(2 * i, i) = 1.0;
    d(2 * i + 1, i) = -1.0;
  }
  SplitMix64 rng(seed);
  for (int r = 12; r < d.rows(); ++r) {
    for (int c = 0; c < 6; c += 2) {
      const double radius = std::sqrt(-2.0 * std::log(rng.uniform_open()));
      const double angle = 2.0 * M_PI * rng.uniform_open();
      d(r, c) = radius * std::cos(angle);
      d(r, c + 1) = radius * std::sin(angle);
    }
    d.row(r).normalize();
  }
  return d;
}

}  // namespace

Screen::Screen(const Disturbances& task, bool epsilon, double k0, double torque_scale)
    : task_(task), epsilon_(epsilon), k0_(k0), rho_(torque_scale),
      coarse_(screen_directions(kCoarse, 1)), fine_(screen_directions(kFine, 2)) {}

// min over unit d of h(d) is epsilon itself (the inscribed radius about the origin), so any d
// bounds it from above and a local descent from the best sampled direction (and the principal
// axes of the primitives, where a flat UGWS is thin) tightens the bound. Projected subgradient
// steps on the active support point, halving the step when h does not decrease.
double Screen::thinnest_support(const Wrenches& dirs, const VectorX& support,
                                const Wrenches& p) {
  auto h = [&](const Wrench& d) { return std::max(0.0, (p * d).maxCoeff()); };
  Eigen::Index best_row;
  double best = support.minCoeff(&best_row);
  Wrench d = dirs.row(best_row).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> axes(p.transpose() * p);
  for (int k = 0; k < 6; ++k)
    for (const double sign : {1.0, -1.0}) {
      const Wrench a = sign * axes.eigenvectors().col(k);
      const double ha = h(a);
      if (ha < best) best = ha, d = a;
    }
  double step = 0.5;
  for (int it = 0; it < 40 && best > 0.0 && step > tol::kScreenMinStep; ++it) {
    Eigen::Index j;
    (p * d).maxCoeff(&j);
    const Wrench pj = p.row(j).transpose();
    Wrench next = d - step * (pj - d.dot(pj) * d) / std::max(pj.norm(), tol::kTinyNorm);
    next.normalize();
    const double hn = h(next);
    if (hn < best) {
      best = hn;
      d = next;
    } else {
      step *= 0.5;
    }
  }
  return best;
}

Bounds Screen::bound(const Wrenches& dirs, const Wrenches& p) const {
  const Eigen::Index m = dirs.rows();
  const VectorX support = (dirs * p.transpose()).rowwise().maxCoeff().cwiseMax(0.0);
  const double pad = tol::kScreenSupportPad * p.cwiseAbs().maxCoeff();
  // Rows S d / h(d): the gauge-kernel layout of an outer polytope in physical units.
  Wrenches rows(m, 6);
  double eps_ub = kInf;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double h = support[i] + pad;
    eps_ub = std::min(eps_ub, h);
    for (int c = 0; c < 6; ++c) rows(i, c) = dirs(i, c) * (c < 3 ? 1.0 : 1.0 / rho_) / h;
  }
  if (epsilon_) eps_ub = std::min(eps_ub, thinnest_support(dirs, support, p) + pad);
  const Eigen::Index padded = task_.padded_size();
  thread_local std::vector<double> lower;
  lower.assign(static_cast<std::size_t>(padded), 0.0);
  const double* x[6];
  for (int c = 0; c < 6; ++c) x[c] = task_.negated(c);
  detail::max_dot(x, padded, rows.data(), m, lower.data());

  const Eigen::Index count = task_.size();
  const double k_cut = k0_ * (1.0 + tol::kScreenRelative);
  const VectorX& w = task_.weights();
  double km = 0.0, covered = 0.0;
  for (Eigen::Index i = 0; i < count; ++i) {
    const double g = lower[static_cast<std::size_t>(i)];
    km = std::max(km, g);
    if (g <= k_cut) covered += w.size() ? w[i] : 1.0;
  }
  // Unweighted, Q is (count covered) / L exactly as CoverageCurve computes it, so the bound
  // compares exactly; weighted sums are summed in another order, hence the margin.
  const double q_up = w.size() ? std::min(1.0, covered / w.sum() + tol::kScreenWeightedQ)
                               : covered / static_cast<double>(count);
  return {q_up, km * (1.0 - tol::kScreenRelative), eps_ub * (1.0 + tol::kScreenRelative)};
}

}  // namespace taskwrench::detail
