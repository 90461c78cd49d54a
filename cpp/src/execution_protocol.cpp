// The execution protocol, independent of the physics engine (execution_protocol.hpp): checks,
// the run's setup, the phases, the drive policy, the disturbance schedule, the slip judgement and
// the seeded perturbations. The engines are behind ExecutionBackend (Bullet: bullet_backend.cpp;
// MuJoCo: taskwrench.simulators.mujoco_backend).
#include <taskwrench/execution_protocol.hpp>
#include <taskwrench/coverage_protocol.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <taskwrench/errors.hpp>
#include <utility>
#include <vector>

#include "check.hpp"
#include "execution_checks.hpp"
#include "seeded_rng.hpp"
#include "tolerances.hpp"

namespace taskwrench {
namespace {

using detail::fail;
using Mat3 = Eigen::Matrix3d;

Mat3 exp_map(const Vec3& w) {
  const double a = w.norm();
  if (a < detail::tol::kSmallAngle) return Mat3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

}  // namespace

namespace detail {
// --------------------------------------------------------------------------- checks
void check_execution_request(const ExecutionRequest& r) {
  if (!r.gravity.allFinite()) fail("request.gravity: expected finite values, got NaN or inf");
  detail::require_positive(r.sample_rate, "request.sample_rate");
  detail::require_positive(r.internal_step, "request.internal_step");
  if (r.internal_step * r.sample_rate > 1.0 + detail::tol::kRateProductSlack)
    fail("request.internal_step: expected at most one sample period (", 1.0 / r.sample_rate,
         " s), got ", r.internal_step);
  if (r.solver_iterations < 1)
    fail("request.solver_iterations: expected >= 1, got ", r.solver_iterations);
  if (r.link_contact_pieces < 1)
    fail("request.link_contact_pieces: expected >= 1, got ", r.link_contact_pieces);
  detail::require_positive(r.friction, "request.friction");
  detail::require_positive(r.fingertip_force, "request.fingertip_force");
  detail::require_positive(r.closing_speed, "request.closing_speed");
  auto nonneg = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0)) fail(name, ": expected a finite value >= 0, got ", v);
  };
  nonneg(r.preopen, "request.preopen");
  nonneg(r.close_time, "request.close_time");
  if (!(std::isfinite(r.max_close_time) && r.max_close_time >= r.close_time))
    fail("request.max_close_time: expected a finite value >= close_time (", r.close_time, " s), got ",
         r.max_close_time);
  detail::require_positive(r.settle_time, "request.settle_time");
  detail::require_positive(r.slip_distance, "request.slip_distance");
  detail::require_positive(r.slip_angle, "request.slip_angle");
  for (const auto& [v, name] : {std::pair{r.close_slip_distance, "request.close_slip_distance"},
                                std::pair{r.close_slip_angle, "request.close_slip_angle"}})
    if (!(v > 0.0)) fail(name, ": expected a value > 0 (inf: not judged), got ", v);
  nonneg(r.object_density, "request.object_density");
  detail::require_positive(r.link_density, "request.link_density");
  nonneg(r.object_margin, "request.object_margin");
  if (!(std::isfinite(r.closing_damping) && r.closing_damping >= 0.0 && r.closing_damping <= 1.0))
    fail("request.closing_damping: expected a value in [0, 1], got ", r.closing_damping);
  if (!(std::isfinite(r.equalize_time) && r.equalize_time >= 0.0))
    fail("request.equalize_time: expected a finite value >= 0 s (0: off), got ", r.equalize_time);
}

void check_disturbances(const Eigen::Ref<const Wrenches>& w) {
  if (w.rows() < 1) fail("disturbances: expected at least one (6,) wrench sample, got 0 rows");
  require_finite(w, "disturbances");
}

void check_execution_grasp(const HandModel& hand, const ExecutionGrasp& g, const std::string& name) {
  const auto n = static_cast<Eigen::Index>(hand.joints.size());
  if (g.joints.size() != n)
    fail(name, ".joints: expected ", n, " values (every joint of hand '", hand.name,
         "', in HandModel::joints order), got ", g.joints.size());
  require_finite(g.joints, (name + ".joints").c_str());
  const Eigen::Matrix4d m = g.wrist.matrix();
  if (!m.allFinite()) fail(name, ".wrist: expected a finite 4x4 pose, got NaN or inf");
  const Mat3 R = g.wrist.rotation();
  const double err = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (err > tol::kRigidRotation || R.determinant() < 0)
    fail(name, ".wrist: expected a rigid transform (orthonormal rotation, det +1), got "
               "|R^T R - I| = ", err, ", det = ", R.determinant());
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tol::kHomogeneousRow)
    fail(name, ".wrist: expected a last row of (0, 0, 0, 1), got ", m.row(3));
}

}  // namespace detail

