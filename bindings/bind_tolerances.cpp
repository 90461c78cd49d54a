// The numerical tolerances of the C++ core that Python code also applies (so that both sides of
// a check agree), and the shared defaults that belong to no request object. Read by
// taskwrench.tolerances; each value is defined once, in cpp/src/tolerances.hpp.
#include <taskwrench/mass_properties.hpp>

#include "../cpp/src/tolerances.hpp"
#include "common.hpp"

namespace taskwrench::bindings {

void bind_tolerances(py::module_& m) {
  namespace tol = taskwrench::detail::tol;
  py::dict t;
  t["zero_length"] = tol::kZeroLength;
  t["zero_sidecar_vector"] = tol::kZeroSidecarVector;
  t["parallel_relative"] = tol::kParallelRelative;
  t["rigid_rotation"] = tol::kRigidRotation;
  t["homogeneous_row"] = tol::kHomogeneousRow;
  t["unit_quaternion"] = tol::kUnitQuaternion;
  t["rate_product_slack"] = tol::kRateProductSlack;
  t["sample_count_slack"] = tol::kSampleCountSlack;
  t["small_angle"] = tol::kSmallAngle;
  t["small_angle_quaternion"] = tol::kSmallAngleQuaternion;
  t["palm_clear"] = tol::kPalmClear;
  // The dict is the native tolerances by their names in tolerances.hpp (kZeroLength ->
  // "zero_length"); taskwrench.tolerances documents each and is the way to read them.
  m.attr("TOLERANCES") = t;
  m.attr("DEFAULT_DENSITY") = kDefaultDensity;
}

}  // namespace taskwrench::bindings
