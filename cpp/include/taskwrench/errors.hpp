// Typed errors. InvalidArgument becomes ValueError in Python; the others derive from
// taskwrench.TaskwrenchError (a RuntimeError).
#pragma once

#include <stdexcept>
#include <string>

namespace taskwrench {

/// Base of every error taskwrench raises on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An argument has the wrong shape, a non-finite value, or an impossible value. The message names
/// the argument, what was expected and what came.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// Qhull failed; the message carries Qhull's own text (Qhull never prints to the terminal).
class QhullError : public Error {
 public:
  using Error::Error;
};

/// Work stopped early because the caller asked it to (for example Ctrl-C from Python).
class Cancelled : public Error {
 public:
  using Error::Error;
};

}  // namespace taskwrench