namespace {
using detail::check_disturbances;
void check_request(const ExecutionRequest& r) { detail::check_execution_request(r); }

void check_perturbation(const Perturbation& p) {
  if (!p.translation.allFinite())
    fail("perturbation.translation: expected finite values, got NaN or inf");
  if (!p.rotation.allFinite())
    fail("perturbation.rotation: expected finite values, got NaN or inf");
  detail::require_positive(p.friction_scale, "perturbation.friction_scale");
}

double lever_of(const HandModel& hand, int joint, const std::vector<Eigen::Isometry3d>& poses0) {
  const Joint& jt = hand.joints[static_cast<std::size_t>(joint)];
  const Eigen::Isometry3d& child = poses0[static_cast<std::size_t>(jt.child_link)];
  const Vec3 p = child.translation(), a = (child.linear() * jt.axis).normalized();
  double lever = 0.0;
  for (const Finger& f : hand.fingers) {
    if (std::find(f.links.begin(), f.links.end(), jt.child_link) == f.links.end()) continue;
    const Vec3 d = poses0[static_cast<std::size_t>(f.tip_link)].translation() - p;
    lever = std::max(lever, (d - d.dot(a) * a).norm());
  }
  return lever;
}

// --------------------------------------------------------------------------- perturbation draws
// A point uniform in the unit ball (rejection sampling from the cube). The three coordinates are
// drawn in a fixed order, z, y, x (the order GCC happened to evaluate Vec3(x(), y(), z())'s
// arguments in, kept so that every recorded perturbation stays what it was): a constructor's
// arguments are evaluated in an unspecified order, which differs between compilers.
Vec3 in_unit_ball(detail::SplitMix64& rng) {
  for (;;) {
    const double z = 2 * rng.uniform() - 1;
    const double y = 2 * rng.uniform() - 1;
    const double x = 2 * rng.uniform() - 1;
    const Vec3 v(x, y, z);
    if (v.squaredNorm() <= 1.0) return v;
  }
}

// A direction uniform on the unit sphere: a ball point pushed out, rejecting points so near the
// centre that their direction would be rounding.
Vec3 on_unit_sphere(detail::SplitMix64& rng) {
  constexpr double kMinRadius = 1e-3;
  for (;;) {
    const Vec3 v = in_unit_ball(rng);
    const double n = v.norm();
    if (n > kMinRadius) return v / n;
  }
}

// Distance (m) and angle (rad) of a pose from a reference pose.
std::pair<double, double> slip(const ObjectPose& now, const ObjectPose& ref) {
  return {(now.com - ref.com).norm(),
          Eigen::AngleAxisd(Mat3(now.rotation * ref.rotation.transpose())).angle()};
}

// The success test, once: a judged phase fails at the first step where the object is farther
// than slip_distance or turned more than slip_angle from the phase's reference pose. Records the
// first failure (its phase and the time since the phase began) and says whether the run stops.
bool judge(ExecutionResult& res, const char* phase, double distance, double angle, double t,
           const ExecutionRequest& request) {
  if (!res.failure.empty() || !(distance > request.slip_distance || angle > request.slip_angle))
    return false;
  res.failure = phase;
  res.failure_time = t;
  return request.stop_at_failure;
}

// --------------------------------------------------------------------------- the run
// The drive and the stepping of one run: the policy of the joints (closing motors, the worm-gear
// ratchet or the backdrivable servo) and the per-step cancellation check.
class Driver {
 public:
  Driver(ExecutionBackend& backend, const ExecutionSetup& setup, const ExecutionRequest& request,
         Progress* progress)
      : backend_(backend), setup_(setup), request_(request), progress_(progress),
        h_(backend.step_size()), most_closed_(setup.start_joints),
        velocity_(VectorX::Zero(setup.start_joints.size())),
        lower_(setup.range_lower), upper_(setup.range_upper) {
    if (!(std::isfinite(h_) && h_ > 0.0))
      fail("backend.step_size: expected a finite step > 0 s, got ", h_);
    if (h_ * request.sample_rate > 1.0 + detail::tol::kRateProductSlack)
      fail("internal_step: expected at most one sample period (", 1.0 / request.sample_rate,
           " s), got ", h_);
  }

  double h() const { return h_; }
  ExecutionBackend& backend() { return backend_; }
  // The largest amount (rad, or m for a prismatic joint) by which a ratcheted closing joint stood
  // open past its ratchet at the start of a step so far: 0 for a solver that holds the hand's
  // constraints exactly (the worm gear cannot reopen), and the engine's failure to hold them
  // when not (Bullet's sequential impulses under contact load, docs/howto/bullet_and_mujoco.md).
  double ratchet_reopening() const { return max_reopening_; }

