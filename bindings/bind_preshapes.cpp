// Default preshapes (preshapes.hpp): the options struct, the rule and its parts, and the scrambled
// Halton sample. taskwrench.planning.default_preshapes is the documented Python face.
#include <taskwrench/grasp_planner.hpp>
#include <taskwrench/preshapes.hpp>

#include "common.hpp"
#include "request_fields.hpp"

namespace taskwrench::bindings {

namespace {

std::array<double, 2> pair_of(const py::handle& value, const char* name) {
  if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value) || py::len(value) != 2)
    fields::refuse(name, "(lo, hi), two numbers", value);
  const py::sequence s = py::reinterpret_borrow<py::sequence>(value);
  return {fields::real(s[0], name), fields::real(s[1], name)};
}

using Options = py::class_<PreshapeOptions>;

/// An int field, set through the checked conversion (the range check is validate()'s).
void integer_field(Options& c, const char* name, int PreshapeOptions::*field) {
  c.def_property(
      name, [field](const PreshapeOptions& o) { return o.*field; },
      [field, name](PreshapeOptions& o, const py::object& v) {
        o.*field = fields::integer(v, name);
      });
}

/// A (lo, hi) field, read back as a tuple.
void range_field(Options& c, const char* name, std::array<double, 2> PreshapeOptions::*field) {
  c.def_property(
      name,
      [field](const PreshapeOptions& o) { return py::make_tuple((o.*field)[0], (o.*field)[1]); },
      [field, name](PreshapeOptions& o, const py::object& v) { o.*field = pair_of(v, name); });
}

}  // namespace

void bind_preshapes(py::module_& m) {
  Options options(m, "PreshapeOptions", R"doc(
How default_preshapes builds a hand's preshapes (the defaults are the planner's).

Attributes
----------
n_free, n_thumb, n_synergy : int >= 1
    Values per free DOF, per thumb DOF, per synergy coefficient (default 3 each).
synergy_range : (lo, hi) float
    Range of each synergy coefficient (default (-1, 1)).
thumb_fractions : (lo, hi) float
    Thumb values span these fractions of each thumb DOF's range (default (0.2, 0.55)).
thumb_values : list of float (rad or m) or None
    Explicit thumb values for every thumb DOF instead of the fractions.
n_preshapes : int >= 1
    Largest grid used as it is; above it, the size of the Halton sample (default 27).
seed : int >= 0
    Seed of the sample (default 0).
)doc");
  options.def(py::init<>()).def(py::init<const PreshapeOptions&>(), py::arg("other"), "A copy.");
  integer_field(options, "n_free", &PreshapeOptions::n_free);
  integer_field(options, "n_thumb", &PreshapeOptions::n_thumb);
  integer_field(options, "n_synergy", &PreshapeOptions::n_synergy);
  integer_field(options, "n_preshapes", &PreshapeOptions::n_preshapes);
  range_field(options, "synergy_range", &PreshapeOptions::synergy_range);
  range_field(options, "thumb_fractions", &PreshapeOptions::thumb_fractions);
  options
      .def_property(
          "seed", [](const PreshapeOptions& o) { return o.seed; },
          [](PreshapeOptions& o, const py::object& v) { o.seed = fields::count(v, "seed"); })
      .def_property(
          "thumb_values",
          [](const PreshapeOptions& o) -> py::object {
            if (!o.thumb_values) return py::none();
            return py::cast(*o.thumb_values);
          },
          [](PreshapeOptions& o, const py::object& v) {
            if (v.is_none()) {
              o.thumb_values.reset();
              return;
            }
            o.thumb_values = std::vector<double>();
            const VectorX values = vector_of(v, "thumb_values", -1, true);
            o.thumb_values->assign(values.data(), values.data() + values.size());
          })
      .def("validate", &PreshapeOptions::validate,
           "Raise ValueError naming the first bad field.")
      .def("__repr__", [](const PreshapeOptions& o) {
        return "<PreshapeOptions n_free=" + std::to_string(o.n_free) +
               " n_thumb=" + std::to_string(o.n_thumb) +
               " n_synergy=" + std::to_string(o.n_synergy) +
               " n_preshapes=" + std::to_string(o.n_preshapes) + " seed=" + std::to_string(o.seed) +
               ">";
      });

  m.def(
      "default_preshapes",
      [](const HandModel& hand, const PreshapeOptions& options) {
        return default_preshapes(hand, options);
      },
      py::arg("hand"), py::arg("options") = PreshapeOptions{}, R"doc(
The hand's default preshapes, (P, n_dofs) float (rad or m): the planner's own default for a request
without preshapes. The documented face with the rule is taskwrench.planning.default_preshapes.
)doc");
  m.def(
      "preshape_grid_size",
      [](const HandModel& hand, const PreshapeOptions& options) {
        return preshape_grid_size(hand, options);
      },
      py::arg("hand"), py::arg("options") = PreshapeOptions{},
      "int: postures in the full preshape grid (before any sampling).");
  m.def(
      "resolve_preshapes",
      [](const HandModel& hand, const PlanRequest& request) {
        const std::vector<VectorX> rows = resolve_preshapes(hand, request);
        MatrixXr out(static_cast<Eigen::Index>(rows.size()), hand.n_dofs());
        for (std::size_t r = 0; r < rows.size(); ++r) {
          if (rows[r].size() != hand.n_dofs())
            throw py::value_error("preshapes[" + std::to_string(r) + "]: expected " +
                                  std::to_string(hand.n_dofs()) +
                                  " values (the hand's DOFs), got " +
                                  std::to_string(rows[r].size()));
          out.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
        }
        return out;
      },
      py::arg("hand"), py::arg("request"),
      "(P, n_dofs) float: the preshapes a search of `request` on `hand` tries (the request's, "
      "else the hand's default_preshapes with the request's seed).");
  m.def(
      "preshape_box",
      [](const HandModel& hand, const PreshapeOptions& options) {
        const PreshapeBox box = preshape_box(hand, options);
        py::dict out;
        out["dofs"] = box.dofs;
        out["lower"] = box.lower;
        out["upper"] = box.upper;
        out["base"] = box.base;
        return out;
      },
      py::arg("hand"), py::arg("options") = PreshapeOptions{},
      "dict: dofs (the grid's axes: free DOFs, then thumb DOFs), lower and upper (per axis, rad "
      "or m: the box the preshapes span) and base ((n_dofs,): the posture of the other DOFs).");
  m.def("free_dofs", &free_dofs, py::arg("hand"),
        "list of int: DOFs below the palm that no non-thumb finger closes and the thumb does not "
        "hold (the Barrett spread): the search must choose them.");
  m.def("dofs_below_palm", &dofs_below_palm, py::arg("hand"),
        "list of int: DOFs that move a link below the palm (a mimic counts for its leader).");
  m.def("finger_closing_rates", &finger_closing_rates, py::arg("hand"),
        "(n_dofs,) float: the closing rate of each DOF summed over the non-thumb fingers.");
  m.def(
      "scrambled_halton",
      [](const py::object& n, const py::object& dims, const py::object& seed) {
        const std::uint64_t count = fields::count(n, "n");
        const int d = fields::integer(dims, "dims");
        const std::uint64_t s = fields::count(seed, "seed");
        return scrambled_halton(static_cast<std::size_t>(count), d, s);
      },
      py::arg("n"), py::arg("dims"), py::arg("seed") = 0, R"doc(
(n, dims) float in [0, 1): a scrambled Halton sequence (prime bases, a seeded random permutation
of the digits per dimension and digit position). Deterministic per seed; not scipy's bits.
)doc");
}

}  // namespace taskwrench::bindings
