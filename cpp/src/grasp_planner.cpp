#include <taskwrench/grasp_planner.hpp>

// Enumeration of the candidates and the threaded search over them. Finger closing lives in
// grasper.cpp, the rank key and the branch-and-bound screen in planner_ranking.cpp, the vertex
// normals and contact patch reduction in planner_contacts.cpp.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <tuple>

#include <taskwrench/errors.hpp>
#include <taskwrench/grasp_wrench_space.hpp>

#include "check.hpp"
#include "grasper.hpp"
#include "parallel.hpp"
#include "planner_contacts.hpp"
#include "planner_ranking.hpp"
#include "seeded_rng.hpp"

namespace taskwrench {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

using detail::Bounds;
using detail::Grasper;
using detail::HandFacts;
using detail::RankKey;
using detail::Screen;
using detail::check_request;
using detail::hand_facts;
using detail::objective_score;
using detail::rank_key;
using detail::ranks_before;

// The quantile p of `values` with linear interpolation between order statistics (numpy's
// default): the value at position p (n - 1) of the sorted values.
double quantile(VectorX values, double p) {
  std::sort(values.data(), values.data() + values.size());
  const double h = p * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<Eigen::Index>(std::floor(h));
  if (lo + 1 >= values.size()) return values[values.size() - 1];
  return values[lo] + (h - static_cast<double>(lo)) * (values[lo + 1] - values[lo]);
}

}  // namespace

std::vector<Eigen::Isometry3d> robust_perturbations(const PlanningObject& object,
                                                    const PlanRequest& request) {
  request.validate();
  // A stream of its own (the seed mixed with a constant), so that robust ranking does not shift
  // any other seeded choice of the search.
  detail::SplitMix64 rng(request.seed ^ 0x5A17E5B0B057ull);
  auto gaussian3 = [&] {
    Vec3 v;
    for (int i = 0; i < 3; ++i)
      v[i] = std::sqrt(-2.0 * std::log(rng.uniform_open())) * std::cos(2.0 * M_PI * rng.uniform_open());
    return v;
  };
  const Vec3 c = object.center();
  std::vector<Eigen::Isometry3d> out;
  for (int n = 0; n < request.robust_samples; ++n) {
    const Vec3 axis = gaussian3().normalized();
    const double angle = request.robust_angle * rng.uniform();
    const Vec3 direction = gaussian3().normalized();
    const double radius = request.robust_position * std::cbrt(rng.uniform());  // uniform in a ball
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    m.translation() = c - m.linear() * c + radius * direction;
    out.push_back(m);
  }
  return out;
}

const char* rejection_name(Rejection r) {
  switch (r) {
    case Rejection::None: return "none";
    case Rejection::HandCollides: return "hand_collides";
    case Rejection::ThumbNoContact: return "thumb_no_contact";
    case Rejection::FewContacts: return "few_contacts";
    case Rejection::GraspType: return "grasp_type";
    case Rejection::BadPlacement: return "bad_placement";
    case Rejection::HullFailed: return "hull_failed";
    case Rejection::Count: break;
  }
  return "unknown";
}

PlanningObject make_planning_object(const TriangleMesh& mesh, const ThumbRegions& regions,
                                    double density) {
  PlanningObject o;
  o.mesh = mesh;
  o.mass = mass_properties(mesh, density);
  o.regions = regions;
  o.vertex_normals = detail::vertex_normals(mesh);
  o.collision = CollisionMesh::make(mesh.vertices, mesh.triangles);
  for (const ThumbRegion& r : regions.regions)
    for (int v : r.vertices)
      if (v < 0 || v >= mesh.vertices.rows())
        detail::fail("regions: vertex ", v, " of region '", r.name, "' is not a vertex of the mesh (",
                     mesh.vertices.rows(), " vertices)");
  return o;
}

