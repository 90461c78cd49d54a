// Argument checks shared by the sources: each throws InvalidArgument naming the argument, what was
// expected and what came.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <taskwrench/errors.hpp>

namespace taskwrench::detail {

template <typename... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  throw InvalidArgument(out.str());
}

template <typename Derived>
void require_finite(const Eigen::DenseBase<Derived>& values, const char* name) {
  for (Eigen::Index r = 0; r < values.rows(); ++r)
    for (Eigen::Index c = 0; c < values.cols(); ++c)
      if (!std::isfinite(values(r, c)))
        fail(name, ": expected finite values, got ", values(r, c), " at row ", r,
             values.cols() > 1 ? (", column " + std::to_string(c)) : std::string());
}

inline void require_positive(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0.0))
    fail(name, ": expected a finite value > 0, got ", value);
}

}  // namespace taskwrench::detail
