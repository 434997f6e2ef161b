#pragma once
// Compile-time capacities of the balance library. Every workspace is sized from these at
// configure time; inputs beyond them are rejected with a status, never truncated.

namespace balance {

inline constexpr int kMaxContactPoints = 32;
inline constexpr int kMaxAccelerations = 8;
inline constexpr int kMinFrictionSides = 3;
// BALANCE_MAX_FRICTION_SIDES: a wider build for studies only (tests/bench links a copy of the
// library with 64 sides for the paper's linearization figure); never mix two widths in one
// program.
#ifdef BALANCE_MAX_FRICTION_SIDES
inline constexpr int kMaxFrictionSides = BALANCE_MAX_FRICTION_SIDES;
#else
inline constexpr int kMaxFrictionSides = 16;
#endif
inline constexpr int kDefaultFrictionSides = 8;
inline constexpr int kMaxComBoundRows = 16;

// Joint LP of the projection method: 6 equilibrium rows and one normal-force row per contact
// and acceleration, plus the CoM bounds; one column per cone generator and 3 for the CoM.
inline constexpr int kMaxJointLpRows =
    6 * kMaxAccelerations + kMaxContactPoints * kMaxAccelerations + kMaxComBoundRows;
inline constexpr int kMaxJointLpCols =
    kMaxContactPoints * kMaxAccelerations * kMaxFrictionSides + 3;

// Vertices / faces of the polytopes the algorithms build (inner, outer, exact region).
inline constexpr int kMaxPolygonVertices = 1024;  // one cross-section, before simplification
inline constexpr int kMaxRegionHalfspaces = kMaxAccelerations * 512 + kMaxComBoundRows;
inline constexpr int kMaxHullPoints = 4608;  // points of one incremental 3D hull

}  // namespace balance
