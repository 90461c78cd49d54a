#include "qhull_backend.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <taskwrench/errors.hpp>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace taskwrench::detail {

namespace {

// Qhull reports through a FILE*: give it an in-memory stream so nothing reaches the terminal and
// the text can travel in the exception.
class CapturedStream {
 public:
  CapturedStream() { file_ = open_memstream(&buffer_, &size_); }
  ~CapturedStream() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  CapturedStream(const CapturedStream&) = delete;
  CapturedStream& operator=(const CapturedStream&) = delete;
  FILE* file() const { return file_; }
  std::string text() {
    if (!file_) return {};
    std::fflush(file_);
    return std::string(buffer_ ? buffer_ : "", size_);
  }

 private:
  FILE* file_ = nullptr;
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
};

// Computes total volume; qh_getarea may call qh_errexit, which longjmps here. No object with a
// destructor lives in this frame, so the jump is safe.
bool compute_volume(qhT* qh, double* volume) {
  qh->NOerrexit = False;
  if (setjmp(qh->errexit)) {
    qh->NOerrexit = True;
    return false;
  }
  qh_getarea(qh, qh->facet_list);
  *volume = qh->totvol;
  qh->NOerrexit = True;
  return true;
}

struct Attempt {
  int exitcode = 0;
  std::string message;
};

Attempt run_qhull(const MatrixXr& points, bool want_volume, const char* options, Hull* out) {
  const int dim = static_cast<int>(points.cols());
  const int count = static_cast<int>(points.rows());
  std::vector<coordT> coords(points.data(), points.data() + points.size());  // row-major
  std::string command = std::string("qhull ") + options;

  CapturedStream errors;
  qhT qh_state;
  qhT* qh = &qh_state;
  qh_zero(qh, errors.file());
  Attempt attempt;
  attempt.exitcode = qh_new_qhull(qh, dim, count, coords.data(), False, command.data(), nullptr,
                                  errors.file());
  if (attempt.exitcode == 0) {
    int facet_count = 0;
    facetT* facet;
    FORALLfacets { ++facet_count; }
    out->normals.resize(facet_count, dim);
    out->offsets.resize(facet_count);
    int k = 0;
    FORALLfacets {
      for (int d = 0; d < dim; ++d) out->normals(k, d) = facet->normal[d];
      out->offsets[k] = -facet->offset;  // Qhull: normal . x + offset <= 0 inside
      ++k;
    }
    if (want_volume && !compute_volume(qh, &out->volume)) attempt.exitcode = qh_ERRqhull;
  }
  if (attempt.exitcode != 0) attempt.message = errors.text();
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  return attempt;
}

}  // namespace

Hull convex_hull(const MatrixXr& points, bool want_volume, bool joggle) {
  Hull hull;
  Attempt first = run_qhull(points, want_volume, joggle ? "QJ" : "", &hull);
  hull.joggled = joggle;
  if (first.exitcode == 0) return hull;
  const bool precision = first.exitcode == qh_ERRprec || first.exitcode == qh_ERRsingular ||
                         first.exitcode == qh_ERRtopology || first.exitcode == qh_ERRwide;
  if (!precision)
    throw QhullError("Qhull failed on " + std::to_string(points.rows()) + " points in " +
                     std::to_string(points.cols()) + "-D (exit code " +
                     std::to_string(first.exitcode) + "): " + first.message);
  // Nearly coincident points (several contacts on one patch) can make Qhull's merging give up:
  // first allow its wide merges ('Q12', still exact input), then joggle the input ('QJ').
  Attempt second = run_qhull(points, want_volume, "Q12", &hull);
  if (second.exitcode == 0) return hull;
  Attempt third = run_qhull(points, want_volume, "QJ", &hull);
  if (third.exitcode == 0) {
    hull.joggled = true;
    return hull;
  }
  throw QhullError("Qhull failed on " + std::to_string(points.rows()) + " points in " +
                   std::to_string(points.cols()) + "-D (also with Q12 and QJ): " +
                   first.message + second.message + third.message);
}

}  // namespace taskwrench::detail
