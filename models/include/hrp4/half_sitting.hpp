#pragma once
// HRP-4's half-sitting posture as a plain table (no wbc dependency), so that programs that only
// need the joint angles (the CAN joint-driver emulator in sim/) share it with hrp4.hpp's
// set_half_sitting(). Joints not listed are at zero. Hip + knee + ankle pitch = 0, so the soles
// stay parallel to the waist; the base is placed by whoever resets the world (soles flat, their
// midpoint at the origin).
#include <array>

namespace hrp4::posture {

struct JointAngleDeg {
  const char* joint;
  double degrees;
};

// Knees bent, trunk slightly forward, arms relaxed away from the body.
inline constexpr std::array<JointAngleDeg, 11> kHalfSitting = {{
    {"R_HIP_P", -22.0},
    {"R_KNEE_P", 41.0},
    {"R_ANKLE_P", -19.0},
    {"L_HIP_P", -22.0},
    {"L_KNEE_P", 41.0},
    {"L_ANKLE_P", -19.0},
    {"CHEST_P", 8.0},
    {"R_SHOULDER_R", -10.0},
    {"L_SHOULDER_R", 10.0},
    {"R_ELBOW_P", -30.0},
    {"L_ELBOW_P", -30.0},
}};

}  // namespace hrp4::posture