std::vector<GraspCandidate> enumerate_candidates(const PlanningObject& object,
                                                 const PlanRequest& request) {
  request.validate();
  const std::size_t preshapes = std::max<std::size_t>(1, request.preshapes.size());
  std::vector<GraspCandidate> out;
  for (const ThumbRegion& region : object.regions.regions) {
    // One site per occupied grid cell: the vertex nearest the cell's centre (ties: lower index).
    std::map<std::tuple<long, long, long>, std::pair<double, int>> cells;
    for (int v : region.vertices) {
      const Vec3 p = object.mesh.vertices.row(v).transpose() / request.site_spacing;
      const std::tuple<long, long, long> key(static_cast<long>(std::floor(p[0])),
                                             static_cast<long>(std::floor(p[1])),
                                             static_cast<long>(std::floor(p[2])));
      const Vec3 centre(std::get<0>(key) + 0.5, std::get<1>(key) + 0.5, std::get<2>(key) + 0.5);
      const double d = (p - centre).norm();
      auto it = cells.find(key);
      if (it == cells.end() || d < it->second.first ||
          (d == it->second.first && v < it->second.second))
        cells[key] = {d, v};
    }
    std::vector<int> sites;
    for (const auto& cell : cells) sites.push_back(cell.second.second);
    std::sort(sites.begin(), sites.end());
    for (int v : sites)
      for (Eigen::Index d = 0; d < region.directions.rows(); ++d)
        for (double pitch : request.pitches)
          for (std::size_t s = 0; s < preshapes; ++s) {
            GraspCandidate c;
            c.vertex = v;
            c.direction = region.directions.row(d).transpose();
            c.pitch = pitch;
            c.preshape = static_cast<int>(s);
            out.push_back(c);
          }
  }
  if (request.max_candidates > 0 && out.size() > request.max_candidates) {
    // Seeded Fisher-Yates (our own, so every platform draws the same subset), order kept.
    std::mt19937_64 rng(request.seed);
    std::vector<std::size_t> index(out.size());
    for (std::size_t i = 0; i < index.size(); ++i) index[i] = i;
    for (std::size_t i = 0; i < request.max_candidates; ++i) {
      const std::size_t j = i + static_cast<std::size_t>(rng() % (index.size() - i));
      std::swap(index[i], index[j]);
    }
    index.resize(request.max_candidates);
    std::sort(index.begin(), index.end());
    std::vector<GraspCandidate> subset;
    for (std::size_t i : index) subset.push_back(out[i]);
    out.swap(subset);
  }
  return out;
}