  // Equalizing (request.equalize_time): while on, the closing joints are torque-limited servos
  // (the ratchet's open side released to the range); switched off, the ratchet locks again at
  // the joints' values now, not at the most closed ones reached before.
  void set_equalizing(bool on) {
    equalizing_ = on;
    if (on) return;
    const VectorX q = joint_positions();
    for (Eigen::Index j = 0; j < q.size(); ++j)
      if (setup_.closing_rates[j] != 0.0) most_closed_[j] = q[j];
  }

  // One step of length h, the drive first; throws Cancelled when asked to stop.
  void step() {
    if (progress_ && progress_->cancel.load(std::memory_order_relaxed))
      throw Cancelled("execute_grasp: cancelled");
    drive();
    backend_.step();
  }

  // Every closing joint's value now (the others 0), to tell whether the fingers still move.
  VectorX closing_values() {
    const VectorX q = joint_positions();
    VectorX out = VectorX::Zero(q.size());
    for (Eigen::Index j = 0; j < q.size(); ++j)
      if (setup_.closing_rates[j] != 0.0) out[j] = q[j];
    return out;
  }

  // Whether every closing joint moved less than kStallFraction of its free closing speed times
  // `dt` since it had the values `before`.
  bool fingers_stalled(const VectorX& before, const VectorX& now, double dt) const {
    for (Eigen::Index j = 0; j < now.size(); ++j) {
      const double r = setup_.closing_rates[j];
      if (r == 0.0) continue;
      if (std::abs(now[j] - before[j]) > protocol::kStallFraction * std::abs(r) * request_.closing_speed * dt)
        return false;
    }
    return true;
  }

 private:
  VectorX joint_positions() {
    VectorX q = backend_.joint_positions();
    if (q.size() != setup_.start_joints.size())
      fail("backend.joint_positions: expected ", setup_.start_joints.size(), " values, got ", q.size());
    return q;
  }

  // Closing joints: a velocity target toward "closed further" (the backend caps its motor at the
  // joint's torque limit, so a stalled finger squeezes with exactly that limit).
  // Non-backdrivable (default, the Barrett's worm gears): a ratchet keeps every closing joint from
  // reopening past the most closed value it reached (the range's open side follows it), and
  // holding joints (the spread) are locked at the grasp value. Backdrivable: the motors also
  // resist opening with at most the torque limit, and holding joints are held by a proportional
  // velocity servo under the same cap.
  void drive() {
    const VectorX q = joint_positions();
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      const double r = setup_.closing_rates[j];
      if (r != 0.0) {
        velocity_[j] = r * request_.closing_speed;
        if (equalizing_) {
          lower_[j] = setup_.range_lower[j];
          upper_[j] = setup_.range_upper[j];
        } else if (!request_.backdrivable) {
          const double reopened = r > 0 ? most_closed_[j] - q[j] : q[j] - most_closed_[j];
          max_reopening_ = std::max(max_reopening_, reopened);
          most_closed_[j] = r > 0 ? std::max(most_closed_[j], q[j]) : std::min(most_closed_[j], q[j]);
          if (r > 0)
            lower_[j] = std::min(most_closed_[j], setup_.range_upper[j]);
          else
            upper_[j] = std::max(most_closed_[j], setup_.range_lower[j]);
        }
      } else if (setup_.locked[static_cast<std::size_t>(j)]) {
        velocity_[j] = 0.0;
        lower_[j] = setup_.grasp.joints[j];
        upper_[j] = setup_.grasp.joints[j];
      } else {
        velocity_[j] = std::clamp(protocol::kHoldServoGain * (setup_.grasp.joints[j] - q[j]),
                                  -request_.closing_speed, request_.closing_speed);
      }
    }
    backend_.command_joints(velocity_, lower_, upper_);
  }

  ExecutionBackend& backend_;
  const ExecutionSetup& setup_;
  const ExecutionRequest& request_;
  Progress* progress_;
  double h_;
  VectorX most_closed_, velocity_, lower_, upper_;
  bool equalizing_ = false;
  double max_reopening_ = 0.0;
};

// The planner accepts contacts a little inside the surfaces and the engines' margins add to
// that; the fingers close and push themselves clear, but the palm is fixed, and an overlap left
// there is removed by the solver in one step at a high velocity (the object is kicked into the
// ratcheted fingers). The object is rigid and cannot sit inside the palm: start it where it
// touches the palm instead.
void clear_of_palm(ExecutionBackend& backend) {
  for (int pass = 0; pass < protocol::kPalmClearPasses; ++pass) {
    const PalmOverlap o = backend.palm_overlap();
    if (!(o.depth >= detail::tol::kPalmClear)) break;
    backend.translate_object(Vec3(o.depth * o.direction));
  }
}

