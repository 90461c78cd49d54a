#include <taskwrench/batch.hpp>

#include <algorithm>
#include <string>
#include <thread>

#include <taskwrench/errors.hpp>

#include "check.hpp"
#include "parallel.hpp"

namespace taskwrench {

int resolve_threads(int threads) {
  if (threads < 0) detail::fail("threads: expected an integer >= 0 (0 = all cores), got ", threads);
  if (threads == 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, threads);
}

BatchResult evaluate_grasps(const std::vector<ContactSet>& contact_sets,
                            const Disturbances& disturbances, const BatchOptions& options,
                            Progress* progress) {
  if (contact_sets.empty()) detail::fail("contact_sets: expected at least one contact set, got 0");
  if (options.ks.empty()) detail::fail("k: expected at least one scale, got none");
  for (double k : options.ks) check_scale(k);

  GwsOptions gws_options = options.gws;
  if (!gws_options.torque_scale) {
    double rho = 0.0;
    for (const ContactSet& set : contact_sets)
      rho = std::max(rho, default_torque_scale(set, gws_options.center));
    gws_options.torque_scale = rho;
  }

  const std::size_t count = contact_sets.size();
  const Eigen::Index nk = static_cast<Eigen::Index>(options.ks.size());
  BatchResult result;
  result.coverage.resize(static_cast<Eigen::Index>(count), nk);
  result.epsilon.resize(static_cast<Eigen::Index>(count));
  result.volume.resize(static_cast<Eigen::Index>(count));
  result.k_m.resize(static_cast<Eigen::Index>(count));
  result.force_closure.assign(count, 0);
  result.rank.resize(static_cast<Eigen::Index>(count));
  result.facets.resize(static_cast<Eigen::Index>(count));
  result.torque_scale = *gws_options.torque_scale;
  result.threads = std::max(1, std::min<int>(resolve_threads(options.threads),
                                             static_cast<int>(count)));
  const VectorX ks = Eigen::Map<const VectorX>(options.ks.data(), nk);

  detail::parallel_for(count, result.threads, progress, [&](int, std::size_t item) {
    const Eigen::Index g = static_cast<Eigen::Index>(item);
    try {
      const GraspWrenchSpace gws(contact_sets[item], gws_options);
      const CoverageCurve curve(gws, disturbances);
      result.coverage.row(g) = curve.coverage(ks).transpose();
      result.epsilon[g] = gws.epsilon();
      result.volume[g] = gws.volume();
      result.k_m[g] = curve.k_m();
      result.force_closure[item] = gws.force_closure();
      result.rank[g] = gws.rank();
      result.facets[g] = static_cast<int>(gws.facet_count());
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("contact_sets[" + std::to_string(item) + "]: " + e.what());
    } catch (const QhullError& e) {
      throw QhullError("contact_sets[" + std::to_string(item) + "]: " + e.what());
    }
  });
  if (progress && progress->cancel.load()) throw Cancelled("evaluate_grasps: cancelled");
  return result;
}

}  // namespace taskwrench
