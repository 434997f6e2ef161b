#pragma once
// Compile-time capacities of the whole-body controller. Every buffer of wbc/ is sized from
// these; a model or a task set that does not fit is rejected at configure time with a status.

namespace wbc {

// Actuated joints (revolute or prismatic). HRP-4: 34, HRP-4C: 42, JVRC-1: 44.
inline constexpr int kMaxJoints = 48;
// Generalized velocity: 6 for the floating base plus one per actuated joint.
inline constexpr int kMaxDof = kMaxJoints + 6;
// Moving bodies: the floating base plus one per actuated joint (fixed joints are merged).
inline constexpr int kMaxBodies = kMaxJoints + 1;
// Named frames: one per URDF link (moving or merged by a fixed joint) plus user frames.
inline constexpr int kMaxFrames = 96;
// Characters of a link, joint or frame name, including the terminating zero.
inline constexpr int kMaxNameLength = 48;

}  // namespace wbc