ObjectRegime closing_regime(const ExecutionRequest& r) {
  // Free, weightless and damped (the header of execution.hpp says why not held), or held.
  return r.hold_object_while_closing ? ObjectRegime{true, false, 0.0}
                                     : ObjectRegime{false, false, r.closing_damping};
}

// Phase 1: the fingers close until they stall (at least close_time, at most max_close_time).
void close_phase(Driver& run, const ExecutionRequest& request, ExecutionResult& res) {
  ExecutionBackend& b = run.backend();
  b.set_object_regime(closing_regime(request));
  const ObjectPose ref = b.object_pose();  // where the object sits when the fingers start
  // Positions, not velocities: a stalled finger's velocity jitters in the solver.
  const long min_steps = std::lround(request.close_time / run.h());
  const long max_steps = std::max(min_steps, std::lround(request.max_close_time / run.h()));
  const long window = std::max(1L, std::lround(protocol::kStallTime / run.h()));
  VectorX mark = run.closing_values();
  long steps = 0;
  while (steps < max_steps) {
    run.step();
    ++steps;
    if (steps % window != 0) continue;
    const VectorX now = run.closing_values();
    const bool stalled = run.fingers_stalled(mark, now, static_cast<double>(window) * run.h());
    mark = now;
    if (steps >= min_steps && stalled) break;
  }
  if (request.equalize_time > 0.0 && !request.backdrivable) {
    const long equalize_steps = std::max(1L, std::lround(request.equalize_time / run.h()));
    run.set_equalizing(true);
    for (long i = 0; i < equalize_steps; ++i) run.step();
    run.set_equalizing(false);
    steps += equalize_steps;
  }
  res.close_duration = static_cast<double>(steps) * run.h();
  std::tie(res.close_slip_distance, res.close_slip_angle) = slip(b.object_pose(), ref);
}

// The closing drift, judged once the fingers have stalled: beyond the closing thresholds the
// grasp that holds (if any) is not the planned one. Returns whether the run stops.
bool judge_closing(ExecutionResult& res, const ExecutionRequest& request) {
  if (!res.failure.empty() || !(res.close_slip_distance > request.close_slip_distance ||
                                res.close_slip_angle > request.close_slip_angle))
    return false;
  res.failure = "closing";
  res.failure_time = res.close_duration;
  return request.stop_at_failure;
}

// Phase 2: lifted, holding against gravity (undamped from here on); judged.
void settle_phase(Driver& run, const ExecutionRequest& request, ExecutionResult& res) {
  ExecutionBackend& b = run.backend();
  b.set_object_regime(ObjectRegime{false, true, 0.0});
  const ObjectPose ref = b.object_pose();
  const long settle_steps = std::max(1L, std::lround(request.settle_time / run.h()));
  for (long i = 0; i < settle_steps; ++i) {
    run.step();
    const auto [d, a] = slip(b.object_pose(), ref);
    res.settle_slip_distance = std::max(res.settle_slip_distance, d);
    res.settle_slip_angle = std::max(res.settle_slip_angle, a);
    if (judge(res, "settle", d, a, static_cast<double>(i + 1) * run.h(), request)) break;
  }
}

// Phase 3: the disturbance sequence, sample k during [k/rate, (k+1)/rate) (zero-order hold), as a
// force at the COM and a torque rotated into the world with the object's current orientation;
// records the slip of every sample in res.slip_trace.
void disturb_phase(Driver& run, const Eigen::Ref<const Wrenches>& disturbances,
                   const ExecutionRequest& request, ExecutionResult& res) {
  ExecutionBackend& b = run.backend();
  const double h = run.h();
  const Eigen::Index K = disturbances.rows();
  const ObjectPose ref = b.object_pose();
  // A sequence that holds the weight (a recorded TWC) applies it once, as recorded.
  b.set_object_regime(ObjectRegime{false, !request.disturbances_include_gravity, 0.0});
  const long total = std::lround(static_cast<double>(K) / (request.sample_rate * h));
  std::vector<Eigen::RowVector2d> trace;
  trace.reserve(static_cast<std::size_t>(K));
  Eigen::Index last_sample = 0;
  double sample_d = 0.0, sample_a = 0.0;
  for (long i = 0; i < total; ++i) {
    const double t = static_cast<double>(i) * h;
    const Eigen::Index k = std::min<Eigen::Index>(
        K - 1, static_cast<Eigen::Index>(
                   std::floor(t * request.sample_rate + detail::tol::kSampleCountSlack)));
    if (k != last_sample) {
      trace.emplace_back(sample_d, sample_a);
      last_sample = k;
    }
    const ObjectPose now = b.object_pose();
    const Wrench wr = disturbances.row(k).transpose();
    b.apply_object_wrench(Vec3(now.rotation * wr.head<3>()), Vec3(now.rotation * wr.tail<3>()));
    run.step();
    const auto [d, a] = slip(b.object_pose(), ref);
    sample_d = d;
    sample_a = a;
    res.max_slip_distance = std::max(res.max_slip_distance, d);
    res.max_slip_angle = std::max(res.max_slip_angle, a);
    if (judge(res, "disturbance", d, a, static_cast<double>(i + 1) * h, request)) break;
  }
  trace.emplace_back(sample_d, sample_a);
  res.slip_trace.resize(static_cast<Eigen::Index>(trace.size()), 2);
  for (std::size_t r = 0; r < trace.size(); ++r) res.slip_trace.row(static_cast<Eigen::Index>(r)) = trace[r];
}

