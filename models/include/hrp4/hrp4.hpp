#pragma once
// HRP-4-class humanoid description shipped with the product (models/hrp4/: our own URDF and
// RSDF, see models/hrp4/README.md): file locations, frame and surface names, the half-sitting
// posture and a one-call loader. Configure time only (the loader allocates through tinyxml2).
#include <array>
#include <cstdint>

#include "hrp4/half_sitting.hpp"
#include "wbc/model.hpp"
#include "wbc/surfaces.hpp"

namespace hrp4 {

// Paths of the bundled files, under the data directory found at run time (hrp4/data_dir.hpp).
[[nodiscard]] const char* default_urdf_path();
[[nodiscard]] const char* default_rsdf_path();

inline constexpr int kNumJoints = 34;
// The joint index order of the model (= order of the movable joints in hrp4.urdf).
inline constexpr std::array<const char*, kNumJoints> kJointNames = {
    "R_HIP_Y",      "R_HIP_R",      "R_HIP_P",      "R_KNEE_P",     "R_ANKLE_P",    "R_ANKLE_R",
    "L_HIP_Y",      "L_HIP_R",      "L_HIP_P",      "L_KNEE_P",     "L_ANKLE_P",    "L_ANKLE_R",
    "CHEST_P",      "CHEST_Y",      "NECK_Y",       "NECK_P",       "R_SHOULDER_P", "R_SHOULDER_R",
    "R_SHOULDER_Y", "R_ELBOW_P",    "R_WRIST_Y",    "R_WRIST_P",    "R_WRIST_R",    "R_HAND_J0",
    "R_HAND_J1",    "L_SHOULDER_P", "L_SHOULDER_R", "L_SHOULDER_Y", "L_ELBOW_P",    "L_WRIST_Y",
    "L_WRIST_P",    "L_WRIST_R",    "L_HAND_J0",    "L_HAND_J1"};

// Frames of the URDF (massless links on fixed joints). Soles and palms: z is the direction of
// the contact force on the robot (out of the contact, into the link), as the RSDF surfaces.
inline constexpr const char* kBody = "BODY";  // waist, floating base
inline constexpr const char* kRightSole = "R_SOLE";
inline constexpr const char* kLeftSole = "L_SOLE";
inline constexpr const char* kRightPalm = "R_PALM";
inline constexpr const char* kLeftPalm = "L_PALM";
inline constexpr const char* kRightAnkleFt = "R_ANKLE_FT";
inline constexpr const char* kLeftAnkleFt = "L_ANKLE_FT";
inline constexpr const char* kRightWristFt = "R_WRIST_FT";
inline constexpr const char* kLeftWristFt = "L_WRIST_FT";
inline constexpr const char* kImu = "IMU";

// Planar contact surfaces of hrp4.rsdf (each also becomes a model frame of the same name).
inline constexpr const char* kRightFootSurface = "RightFoot";
inline constexpr const char* kLeftFootSurface = "LeftFoot";
inline constexpr const char* kRightHandSurface = "RightHand";
inline constexpr const char* kLeftHandSurface = "LeftHand";

// Half-sitting (hrp4/half_sitting.hpp, a plain table that programs without wbc share).
using posture::JointAngleDeg;
using posture::kHalfSitting;

// Sets `q` to the half-sitting posture (size n_joints, unlisted joints zero) and places the base
// so that the right sole is flat (its frame parallel to the world's) and the midpoint of the
// two sole centres is at the world origin (both soles on z = 0 for this symmetric posture).
// False (q unspecified) when a listed joint or a sole frame is missing from `model`.
[[nodiscard]] bool set_half_sitting(const wbc::Model& model, wbc::Configuration& q);

enum class LoadStatus : uint8_t {
  kOk,
  kUrdfError,       // wbc::load_urdf_file failed
  kRsdfError,       // wbc::load_rsdf_file failed
  kWrongJoints,     // not the 34 joints of kJointNames in that order
  kMissingFrame,    // one of the frames above is absent
  kMissingSurface,  // one of the four surfaces is absent
};

[[nodiscard]] const char* to_string(LoadStatus status);

// Loads the URDF into `model` and the RSDF surfaces into `surfaces` (nullptr: the bundled
// files), then checks the joint order, the frames and the surfaces listed above.
[[nodiscard]] LoadStatus load_hrp4(wbc::Model& model, wbc::SurfaceSet& surfaces,
                                   const char* urdf_path = nullptr,
                                   const char* rsdf_path = nullptr);

}  // namespace hrp4
