// The default preshapes of a hand (paper section 2.6, "the remaining hand DOFs"): the postures the
// search tries at every thumb site, direction and pitch. One rule, used by the planner when a
// request has no preshapes and bound for Python (taskwrench.planning.default_preshapes).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <taskwrench/hand_model.hpp>
#include <taskwrench/types.hpp>
#include <vector>

namespace taskwrench {

/// How the default preshapes are built (see default_preshapes for the rule).
struct PreshapeOptions {
  int n_free = 3;     ///< values per free DOF (>= 1)
  int n_thumb = 3;    ///< values per thumb DOF (>= 1)
  int n_synergy = 3;  ///< values per synergy coefficient (>= 1)
  /// Range of each synergy coefficient (finite, lo <= hi); the basis rows are unit vectors in
  /// joint space (rad).
  std::array<double, 2> synergy_range{-1.0, 1.0};
  /// Thumb flexion as fractions of each thumb DOF's range. The thumb is placed, not closed (its
  /// pad sits on the site), so its flexion must come from the preshape; 0.2 to 0.55 of the
  /// Barrett F3 range (0.49 to 1.34 rad) curls the thumb round a pencil-sized shaft.
  std::array<double, 2> thumb_fractions{0.2, 0.55};
  /// Explicit thumb values (rad or m, finite, at least one), used for every thumb DOF (clamped
  /// to its limits) instead of the fractions.
  std::optional<std::vector<double>> thumb_values;
  /// Largest grid used as it is; above it, the size of the low-discrepancy sample (>= 1).
  /// 27 = 3^3, the grid of a hand with three free DOFs.
  int n_preshapes = 27;
  std::uint64_t seed = 0;  ///< seed of the sample

  /// Throws InvalidArgument naming the field, what was expected and what came.
  void validate() const;
};

/// Actuated DOFs that move a link below the palm, ascending (a wrist or an arm above the palm
/// only moves the palm, and the wrist pose follows from the thumb anyway). A mimic joint counts
/// for its leader's DOF. Empty for a kinematics-only model (no palm).
std::vector<int> dofs_below_palm(const HandModel& hand);

/// Actuated DOFs of the thumb chain, palm first.
std::vector<int> thumb_dofs(const HandModel& hand);

/// DOFs below the palm that neither a non-thumb finger closes nor the thumb chain holds (e.g. the
/// Barrett spread), ascending: the search must choose them, since closing never moves them.
std::vector<int> free_dofs(const HandModel& hand);

/// (n_dofs,) the closing rate of each DOF summed over the non-thumb fingers (a finger that closes
/// a thumb DOF is the thumb's own finger: the thumb is placed, not closed).
VectorX finger_closing_rates(const HandModel& hand);

/// The box the preshapes span, for a hand without synergies: the grid's axes (the free DOFs
/// ascending, then the thumb DOFs), each between its smallest and largest grid value, and the
/// posture of every other DOF (the grid's rows start from it). The sample branch of
/// default_preshapes draws in this box; the optimiser searches it.
struct PreshapeBox {
  std::vector<int> dofs;  ///< the axes' DOFs
  VectorX lower, upper;   ///< (axes,) rad or m
  VectorX base;           ///< (n_dofs,) rad or m
};
PreshapeBox preshape_box(const HandModel& hand, const PreshapeOptions& options = {});

/// Postures of the full grid before any sampling: n_synergy^min(2, k) for a hand with k
/// synergies, else the product of the axis sizes (n_free per free DOF, n_thumb or the number
/// of thumb_values per thumb DOF). Saturates at SIZE_MAX.
std::size_t preshape_grid_size(const HandModel& hand, const PreshapeOptions& options = {});

/// The default preshapes, (P, n_dofs) actuated values (rad or m) inside the joint limits:
///
/// * a hand with postural synergies (Shadow): the product grid of the first two synergy
///   coefficients (n_synergy values each, evenly over synergy_range; further coefficients 0),
///   turned into postures by synergy_posture (clamped to the limits); duplicate postures (two
///   coefficient pairs clamped to the same posture) are dropped and the rows sorted ascending,
///   lexicographically;
/// * otherwise: every free DOF on n_free evenly spaced values over its range, times every thumb
///   DOF on n_thumb values evenly spaced over thumb_fractions of its range (or thumb_values);
///   the last axis varies fastest. DOFs the fingers close start open: at the lower limit when
///   they close upwards, at the upper when they close downwards; DOFs above the palm stay as
///   near 0 as their limits allow; an infinite start becomes 0;
/// * when that grid has more than n_preshapes postures (it grows as 3^n: 6,561 for eight free
///   DOFs), n_preshapes points of scrambled_halton(seed) over the same box (each axis between
///   its smallest and largest grid value) instead, the other DOFs as in the grid.
///
/// "Evenly spaced" is numpy.linspace's arithmetic (start + i * step, the last value exactly the
/// stop), so the grid is bit for bit the one the Python package computed before this rule moved
/// here. Throws InvalidArgument for options that fail validate().
MatrixXr default_preshapes(const HandModel& hand, const PreshapeOptions& options = {});

/// n points of a scrambled Halton sequence in [0, 1)^dims. Dimension j uses the j-th prime b as
/// its base: point i is the radical inverse of i with every digit position's digit passed
/// through its own random permutation of {0, .., b-1} (a random digit permutation per
/// dimension and position, drawn by seeded Fisher-Yates from the core's SplitMix64; enough
/// positions for double precision). Permuting digits keeps the Halton stratification (the first
/// b^m points of dimension j fall one in each interval [k b^-m, (k+1) b^-m)) and removes the
/// correlations between high dimensions of the plain sequence. Deterministic per seed on every
/// platform; not the same bits as scipy.stats.qmc.Halton (which permutes differently).
/// Throws InvalidArgument for dims < 1.
MatrixXr scrambled_halton(std::size_t n, int dims, std::uint64_t seed);

}  // namespace taskwrench