void check_setup(const HandModel& hand, const ExecutionSetup& s) {
  const auto n = static_cast<Eigen::Index>(hand.joints.size());
  if (s.start_joints.size() != n || s.closing_rates.size() != n || s.torque_limits.size() != n ||
      s.range_lower.size() != n || s.range_upper.size() != n || s.grasp.joints.size() != n ||
      s.locked.size() != hand.joints.size())
    fail("setup: expected per-joint vectors of ", n, " values (hand '", hand.name,
         "'), as execution_setup makes them");
}

}  // namespace

// --------------------------------------------------------------------------- public
VectorX joint_torque_limits(const HandModel& hand, double fingertip_force) {
  detail::require_positive(fingertip_force, "fingertip_force");
  const std::vector<Eigen::Isometry3d> poses0 = link_poses(hand, VectorX::Zero(hand.n_dofs()));
  // The floor: the Barrett's distal lever, so a joint outside every finger still holds.
  constexpr double kMinLever = 0.05;
  VectorX out = VectorX::Zero(static_cast<Eigen::Index>(hand.joints.size()));
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    const Joint& jt = hand.joints[j];
    if (jt.type == JointType::Fixed) continue;
    if (jt.type == JointType::Prismatic) {
      out[static_cast<Eigen::Index>(j)] = fingertip_force;  // a slide pushes the tip directly
      continue;
    }
    out[static_cast<Eigen::Index>(j)] =
        fingertip_force * std::max(kMinLever, lever_of(hand, static_cast<int>(j), poses0));
  }
  return out;
}

VectorX closing_rates(const HandModel& hand) {
  VectorX rate = VectorX::Zero(hand.n_dofs());
  for (const Finger& f : hand.fingers)
    if (f.closing.size() == rate.size()) rate += f.closing;
  VectorX out = VectorX::Zero(static_cast<Eigen::Index>(hand.joints.size()));
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    const Joint& jt = hand.joints[j];
    if (jt.type == JointType::Fixed) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    if (jt.dof >= 0) {
      out[jj] = rate[jt.dof];
    } else if (jt.mimic_joint >= 0) {
      const Joint& leader = hand.joints[static_cast<std::size_t>(jt.mimic_joint)];
      if (leader.dof >= 0) out[jj] = jt.multiplier * rate[leader.dof];
    }
  }
  return out;
}

double execution_object_mass(const PlanningObject& object, const ExecutionRequest& request) {
  return request.object_density > 0 ? request.object_density * object.mass.volume
                                    : object.mass.mass;
}

