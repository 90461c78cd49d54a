// Private: the numerical tolerances of the C++ core, named, in one place. Each says what it
// guards and why its size is right; a tolerance that changes a result (not only an error
// message) is marked so. Physical parameters (masses, margins, step sizes) stay with their code.
#pragma once

namespace taskwrench::detail::tol {

// --- input checks: what counts as bad input ---------------------------------------------------
/// A direction, normal or axis shorter than this is zero. Real inputs are unit vectors or
/// millimetre-scale offsets (>= 1e-6); rounding of a unit vector is ~1e-16.
inline constexpr double kZeroLength = 1e-12;
/// A sidecar's thumb vector shorter than this is zero (unit vectors written with a few digits).
inline constexpr double kZeroSidecarVector = 1e-9;
/// A tangent whose part orthogonal to its normal is below this fraction of its length is
/// parallel to the normal (the tangent frame it defines would be noise).
inline constexpr double kParallelRelative = 1e-9;
/// Largest |R^T R - I| of a rotation given by a caller: poses written to JSON or computed in
/// single precision (7 digits) pass, a scaled or sheared matrix does not.
inline constexpr double kRigidRotation = 1e-6;
/// Largest deviation of a pose's last row from (0, 0, 0, 1).
inline constexpr double kHomogeneousRow = 1e-9;
/// Largest | |q| - 1 | of a quaternion knot: tighter than a tracker's round-off on purpose,
/// since callers (the Python loader) normalise measured data before it gets here.
inline constexpr double kUnitQuaternion = 1e-6;
/// Relative asymmetry |M - M^T| / max|M| above which a matrix is not symmetric, and the
/// relative negative eigenvalue below which it is not positive semi-definite: rounding of an
/// assembled inertia or shape matrix is ~1e-15 relative.
inline constexpr double kSymmetricRelative = 1e-9;
inline constexpr double kPsdRelative = 1e-9;
/// Relative distance from a whole number within which a ratio of periods counts as whole.
inline constexpr double kWholeNumberRelative = 1e-9;
/// Slack on products of periods and rates (a 0.5 ms step at 2 kHz is exactly 1 but need not be
/// in floating point). Changes results: it decides sample counts.
inline constexpr double kRateProductSlack = 1e-12;
inline constexpr double kSampleCountSlack = 1e-9;
/// A volume below this fraction of the cube of the bounding-box diagonal is numerically nothing
/// (a flat or collapsed mesh).
inline constexpr double kFlatVolumeRelative = 1e-12;

// --- geometry ---------------------------------------------------------------------------------
/// Below this |determinant| a ray is parallel to a triangle (no crossing).
inline constexpr double kRayParallel = 1e-300;
/// Subtracted from GJK's hull distance so that the lower bound holds despite GJK's stopping
/// tolerance (m).
inline constexpr double kHullBoundSlack = 1e-6;
/// A contact point within kFeatureRelative x the triangle's longest edge + kFeatureAbsolute (m)
/// of an edge or vertex touches that feature (rounding of Bullet's closest points).
inline constexpr double kFeatureRelative = 1e-6;
inline constexpr double kFeatureAbsolute = 1e-9;
/// Extra reach (m) of the broadphase query and of the release bisection, so that a point exactly
/// at the query distance is not lost to rounding.
inline constexpr double kQuerySlack = 1e-9;
/// Grid (m) of the in-plane coordinates on which a contact patch's corners are decided: points
/// within it of the chord of their neighbours are not corners. Far above rounding of
/// coordinates (~1e-17 m: a flush line contact has all its points at one u up to 1 ulp), far
/// below the millimetre size of a patch. Changes results: it decides which contacts stay.
inline constexpr double kPatchGrid = 1e-9;
/// Band (m) within which a shape's feature lies flush with a triangle's along the contact normal:
/// triangle vertices within it of the triangle's highest point, and shape points within it of
/// the shape's lowest, make the two features whose overlap is reported (both ends of a line
/// contact, every corner of a face contact). Far above the error of Bullet's normal times a
/// feature's size (~1e-12 m), far below a visible tilt (1 um over a 20 mm link is 0.003 deg).
/// Changes results: it decides whether a contact is a point or a patch.
inline constexpr double kFlushBand = 1e-6;
/// Band (m) and angle (rad) of the first reading of a flush contact, with Bullet's normal: wide
/// enough for its error (~5e-5 rad, measured, times a 50 mm link), so that the exact normal of
/// the flat feature found (within kFlushAngle of Bullet's) can replace it before the
/// kFlushBand reading decides.
inline constexpr double kFlushSearch = 1e-5;
inline constexpr double kFlushAngle = 1e-3;
/// Grid (m; unitless for normals) of the keys that order contacts before they are clustered, so
/// that the clusters do not depend on the order of the mesh's triangles or of Bullet's visits:
/// values that differ by rounding (~1e-17) tie on it, and ties fall to the next key.
inline constexpr double kOrderGrid = 1e-9;

// --- planner ----------------------------------------------------------------------------------
/// A thumb direction within this (unit vectors) of the vertex normal gives no tangent frame:
/// the candidate is a bad placement. Changes results: it rejects candidates.
inline constexpr double kDegenerateDirection = 1e-6;
/// Floors of conservative advancement: the smallest speed bound (m per unit t) and the smallest
/// step, as a fraction of the path length, so that grazing motions still progress.
inline constexpr double kMinAdvanceSpeed = 1e-9;
inline constexpr double kMinAdvanceStep = 1e-6;

// --- the branch-and-bound screen (see planner_ranking.hpp for the derivation) ---------------
/// Padding of the support bounds, relative to max |p_j|: covers Qhull's joggle up to four
/// escalations.
inline constexpr double kScreenSupportPad = 1e-6;
/// Relative margins of the bounds on k, k_m and epsilon (far above rounding).
inline constexpr double kScreenRelative = 1e-6;
/// Margin of a weighted Q bound (weights are summed in another order than CoverageCurve's).
inline constexpr double kScreenWeightedQ = 1e-12;
/// The local descent on the thinnest support stops below this step (unit directions).
inline constexpr double kScreenMinStep = 1e-4;
/// Guards a division by the norm of a primitive wrench.
inline constexpr double kTinyNorm = 1e-300;

// --- simulation -------------------------------------------------------------------------------
/// Rotation vectors (rad) below this are the identity; quaternion vector parts below
/// kSmallAngleQuaternion use the small-angle limit of the log map.
inline constexpr double kSmallAngle = 1e-15;
inline constexpr double kSmallAngleQuaternion = 1e-12;
/// An object overlapping the palm by less than this (m) is clear of it.
inline constexpr double kPalmClear = 1e-6;

}  // namespace taskwrench::detail::tol