PlanResult evaluate_candidates(const HandModel& hand, const PlanningObject& object,
                               const Disturbances& task, const PlanRequest& request,
                               const std::vector<GraspCandidate>& candidates,
                               Progress* progress) {
  check_request(hand, request);
  const HandFacts facts = hand_facts(hand, request);
  const std::vector<VectorX> preshapes = resolve_preshapes(hand, request);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const GraspCandidate& c = candidates[i];
    if (c.vertex < 0 || c.vertex >= object.mesh.vertices.rows() || c.preshape < 0 ||
        c.preshape >= static_cast<int>(preshapes.size()) || !std::isfinite(c.pitch) ||
        !c.direction.allFinite())
      detail::fail("candidates[", i, "]: expected a vertex below ", object.mesh.vertices.rows(),
                   ", a preshape below ", preshapes.size(), " and finite pitch and direction");
  }

  const PlanScales scales = resolve_scales(request, task);
  if (progress) progress->total = candidates.size();
  PlanResult result;
  result.candidates = candidates.size();
  result.k = scales.k;
  result.ks = scales.ks;
  result.rejected.assign(static_cast<std::size_t>(Rejection::Count), 0);
  result.torque_scale = object.torque_scale();
  result.seed = request.seed;
  result.threads = std::max(1, std::min<int>(resolve_threads(request.threads),
                                             static_cast<int>(std::max<std::size_t>(1, candidates.size()))));
  if (candidates.empty()) return result;

  GwsOptions gws_options;
  gws_options.center = object.center();
  gws_options.torque_scale = object.torque_scale();
  gws_options.cone_edges = request.cone_edges;
  // Thousands of hulls of 7-10 contacts: the joggled hull is twice as fast and its facets are
  // within ~1e-8 of the exact ones, far below anything that changes a ranking.
  gws_options.joggle = true;
  // Q at k, then at the curve's scales: one gauge pass gives both.
  VectorX ks(static_cast<Eigen::Index>(scales.ks.size() + 1));
  ks[0] = scales.k;
  for (std::size_t i = 0; i < scales.ks.size(); ++i) ks[static_cast<Eigen::Index>(i + 1)] = scales.ks[i];

  // A valid grasp before its hull: everything but the metrics.
  struct Pending {
    GraspResult grasp;
    Wrenches primitives;
    Bounds bounds;
    bool valid = false;
  };
  struct Worker {
    std::optional<Grasper> grasper;
    std::vector<GraspResult> valid;
    std::vector<std::size_t> rejected = std::vector<std::size_t>(static_cast<std::size_t>(Rejection::Count), 0);
    std::vector<std::size_t> robust_rejected = std::vector<std::size_t>(static_cast<std::size_t>(Rejection::Count), 0);
    std::size_t evaluated = 0, screened = 0, robust_grasps = 0;
    double contact = 0, screen = 0, hull = 0, coverage = 0, robust = 0;
  };
  std::vector<Worker> workers(static_cast<std::size_t>(result.threads));

  // Places the hand, closes it and checks the contacts; false if the candidate is rejected.
  // The contacts of a closed hand, or the rejection it earns (set on g).
  auto read_contacts = [&](AutoGrasp& g, GraspResult& r) {
    if (g.rejection == Rejection::None) {
      // Links touching, not points: one link's patch gives several corner points, and a thumb
      // touching alone is no grasp however many corners its patch has.
      Eigen::Index n = 0;
      int links_touching = 0;
      bool thumb = false, palm = false, tips_only = true;
      for (std::size_t l = 0; l < g.contacts.size(); ++l) {
        const ShapeContacts& lc = g.contacts[l];
        if (lc.empty()) continue;
        const int link = static_cast<int>(l);
        n += lc.size();
        ++links_touching;
        thumb = thumb || facts.thumb_links.count(link) > 0;
        palm = palm || link == hand.palm_link;
        tips_only = tips_only && facts.fingertip_links.count(link) > 0;
      }
      if (!thumb) g.rejection = Rejection::ThumbNoContact;
      else if (links_touching < 2) g.rejection = Rejection::FewContacts;
      else if (facts.grasp_type && ((facts.grasp_type->palm_contact && !palm) ||
                                    (facts.grasp_type->fingertips_only && !tips_only)))
        g.rejection = Rejection::GraspType;
      else {
        Points p(n, 3), nrm(n, 3);
        r.contact_depths.resize(n);
        Eigen::Index k = 0;
        for (std::size_t l = 0; l < g.contacts.size(); ++l) {
          const ShapeContacts& lc = g.contacts[l];
          for (Eigen::Index i = 0; i < lc.size(); ++i, ++k) {
            p.row(k) = lc.points.row(i);
            nrm.row(k) = lc.normals.row(i);
            r.contact_depths[k] = lc.depths[i];
            r.contact_links.push_back(static_cast<int>(l));
          }
        }
        r.contacts = ContactSet::make(p, nrm, VectorX::Constant(1, request.friction));
        r.contact_margin = -std::numeric_limits<double>::infinity();
        for (const ShapeContacts& lc : g.contacts)
          if (!lc.empty()) r.contact_margin = std::max(r.contact_margin, -lc.max_depth());
      }
    }
  };
  auto sample = [&](Worker& me, std::size_t item, GraspResult& r) {
    ++me.evaluated;
    const auto start = Clock::now();
    AutoGrasp g = me.grasper->run(candidates[item]);
    read_contacts(g, r);
    me.contact += seconds_since(start);
    if (g.rejection != Rejection::None) {
      ++me.rejected[static_cast<std::size_t>(g.rejection)];
      return false;
    }
    r.candidate_index = item;
    r.candidate = candidates[item];
    r.wrist = g.wrist;
    r.dofs = g.dofs;
    r.joints = g.joints;
    return true;
  };

  // Hull and coverage: every metric. False if Qhull fails (the candidate is then rejected).
  auto score = [&](Worker& me, GraspResult& r) {
    auto start = Clock::now();
    std::optional<GraspWrenchSpace> gws;
    try {
      gws.emplace(r.contacts, gws_options);
    } catch (const QhullError&) {
      ++me.rejected[static_cast<std::size_t>(Rejection::HullFailed)];
      me.hull += seconds_since(start);
      return false;
    }
    me.hull += seconds_since(start);
    start = Clock::now();
    const CoverageCurve curve(*gws, task);
    const VectorX q = curve.coverage(ks);
    r.q = q[0];
    r.coverage = q.tail(q.size() - 1);
    r.k_m = curve.k_m();
    me.coverage += seconds_since(start);
    r.epsilon = gws->epsilon();
    r.volume = gws->volume();
    r.force_closure = gws->force_closure();
    r.rank = gws->rank();
    r.score = objective_score(request.objective, r);
    return true;
  };

  auto worker_for = [&](int w) -> Worker& {
    Worker& me = workers[static_cast<std::size_t>(w)];
    if (!me.grasper) me.grasper.emplace(hand, object, request, facts, preshapes);
    return me;
  };

  std::size_t undecided = 0;  // valid grasps neither scored nor screened (cancelled)
  // The objectives the search ranks: the request's nominal ones, and the nominal objective of
  // each robust one asked for (nominal_of: its best max(top, robust_pool) grasps are the pool
  // the robust objective ranks); limits[o] is the length of list o.
  const std::vector<Objective> ranked = request.ranked_objectives();
  std::vector<Objective> objectives;
  for (Objective o : ranked)
    if (!is_robust(o)) objectives.push_back(o);
  auto list_of = [&](Objective o) {
    return static_cast<std::size_t>(std::find(objectives.begin(), objectives.end(), o) -
                                    objectives.begin());
  };
  for (Objective o : ranked)
    if (is_robust(o) && list_of(nominal_of(o)) == objectives.size())
      objectives.push_back(nominal_of(o));
  std::vector<std::size_t> limits(objectives.size(), request.top);
  for (Objective o : ranked)
    if (is_robust(o) && request.top > 0)
      limits[list_of(nominal_of(o))] = std::max(request.top, request.robust_pool);
  const bool screening =
      request.screen && request.top > 0 &&
      std::find(objectives.begin(), objectives.end(), Objective::Volume) == objectives.end();
  // Per objective, its grasps best first (the screened search keeps them as it goes).
  std::vector<std::vector<GraspResult>> tops(objectives.size());
  if (!screening) {
    detail::parallel_for(candidates.size(), result.threads, progress, [&](int w, std::size_t item) {
      Worker& me = worker_for(w);
      GraspResult r;
      if (sample(me, item, r) && score(me, r)) me.valid.push_back(std::move(r));
    });
  } else {
    // Branch and bound, chunk by chunk (so that Ctrl-C loses at most one chunk): sample every
    // candidate of the chunk and bound it coarsely; then score the valid ones best bound first,
    // skipping those whose bound ranks after the current N-th grasp of every objective (a
    // grasp is hulled while it could still enter any objective's top N; tops only get harder
    // to enter, so a grasp skipped once could never have entered). The chunk is ordered by the
    // first objective's bound. progress->done counts candidates whose outcome is final
    // (rejected, screened or scored).
    const Screen screen(task,
                        std::find(objectives.begin(), objectives.end(), Objective::Epsilon) !=
                            objectives.end(),
                        scales.k, object.torque_scale());
    std::mutex top_mutex;
    auto cannot_rank = [&](const Bounds& b, std::size_t index) {
      std::lock_guard<std::mutex> lock(top_mutex);
      for (std::size_t o = 0; o < objectives.size(); ++o) {
        const std::vector<GraspResult>& top = tops[o];
        if (top.size() < limits[o]) return false;
        const GraspResult& last = top.back();
        if (!ranks_before(rank_key(objectives[o], last), last.candidate_index,
                          b.key(objectives[o]), index))
          return false;
      }
      return true;
    };
    const std::size_t chunk = std::max<std::size_t>(256, 64 * static_cast<std::size_t>(result.threads));
    std::vector<Pending> pending;
    std::atomic<std::size_t> decided{0};  // valid grasps of this chunk scored or screened
    for (std::size_t first = 0; first < candidates.size(); first += chunk) {
      if (progress && progress->cancel.load()) break;
      const std::size_t count = std::min(chunk, candidates.size() - first);
      pending.assign(count, Pending());
      detail::parallel_for(count, result.threads, progress, [&](int w, std::size_t i) {
        Worker& me = worker_for(w);
        Pending& p = pending[i];
        p.valid = sample(me, first + i, p.grasp);
        if (!p.valid) {
          if (progress) progress->done.fetch_add(1, std::memory_order_relaxed);
          return;
        }
        const auto start = Clock::now();
        p.primitives = primitive_wrenches(p.grasp.contacts, gws_options.center,
                                          *gws_options.torque_scale, request.cone_edges);
        p.bounds = screen.coarse(p.primitives);
        me.screen += seconds_since(start);
      }, false);
      std::vector<std::size_t> order;
      for (std::size_t i = 0; i < count; ++i)
        if (pending[i].valid) order.push_back(i);
      auto by = [&](Objective o) {
        std::vector<std::size_t> sorted = order;
        std::sort(sorted.begin(), sorted.end(), [&](std::size_t a, std::size_t b) {
          return ranks_before(pending[a].bounds.key(o), first + a, pending[b].bounds.key(o),
                              first + b);
        });
        return sorted;
      };
      if (objectives.size() == 1) {
        order = by(objectives[0]);
      } else {
        // Best bound of each objective in turn, so that every top list fills with strong grasps
        // early and its N-th grasp rules the others out sooner.
        std::vector<std::vector<std::size_t>> lists;
        for (Objective o : objectives) lists.push_back(by(o));
        std::vector<char> taken(count, 0);
        std::vector<std::size_t> merged;
        for (std::size_t rank = 0; merged.size() < order.size(); ++rank)
          for (const std::vector<std::size_t>& list : lists)
            if (!taken[list[rank]]) {
              taken[list[rank]] = 1;
              merged.push_back(list[rank]);
            }
        order.swap(merged);
      }
      detail::parallel_for(order.size(), result.threads, progress, [&](int w, std::size_t j) {
        Worker& me = worker_for(w);
        Pending& p = pending[order[j]];
        const std::size_t index = p.grasp.candidate_index;
        bool skip = cannot_rank(p.bounds, index);
        if (!skip) {
          const auto start = Clock::now();
          const Bounds fine = screen.fine(p.primitives);
          me.screen += seconds_since(start);
          skip = cannot_rank(fine, index);
        }
        if (skip) {
          ++me.screened;
        } else if (score(me, p.grasp)) {
          std::lock_guard<std::mutex> lock(top_mutex);
          for (std::size_t o = 0; o < objectives.size(); ++o) {
            std::vector<GraspResult>& top = tops[o];
            const RankKey key = rank_key(objectives[o], p.grasp);
            auto at = std::find_if(top.begin(), top.end(), [&](const GraspResult& g) {
              return ranks_before(key, index, rank_key(objectives[o], g), g.candidate_index);
            });
            if (static_cast<std::size_t>(at - top.begin()) < limits[o]) {
              top.insert(at, p.grasp);
              if (top.size() > limits[o]) top.pop_back();
            }
          }
        }
        decided.fetch_add(1, std::memory_order_relaxed);
        if (progress) progress->done.fetch_add(1, std::memory_order_relaxed);
      }, false);
      undecided += order.size() - decided.exchange(0);
    }
  }

  for (Worker& w : workers) {
    result.evaluated += w.evaluated;
    result.screened += w.screened;
    for (std::size_t i = 0; i < w.rejected.size(); ++i) result.rejected[i] += w.rejected[i];
    result.contact_seconds += w.contact;
    result.screen_seconds += w.screen;
    result.hull_seconds += w.hull;
    result.coverage_seconds += w.coverage;
    for (GraspResult& r : w.valid) result.grasps.push_back(std::move(r));
  }
  std::size_t rejected = 0;
  for (std::size_t i = 1; i < result.rejected.size(); ++i) rejected += result.rejected[i];
  result.valid = result.evaluated - rejected;  // scored and screened
  result.cancelled = progress && progress->cancel.load() &&
                     (result.evaluated < candidates.size() || undecided > 0);
  if (!screening) {
    // Every valid grasp is in result.grasps: each objective's list is its sorted prefix.
    for (std::size_t o = objectives.size(); o-- > 0;) {
      std::vector<GraspResult> all = o == 0 ? std::move(result.grasps) : result.grasps;
      std::sort(all.begin(), all.end(), [&](const GraspResult& a, const GraspResult& b) {
        return ranks_before(rank_key(objectives[o], a), a.candidate_index,
                            rank_key(objectives[o], b), b.candidate_index);
      });
      if (limits[o] > 0 && all.size() > limits[o]) all.resize(limits[o]);
      tops[o] = std::move(all);
    }
  }

  bool robust_complete = true;
  if (request.robust_samples > 0) {
    // Every grasp of every list once (in candidate order), re-closed on the common motions.
    const std::vector<Eigen::Isometry3d> motions = robust_perturbations(object, request);
    std::map<std::size_t, GraspResult> unique;
    for (const std::vector<GraspResult>& list : tops)
      for (const GraspResult& g : list) unique.emplace(g.candidate_index, g);
    std::vector<GraspResult*> todo;
    for (auto& [index, g] : unique) todo.push_back(&g);
    detail::parallel_for(todo.size(), result.threads, progress, [&](int w, std::size_t i) {
      Worker& me = worker_for(w);
      const auto start = Clock::now();
      GraspResult& g = *todo[i];
      VectorX qs = VectorX::Zero(static_cast<Eigen::Index>(motions.size()));
      int closures = 0;
      double epsilons = 0.0;
      for (std::size_t n = 0; n < motions.size(); ++n) {
        AutoGrasp moved = me.grasper->run_moved(g.candidate, motions[n]);
        GraspResult r;
        read_contacts(moved, r);
        if (moved.rejection != Rejection::None) {
          ++me.robust_rejected[static_cast<std::size_t>(moved.rejection)];
          continue;
        }
        std::optional<GraspWrenchSpace> gws;
        try {
          gws.emplace(r.contacts, gws_options);
        } catch (const QhullError&) {
          ++me.robust_rejected[static_cast<std::size_t>(Rejection::HullFailed)];
          continue;  // no hull: no grasp on this perturbation
        }
        ++me.robust_rejected[0];
        qs[static_cast<Eigen::Index>(n)] = coverage(*gws, task, scales.k);
        closures += gws->force_closure() ? 1 : 0;
        epsilons += gws->epsilon();
      }
      g.robust_samples = static_cast<int>(motions.size());
      g.robust_qs = qs;
      g.robust_q = qs.mean();
      g.robust_q_p10 = quantile(qs, request.robust_quantile);
      g.robust_fc = static_cast<double>(closures) / static_cast<double>(motions.size());
      g.robust_epsilon = epsilons / static_cast<double>(motions.size());
      ++me.robust_grasps;
      me.robust += seconds_since(start);
    }, false);
    for (std::vector<GraspResult>& list : tops)
      for (GraspResult& g : list) {
        const GraspResult& done = unique.at(g.candidate_index);
        robust_complete = robust_complete && done.robust_samples > 0;
        g.robust_samples = done.robust_samples;
        g.robust_qs = done.robust_qs;
        g.robust_q = done.robust_q;
        g.robust_q_p10 = done.robust_q_p10;
        g.robust_fc = done.robust_fc;
        g.robust_epsilon = done.robust_epsilon;
      }
    result.robust_rejected.assign(static_cast<std::size_t>(Rejection::Count), 0);
    for (const Worker& w : workers) {
      for (std::size_t i = 0; i < w.robust_rejected.size(); ++i)
        result.robust_rejected[i] += w.robust_rejected[i];
      result.robust_grasps += w.robust_grasps;
      result.robust_seconds += w.robust;
    }
  }
  result.cancelled = result.cancelled || !robust_complete;

  // The request's lists, in its order: a nominal objective's list as searched (cut to top), a
  // robust objective's the pool of its nominal objective ranked by its key.
  std::vector<std::vector<GraspResult>> lists;
  for (Objective o : ranked) {
    std::vector<GraspResult> list;
    if (!is_robust(o)) {
      list = tops[list_of(o)];
    } else {
      list = tops[list_of(nominal_of(o))];
      std::sort(list.begin(), list.end(), [&](const GraspResult& a, const GraspResult& b) {
        return ranks_before(rank_key(o, a), a.candidate_index, rank_key(o, b), b.candidate_index);
      });
    }
    if (request.top > 0 && list.size() > request.top) list.resize(request.top);
    for (GraspResult& g : list) g.score = objective_score(o, g);
    lists.push_back(std::move(list));
  }
  result.objectives = ranked;
  result.grasps = lists[0];
  result.tops = std::move(lists);
  return result;
}

PlanResult plan_grasps(const HandModel& hand, const PlanningObject& object,
                       const Disturbances& task, const PlanRequest& request, Progress* progress) {
  PlanRequest resolved = request;
  resolved.preshapes = resolve_preshapes(hand, request);
  return evaluate_candidates(hand, object, task, resolved, enumerate_candidates(object, resolved),
                             progress);
}

}  // namespace taskwrench