ExecutionSetup execution_setup(const HandModel& hand, const PlanningObject& object,
                               const ExecutionGrasp& grasp, const ExecutionRequest& request,
                               const Perturbation& perturbation) {
  check_request(request);
  detail::check_execution_grasp(hand, grasp, "grasp");
  check_perturbation(perturbation);
  if (!(object.mass.volume > 0.0 && object.mass.mass > 0.0))
    fail("object: expected a solid with positive volume and mass, got volume ",
         object.mass.volume, " m^3, mass ", object.mass.mass, " kg");
  ExecutionSetup s;
  s.grasp = grasp;
  s.closing_rates = closing_rates(hand);
  s.torque_limits = joint_torque_limits(hand, request.fingertip_force);
  const auto n = static_cast<Eigen::Index>(hand.joints.size());
  s.start_joints = grasp.joints;
  s.range_lower = VectorX::Zero(n);
  s.range_upper = VectorX::Zero(n);
  s.locked.assign(hand.joints.size(), false);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Joint& jt = hand.joints[static_cast<std::size_t>(j)];
    const double q = grasp.joints[j];
    if (jt.type == JointType::Fixed) {
      s.range_lower[j] = s.range_upper[j] = q;
      continue;
    }
    double start = q - request.preopen * s.closing_rates[j];
    if (std::isfinite(jt.lower) && std::isfinite(jt.upper))
      start = std::clamp(start, std::min(jt.lower, q), std::max(jt.upper, q));
    s.start_joints[j] = start;
    const bool bounded = jt.type != JointType::Continuous && std::isfinite(jt.lower) &&
                         std::isfinite(jt.upper);
    s.range_lower[j] = bounded ? std::min(jt.lower, start) : -1e6;
    s.range_upper[j] = bounded ? std::max(jt.upper, start) : 1e6;
    s.locked[static_cast<std::size_t>(j)] = s.closing_rates[j] == 0.0 && !request.backdrivable;
  }
  s.friction = request.friction * perturbation.friction_scale;
  s.object_mass = execution_object_mass(object, request);
  s.object_rotation = exp_map(perturbation.rotation);
  s.object_com = object.mass.center_of_mass + perturbation.translation;
  s.perturbation = perturbation;
  return s;
}

ExecutionResult run_protocol(ExecutionBackend& backend, const HandModel& hand,
                             const ExecutionSetup& setup,
                             const Eigen::Ref<const Wrenches>& disturbances,
                             const ExecutionRequest& request, Progress* progress) {
  check_request(request);
  check_disturbances(disturbances);
  check_setup(hand, setup);
  ExecutionResult res;
  res.slip_distance_threshold = request.slip_distance;
  res.slip_angle_threshold = request.slip_angle;
  res.close_slip_distance_threshold = request.close_slip_distance;
  res.close_slip_angle_threshold = request.close_slip_angle;
  res.perturbation = setup.perturbation;
  res.friction = setup.friction;
  res.fingertip_force = request.fingertip_force;
  res.torque_limits = setup.torque_limits;
  res.sequence_duration = static_cast<double>(disturbances.rows()) / request.sample_rate;
  res.failure_time = std::numeric_limits<double>::quiet_NaN();
  res.object_mass = setup.object_mass;

  clear_of_palm(backend);
  Driver run(backend, setup, request, progress);
  res.internal_step = run.h();
  close_phase(run, request, res);
  res.slip_trace.setZero(0, 2);
  if (!judge_closing(res, request)) {
    settle_phase(run, request, res);
    if (res.failure.empty() || !request.stop_at_failure) disturb_phase(run, disturbances, request, res);
  }
  res.success = res.failure.empty();
  return res;
}

ClosingState run_closing(ExecutionBackend& backend, const HandModel& hand,
                         const ExecutionSetup& setup, const ExecutionRequest& request,
                         Progress* progress) {
  check_request(request);
  check_setup(hand, setup);
  clear_of_palm(backend);
  Driver run(backend, setup, request, progress);
  ExecutionResult res;
  close_phase(run, request, res);
  ClosingState out;
  for (LinkContact& c : backend.link_contacts())
    if (c.force > protocol::kMinLinkContactForce) out.links.push_back(std::move(c));
  out.close_slip_distance = res.close_slip_distance;
  out.close_slip_angle = res.close_slip_angle;
  out.close_duration = res.close_duration;
  out.ratchet_reopening = run.ratchet_reopening();
  out.weight = setup.object_mass * request.gravity.norm();
  return out;
}

void MujocoSettings::validate() const {
  detail::require_positive(internal_step, "settings.internal_step");
  if (condim != 3 && condim != 4)
    fail("settings.condim: expected 3 (sliding friction) or 4 (and torsional), got ", condim);
  detail::require_positive(torsional, "settings.torsional");
  detail::require_positive(impratio, "settings.impratio");
  detail::require_positive(solref_time, "settings.solref_time");
  if (solver_iterations < 1)
    fail("settings.solver_iterations: expected >= 1, got ", solver_iterations);
  if (noslip_iterations < 0)
    fail("settings.noslip_iterations: expected >= 0, got ", noslip_iterations);
  detail::require_positive(armature, "settings.armature");
  if (object_collision != "hull" && object_collision != "coacd")
    fail("settings.object_collision: expected 'hull' or 'coacd', got '", object_collision, "'");
  if (!(std::isfinite(coacd_threshold) && coacd_threshold > 0.0 && coacd_threshold <= 1.0))
    fail("settings.coacd_threshold: expected a value in (0, 1], got ", coacd_threshold);
}

void ExecutionRequest::validate() const { check_request(*this); }

void Perturbation::validate() const { check_perturbation(*this); }

