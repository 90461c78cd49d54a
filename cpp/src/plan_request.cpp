// The planning request: its defaults, its one check, and the scales a search reports Q at.
#include <taskwrench/grasp_planner.hpp>

#include <algorithm>
#include <cmath>
#include <taskwrench/errors.hpp>

#include "check.hpp"

namespace taskwrench {

const char* objective_name(Objective objective) {
  switch (objective) {
    case Objective::Coverage: return "coverage";
    case Objective::Epsilon: return "epsilon";
    case Objective::Volume: return "volume";
    case Objective::Km: return "km";
    case Objective::RobustQ: return "robust_q";
    case Objective::RobustQP10: return "robust_q_p10";
    case Objective::RobustFc: return "robust_fc";
    case Objective::RobustEpsilon: return "robust_epsilon";
  }
  return "coverage";
}

std::string objective_names() {
  std::string out;
  for (Objective o : kObjectives) out += (out.empty() ? "" : ", ") + std::string(objective_name(o));
  return out;
}

Objective parse_objective(const std::string& name) {
  for (Objective o : kObjectives)
    if (name == objective_name(o)) return o;
  if (name == "k_m") return Objective::Km;
  detail::fail("objective: expected one of ", objective_names(), ", got '", name, "'");
}

std::vector<double> PlanRequest::default_pitches() {
  // Degrees times pi/180, the way numpy.deg2rad computes them, so the values are the ones the
  // Python layer used before it read them from here.
  constexpr double kRadPerDeg = M_PI / 180.0;
  return {-30.0 * kRadPerDeg, -15.0 * kRadPerDeg, 0.0 * kRadPerDeg, 15.0 * kRadPerDeg,
          30.0 * kRadPerDeg};
}

void PlanRequest::validate() const {
  if (k) detail::require_positive(*k, "k");
  detail::require_positive(f_max, "f_max");
  for (double v : ks)
    if (!(std::isfinite(v) && v > 0.0))
      detail::fail("ks: expected finite scales > 0 (N), got ", v);
  detail::require_positive(site_spacing, "site_spacing");
  if (pitches.empty()) detail::fail("pitches: expected at least one pitch, got none");
  for (double p : pitches)
    if (!std::isfinite(p)) detail::fail("pitches: expected finite angles (rad), got ", p);
  for (std::size_t i = 0; i < preshapes.size(); ++i) {
    if (preshapes[i].size() != preshapes.front().size())
      detail::fail("preshapes[", i, "]: expected ", preshapes.front().size(),
                   " values like preshapes[0], got ", preshapes[i].size());
    detail::require_finite(preshapes[i], "preshapes");
  }
  detail::require_positive(friction, "friction");
  if (cone_edges < 3) detail::fail("cone_edges: expected an integer >= 3, got ", cone_edges);
  detail::require_positive(max_penetration, "max_penetration");
  detail::require_positive(contact_distance, "contact_distance");
  detail::require_positive(closing_tolerance, "closing_tolerance");
  for (std::size_t i = 0; i < objectives.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (objectives[i] == objectives[j])
        detail::fail("objectives: expected distinct objectives, got '", objective_name(objectives[i]),
                     "' at positions ", j, " and ", i);
  if (threads < 0) detail::fail("threads: expected an integer >= 0 (0: every core), got ", threads);
  if (robust_samples < 0)
    detail::fail("robust_samples: expected an integer >= 0 (0: robust ranking off), got ",
                 robust_samples);
  if (!(std::isfinite(robust_position) && robust_position >= 0.0))
    detail::fail("robust_position: expected a finite distance >= 0 (m), got ", robust_position);
  if (!(std::isfinite(robust_angle) && robust_angle >= 0.0 && robust_angle <= M_PI))
    detail::fail("robust_angle: expected an angle in [0, pi] (rad), got ", robust_angle);
  if (!(robust_quantile >= 0.0 && robust_quantile <= 1.0))
    detail::fail("robust_quantile: expected a value in [0, 1], got ", robust_quantile);
  if (robust_pool < 1) detail::fail("robust_pool: expected an integer >= 1, got ", robust_pool);
  if (robust_samples == 0)
    for (Objective o : ranked_objectives())
      if (is_robust(o))
        detail::fail(o == objective ? "objective" : "objectives", ": '", objective_name(o),
                     "' ranks by re-closing on perturbed poses: expected robust_samples > 0, "
                     "got 0");
}

std::vector<Objective> PlanRequest::ranked_objectives() const {
  std::vector<Objective> out{objective};
  for (Objective o : objectives)
    if (o != objective) out.push_back(o);
  return out;
}

PlanScales resolve_scales(const PlanRequest& request, const Disturbances& task) {
  request.validate();
  PlanScales out;
  out.k = request.k ? *request.k : select_k(task, request.f_max);
  if (!(out.k > 0.0))
    detail::fail("k: the task's largest force is 0, so k0 = 0 (eq. 10); give k > 0 explicitly, "
                 "got k = ", out.k);
  if (request.ks.empty()) {
    // 40 scales from k/20 to 3 k, computed as numpy.linspace computes them (i * step + start,
    // the last one exactly the stop).
    constexpr int kCurve = 40;
    const double start = out.k / 20.0, stop = 3.0 * out.k;
    const double step = (stop - start) / static_cast<double>(kCurve - 1);
    out.ks.resize(kCurve);
    for (int i = 0; i < kCurve - 1; ++i) {
      const double offset = static_cast<double>(i) * step;
      out.ks[static_cast<std::size_t>(i)] = offset + start;
    }
    out.ks.back() = stop;
  } else {
    out.ks = request.ks;
    std::sort(out.ks.begin(), out.ks.end());
  }
  return out;
}

std::vector<VectorX> resolve_preshapes(const HandModel& hand, const PlanRequest& request) {
  if (!request.preshapes.empty()) return request.preshapes;
  PreshapeOptions options;
  options.seed = request.seed;
  const MatrixXr rows = default_preshapes(hand, options);
  std::vector<VectorX> out;
  for (Eigen::Index r = 0; r < rows.rows(); ++r) out.push_back(rows.row(r).transpose());
  return out;
}

}  // namespace taskwrench
