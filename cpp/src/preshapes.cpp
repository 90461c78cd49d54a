// The default preshape rule (preshapes.hpp). The grid follows numpy's linspace and clip
// arithmetic operation for operation: the Python package computed this grid before it moved
// here, and plans made then must come out the same.
#include <taskwrench/preshapes.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <utility>

#include "check.hpp"
#include "seeded_rng.hpp"

namespace taskwrench {

using detail::fail;

void PreshapeOptions::validate() const {
  for (const auto& [name, n] : {std::pair{"n_free", n_free}, std::pair{"n_thumb", n_thumb},
                                std::pair{"n_synergy", n_synergy},
                                std::pair{"n_preshapes", n_preshapes}})
    if (n < 1) fail(name, ": expected an integer >= 1, got ", n);
  for (const auto& [name, r] : {std::pair{"synergy_range", synergy_range},
                                std::pair{"thumb_fractions", thumb_fractions}})
    if (!(std::isfinite(r[0]) && std::isfinite(r[1]) && r[0] <= r[1]))
      fail(name, ": expected finite (lo, hi) with lo <= hi, got (", r[0], ", ", r[1], ")");
  if (thumb_values) {
    if (thumb_values->empty())
      fail("thumb_values: expected at least one value (rad or m), got none");
    for (std::size_t i = 0; i < thumb_values->size(); ++i)
      if (!std::isfinite((*thumb_values)[i]))
        fail("thumb_values[", i, "]: expected a finite value (rad or m), got ", (*thumb_values)[i]);
  }
}

namespace {

/// numpy.linspace(start, stop, num) (endpoint included), operation for operation.
std::vector<double> linspace(double start, double stop, int num) {
  std::vector<double> y(static_cast<std::size_t>(num));
  const int div = num - 1;
  const double delta = stop - start;
  const double step = div > 0 ? delta / div : 0.0;
  for (int i = 0; i < num; ++i) {
    double v = static_cast<double>(i);
    if (div <= 0) v = v * delta;
    else if (step == 0) v = v / div * delta;  // numpy's branch for denormal steps
    else v = v * step;
    y[static_cast<std::size_t>(i)] = v + start;
  }
  if (num > 1) y.back() = stop;
  return y;
}

/// numpy.clip(v, lo, hi) = minimum(maximum(v, lo), hi), with numpy's tie rules.
double clip(double v, double lo, double hi) {
  const double m = v > lo ? v : lo;
  return m < hi ? m : hi;
}

bool closes_thumb(const Finger& f, const std::set<int>& thumb) {
  for (int d : thumb)
    if (d < f.closing.size() && f.closing[d] != 0) return true;
  return false;
}

/// Closing rates of the fingers other than the thumb's own, thumb DOFs included: a parallel
/// gripper's jaw closes the DOF that also carries the thumb's pad.
VectorX jaw_rates(const HandModel& hand) {
  VectorX rate = VectorX::Zero(hand.n_dofs());
  for (const Finger& f : hand.fingers)
    if (f.tip_link != hand.thumb.tip_link && f.closing.size() == hand.n_dofs()) rate += f.closing;
  return rate;
}

/// One axis of the grid: a DOF and its values.
using Axis = std::pair<int, std::vector<double>>;

std::vector<Axis> grid_axes(const HandModel& hand, const PreshapeOptions& o) {
  const VectorX lo = hand.lower_limits(), hi = hand.upper_limits();
  std::vector<Axis> axes;
  for (int i : free_dofs(hand)) axes.emplace_back(i, linspace(lo[i], hi[i], o.n_free));
  const std::vector<double> fractions =
      linspace(o.thumb_fractions[0], o.thumb_fractions[1], o.n_thumb);
  const VectorX jaws = jaw_rates(hand);
  for (int i : thumb_dofs(hand)) {
    // A thumb DOF another finger closes (the gripper's one motor) is no preset: the jaw
    // closes it from open, the wrist following the thumb's pad.
    if (jaws[i] != 0) continue;
    std::vector<double> values;
    if (o.thumb_values)
      for (double v : *o.thumb_values) values.push_back(clip(v, lo[i], hi[i]));
    else
      for (double f : fractions) values.push_back(lo[i] + (hi[i] - lo[i]) * f);
    axes.emplace_back(i, std::move(values));
  }
  return axes;
}

std::size_t saturating_product(const std::vector<std::size_t>& sizes) {
  std::size_t out = 1;
  for (std::size_t s : sizes) {
    if (s != 0 && out > std::numeric_limits<std::size_t>::max() / s)
      return std::numeric_limits<std::size_t>::max();
    out *= s;
  }
  return out;
}

int synergy_dims(const HandModel& hand) {
  return static_cast<int>(std::min<Eigen::Index>(2, hand.synergies.basis.rows()));
}

MatrixXr synergy_grid(const HandModel& hand, const PreshapeOptions& o) {
  const std::vector<double> values = linspace(o.synergy_range[0], o.synergy_range[1], o.n_synergy);
  const int dims = synergy_dims(hand);
  std::vector<VectorX> rows;
  VectorX c = VectorX::Zero(hand.synergies.basis.rows());
  std::vector<std::size_t> at(static_cast<std::size_t>(dims), 0);
  while (true) {  // the product grid, the last coefficient fastest
    for (int d = 0; d < dims; ++d) c[d] = values[at[static_cast<std::size_t>(d)]];
    rows.push_back(synergy_posture(hand, c));
    std::size_t d = at.size();
    while (d > 0 && ++at[d - 1] == values.size()) at[--d] = 0;
    if (d == 0) break;
  }
  if (rows.size() > 1) {  // numpy.unique(rows, axis=0): sorted, duplicates dropped
    auto less = [](const VectorX& a, const VectorX& b) {
      return std::lexicographical_compare(a.data(), a.data() + a.size(), b.data(),
                                          b.data() + b.size());
    };
    std::sort(rows.begin(), rows.end(), less);
    auto same = [](const VectorX& a, const VectorX& b) { return (a.array() == b.array()).all(); };
    rows.erase(std::unique(rows.begin(), rows.end(), same), rows.end());
  }
  MatrixXr out(static_cast<Eigen::Index>(rows.size()), hand.n_dofs());
  for (std::size_t r = 0; r < rows.size(); ++r)
    out.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
  return out;
}

/// The posture every grid row starts from (the DOFs that are no axis keep it).
VectorX base_posture(const HandModel& hand) {
  const VectorX lo = hand.lower_limits(), hi = hand.upper_limits();
  const VectorX rate = finger_closing_rates(hand);
  const VectorX jaws = jaw_rates(hand);
  const std::vector<int> below = dofs_below_palm(hand);
  VectorX base(hand.n_dofs());
  for (int i = 0; i < hand.n_dofs(); ++i) {
    const double r = rate[i] != 0 ? rate[i] : jaws[i];
    double v = r < 0 ? hi[i] : lo[i];  // open: against the closing direction
    // DOFs above the palm (a wrist, an arm) only move the palm: as near 0 as the limits allow.
    if (!std::binary_search(below.begin(), below.end(), i)) v = clip(0.0, lo[i], hi[i]);
    base[i] = std::isfinite(v) ? v : 0.0;
  }
  return base;
}

/// numpy's min / max of an axis (NaN propagates).
std::pair<double, double> range_of(const std::vector<double>& v) {
  double lo = v.front(), hi = v.front();
  for (double x : v) {
    if (std::isnan(x) || std::isnan(lo)) lo = hi = std::numeric_limits<double>::quiet_NaN();
    else lo = std::min(lo, x), hi = std::max(hi, x);
  }
  return {lo, hi};
}

std::vector<unsigned> first_primes(int count) {
  std::vector<unsigned> primes;
  for (unsigned c = 2; static_cast<int>(primes.size()) < count; ++c) {
    bool prime = true;
    for (unsigned p : primes) {
      if (p * p > c) break;
      if (c % p == 0) { prime = false; break; }
    }
    if (prime) primes.push_back(c);
  }
  return primes;
}

}  // namespace

std::vector<int> thumb_dofs(const HandModel& hand) {
  std::vector<int> dofs;
  for (int j : hand.thumb.joints)
    if (hand.joints[static_cast<std::size_t>(j)].dof >= 0)
      dofs.push_back(hand.joints[static_cast<std::size_t>(j)].dof);
  return dofs;
}

std::vector<int> dofs_below_palm(const HandModel& hand) {
  std::set<int> dofs;
  if (hand.palm_link < 0) return {};
  for (const Joint& j : hand.joints) {
    if (j.child_link == hand.palm_link) continue;
    int link = j.child_link;
    auto parent_joint = [&](int l) { return hand.links[static_cast<std::size_t>(l)].parent_joint; };
    while (link != hand.palm_link && parent_joint(link) >= 0)
      link = hand.joints[static_cast<std::size_t>(parent_joint(link))].parent_link;
    if (link != hand.palm_link) continue;
    const int dof = j.dof >= 0 ? j.dof
                    : j.mimic_joint >= 0 ? hand.joints[static_cast<std::size_t>(j.mimic_joint)].dof
                                         : -1;
    if (dof >= 0) dofs.insert(dof);
  }
  return {dofs.begin(), dofs.end()};
}

std::vector<int> free_dofs(const HandModel& hand) {
  const std::vector<int> thumb_list = thumb_dofs(hand);
  const std::set<int> thumb(thumb_list.begin(), thumb_list.end());
  std::set<int> closed;
  for (const Finger& f : hand.fingers) {
    if (closes_thumb(f, thumb)) continue;
    for (Eigen::Index d = 0; d < f.closing.size(); ++d)
      if (f.closing[d] != 0) closed.insert(static_cast<int>(d));
  }
  const std::vector<int> below = dofs_below_palm(hand);
  std::vector<int> out;
  for (int i : below)
    if (!closed.count(i) && !thumb.count(i)) out.push_back(i);
  return out;
}

VectorX finger_closing_rates(const HandModel& hand) {
  const std::vector<int> thumb_list = thumb_dofs(hand);
  const std::set<int> thumb(thumb_list.begin(), thumb_list.end());
  VectorX rate = VectorX::Zero(hand.n_dofs());
  for (const Finger& f : hand.fingers)
    if (!closes_thumb(f, thumb)) rate += f.closing;
  return rate;
}

std::size_t preshape_grid_size(const HandModel& hand, const PreshapeOptions& options) {
  options.validate();
  if (hand.synergies.basis.rows() > 0)
    return saturating_product(std::vector<std::size_t>(
        static_cast<std::size_t>(synergy_dims(hand)), static_cast<std::size_t>(options.n_synergy)));
  std::vector<std::size_t> sizes;
  for (const Axis& a : grid_axes(hand, options)) sizes.push_back(a.second.size());
  return saturating_product(sizes);
}

MatrixXr default_preshapes(const HandModel& hand, const PreshapeOptions& options) {
  options.validate();
  if (hand.synergies.basis.rows() > 0) return synergy_grid(hand, options);
  const std::vector<Axis> axes = grid_axes(hand, options);
  const VectorX base = base_posture(hand);
  const std::size_t grid = preshape_grid_size(hand, options);
  if (grid <= static_cast<std::size_t>(options.n_preshapes)) {
    MatrixXr out(static_cast<Eigen::Index>(grid), hand.n_dofs());
    std::vector<std::size_t> at(axes.size(), 0);
    for (std::size_t r = 0; r < grid; ++r) {  // itertools.product: the last axis fastest
      VectorX q = base;
      for (std::size_t a = 0; a < axes.size(); ++a) q[axes[a].first] = axes[a].second[at[a]];
      out.row(static_cast<Eigen::Index>(r)) = q.transpose();
      for (std::size_t a = axes.size(); a-- > 0;) {
        if (++at[a] < axes[a].second.size()) break;
        at[a] = 0;
      }
    }
    return out;
  }
  const auto n = static_cast<std::size_t>(options.n_preshapes);
  const PreshapeBox box = preshape_box(hand, options);
  const MatrixXr unit = scrambled_halton(n, static_cast<int>(box.dofs.size()), options.seed);
  MatrixXr out = box.base.transpose().replicate(static_cast<Eigen::Index>(n), 1);
  for (std::size_t k = 0; k < box.dofs.size(); ++k) {
    const auto a = static_cast<Eigen::Index>(k);
    for (std::size_t r = 0; r < n; ++r)
      out(static_cast<Eigen::Index>(r), box.dofs[k]) =
          box.lower[a] + unit(static_cast<Eigen::Index>(r), a) * (box.upper[a] - box.lower[a]);
  }
  return out;
}

PreshapeBox preshape_box(const HandModel& hand, const PreshapeOptions& options) {
  options.validate();
  const std::vector<Axis> axes = grid_axes(hand, options);
  PreshapeBox box;
  box.lower.resize(static_cast<Eigen::Index>(axes.size()));
  box.upper.resize(static_cast<Eigen::Index>(axes.size()));
  for (std::size_t k = 0; k < axes.size(); ++k) {
    box.dofs.push_back(axes[k].first);
    const auto [lo, hi] = range_of(axes[k].second);
    box.lower[static_cast<Eigen::Index>(k)] = lo;
    box.upper[static_cast<Eigen::Index>(k)] = hi;
  }
  box.base = base_posture(hand);
  return box;
}

MatrixXr scrambled_halton(std::size_t n, int dims, std::uint64_t seed) {
  if (dims < 1) fail("dims: expected an integer >= 1, got ", dims);
  constexpr double kBelowOne = 1.0 - 0x1.0p-53;  // the largest double below 1
  const std::vector<unsigned> bases = first_primes(dims);
  detail::SplitMix64 rng(seed);
  MatrixXr out(static_cast<Eigen::Index>(n), dims);
  for (int j = 0; j < dims; ++j) {
    const unsigned b = bases[static_cast<std::size_t>(j)];
    // Digit positions until b^positions >= 2^53: finer digits vanish in a double.
    int positions = 0;
    for (double scale = 1.0; scale < 0x1.0p53; scale *= b) ++positions;
    std::vector<std::vector<unsigned>> perm(static_cast<std::size_t>(positions));
    for (auto& p : perm) {
      p.resize(b);
      std::iota(p.begin(), p.end(), 0u);
      // Fisher-Yates; the modulo's bias is below 2^-56 for any base used here.
      for (unsigned m = b - 1; m > 0; --m) std::swap(p[m], p[rng.next() % (m + 1)]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      unsigned digits[64];
      std::size_t rest = i;
      for (int p = 0; p < positions; ++p) {
        digits[p] = static_cast<unsigned>(rest % b);
        rest /= b;
      }
      double x = 0.0;  // Horner from the finest digit: every partial sum stays below 1
      for (int p = positions - 1; p >= 0; --p)
        x = (x + perm[static_cast<std::size_t>(p)][digits[p]]) / b;
      out(static_cast<Eigen::Index>(i), j) = std::min(x, kBelowOne);
    }
  }
  return out;
}

}  // namespace taskwrench