void TrialRequest::validate() const {
  if (trials < 1) fail("trials.trials: expected >= 1, got ", trials);
  auto nonneg = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0)) fail(name, ": expected a finite value >= 0, got ", v);
  };
  nonneg(pose_jitter, "trials.pose_jitter");
  nonneg(angle_jitter, "trials.angle_jitter");
  if (!(std::isfinite(friction_jitter) && friction_jitter >= 0.0 && friction_jitter < 1.0))
    fail("trials.friction_jitter: expected a value in [0, 1), got ", friction_jitter);
  if (threads < 0) fail("trials.threads: expected >= 0 (0: every core), got ", threads);
}

Perturbation trial_perturbation(const TrialRequest& request, int trial,
                                std::uint64_t* trial_seed) {
  // Each trial's stream starts from its own mixed seed, so trial t does not depend on how many
  // trials run or in which order. Every draw below is a statement of its own: the sequence is
  // defined, whatever the compiler (test: the golden draws of tests/cpp/test_execution.cpp).
  detail::SplitMix64 mix(request.seed ^
                         (0xD1B54A32D192ED03ull * (static_cast<std::uint64_t>(trial) + 1)));
  const std::uint64_t s = mix.next();
  if (trial_seed) *trial_seed = s;
  detail::SplitMix64 rng(s);
  Perturbation p;
  p.translation = request.pose_jitter * in_unit_ball(rng);
  const Vec3 axis = on_unit_sphere(rng);
  const double angle = request.angle_jitter * rng.uniform();
  p.rotation = angle * axis;
  const double spread = 2.0 * rng.uniform() - 1.0;
  p.friction_scale = 1.0 + request.friction_jitter * spread;
  return p;
}

std::vector<std::pair<Perturbation, std::uint64_t>> trial_perturbations(const TrialRequest& request) {
  request.validate();
  std::vector<std::pair<Perturbation, std::uint64_t>> out(static_cast<std::size_t>(request.trials));
  for (int t = 0; t < request.trials; ++t) {
    auto& [p, s] = out[static_cast<std::size_t>(t)];
    p = trial_perturbation(request, t, &s);
  }
  return out;
}

// --------------------------------------------------------------------------- coverage protocol
// (coverage_protocol.hpp tells the protocol and its reasons.) Here, beside the phases it reuses:
// the Driver, the palm clearance, the closing phase and the slip measure.
namespace {

// One hold from the snapshot: s x w ramped over ramp_time, then held hold_time; whether the
// object stayed within the slip thresholds of the snapshot pose all along.
bool hold_from_snapshot(Driver& run, const ObjectPose& ref, const Wrench& w, double s,
                        const ExecutionRequest& request, const CoverageRequest& coverage) {
  ExecutionBackend& b = run.backend();
  b.restore_state();
  b.set_object_regime(ObjectRegime{false, !request.disturbances_include_gravity, 0.0});
  const long ramp = std::max(1L, std::lround(coverage.ramp_time / run.h()));
  const long total = ramp + std::max(1L, std::lround(coverage.hold_time / run.h()));
  for (long i = 0; i < total; ++i) {
    const double f = s * std::min(1.0, static_cast<double>(i + 1) / static_cast<double>(ramp));
    const ObjectPose now = b.object_pose();
    b.apply_object_wrench(Vec3(f * (now.rotation * w.head<3>())), Vec3(f * (now.rotation * w.tail<3>())));
    run.step();
    const auto [d, a] = slip(b.object_pose(), ref);
    if (d > request.slip_distance || a > request.slip_angle) return false;
  }
  return true;
}

}  // namespace

void CoverageRequest::validate() const {
  detail::require_positive(ramp_time, "coverage.ramp_time");
  detail::require_positive(hold_time, "coverage.hold_time");
  if (halvings < 1) fail("coverage.halvings: expected >= 1, got ", halvings);
  detail::require_positive(initial_scale, "coverage.initial_scale");
  if (!(std::isfinite(max_scale) && max_scale > initial_scale))
    fail("coverage.max_scale: expected a finite value > initial_scale (", initial_scale, "), got ",
         max_scale);
  if (!(std::isfinite(min_scale) && min_scale > 0.0 && min_scale <= initial_scale))
    fail("coverage.min_scale: expected a value in (0, initial_scale] (", initial_scale, "), got ",
         min_scale);
}

ExecutionRequest coverage_execution_request(const ExecutionRequest& request) {
  ExecutionRequest r = request;
  r.backdrivable = true;
  r.hold_object_while_closing = true;
  return r;
}

CoverageResult run_coverage(ExecutionBackend& backend, const HandModel& hand,
                            const ExecutionSetup& setup, const Eigen::Ref<const Wrenches>& wrenches,
                            const ExecutionRequest& request, const CoverageRequest& coverage,
                            Progress* progress) {
  check_request(request);
  coverage.validate();
  if (wrenches.rows() < 1) fail("wrenches: expected at least one (6,) wrench, got 0 rows");
  detail::require_finite(wrenches, "wrenches");
  check_setup(hand, setup);
  if (!request.backdrivable || !request.hold_object_while_closing)
    fail("request: the coverage protocol runs a backdrivable hand closing on the held object "
         "(coverage_execution_request), got backdrivable ", request.backdrivable,
         ", hold_object_while_closing ", request.hold_object_while_closing);
  for (std::size_t j = 0; j < setup.locked.size(); ++j)
    if (setup.locked[j])
      fail("setup: joint '", hand.joints[j].name, "' is locked; make the setup from "
           "coverage_execution_request(request)");
  bool limited = false;
  for (Eigen::Index j = 0; j < setup.closing_rates.size(); ++j)
    limited = limited || (setup.closing_rates[j] != 0.0 && setup.torque_limits[j] > 0.0);
  if (!limited)
    fail("hand: the coverage protocol needs a force-limited hand, and hand '", hand.name,
         "' has no closing joint with a torque limit (its sidecar's fingers close no joint)");

  const Eigen::Index n = wrenches.rows();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CoverageResult out;
  out.breaking_scales = VectorX::Constant(n, nan);
  out.brackets = MatrixXr::Constant(n, 2, nan);
  out.holds = Eigen::VectorXi::Zero(n);
  out.torque_limits = setup.torque_limits;
  out.fingertip_force = request.fingertip_force;
  out.friction = setup.friction;
  out.object_mass = setup.object_mass;

  ExecutionBackend& b = backend;
  const ObjectPose planned = b.object_pose();  // the planned pose, before any palm clearance
  clear_of_palm(b);
  Driver run(b, setup, request, progress);
  out.internal_step = run.h();
  ExecutionResult closing;
  close_phase(run, request, closing);  // held: the fingers close on the planned pose
  out.close_duration = closing.close_duration;
  // Released into the torque-limited squeeze, settling under the task's gravity policy; the
  // drift is from the planned pose.
  b.set_object_regime(ObjectRegime{false, !request.disturbances_include_gravity, 0.0});
  const long settle_steps = std::max(1L, std::lround(request.settle_time / run.h()));
  for (long i = 0; i < settle_steps; ++i) {
    run.step();
    const auto [d, a] = slip(b.object_pose(), planned);
    out.close_slip_distance = std::max(out.close_slip_distance, d);
    out.close_slip_angle = std::max(out.close_slip_angle, a);
  }
  for (LinkContact& c : b.link_contacts())
    if (c.force > protocol::kMinLinkContactForce) out.pressing_links.push_back(std::move(c));
  // A grasp is at least two links pressing (the planner's own rule): an object left floating
  // untouched where it was planned (no weight: a task whose wrenches carry it) did not drift,
  // and is no grasp either.
  out.executed_as_planned = out.pressing_links.size() >= 2 &&
                            !(out.close_slip_distance > request.close_slip_distance ||
                              out.close_slip_angle > request.close_slip_angle);
  if (!out.executed_as_planned) return out;

  const ObjectPose ref = b.object_pose();
  b.save_state();
  const double inf = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Wrench w = wrenches.row(i).transpose();
    int holds = 0;
    auto held = [&](double s) {
      ++holds;
      return hold_from_snapshot(run, ref, w, s, request, coverage);
    };
    // The bracket: lo held (0: the snapshot itself, which held at rest), hi broke.
    double lo = 0.0, hi = inf, s = coverage.initial_scale;
    if (held(s)) {
      lo = s;
      while (2.0 * lo <= coverage.max_scale) {
        if (!held(2.0 * lo)) {
          hi = 2.0 * lo;
          break;
        }
        lo *= 2.0;
      }
    } else {
      hi = s;
      while (0.5 * hi >= coverage.min_scale) {
        if (held(0.5 * hi)) {
          lo = 0.5 * hi;
          break;
        }
        hi *= 0.5;
      }
    }
    if (std::isfinite(hi))
      for (int k = 0; k < coverage.halvings; ++k) {
        const double mid = 0.5 * (lo + hi);
        (held(mid) ? lo : hi) = mid;
      }
    out.breaking_scales[i] = lo;
    out.brackets(i, 0) = lo;
    out.brackets(i, 1) = hi;
    out.holds[i] = holds;
    if (progress) progress->done.fetch_add(1, std::memory_order_relaxed);
  }
  return out;
}

}  // namespace taskwrench
