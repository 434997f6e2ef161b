#pragma once
// A robot the programs run, from a folder of files (hrp4-controller --robot DIR; models/README.md):
//   DIR/<name>.urdf        the robot (the project's URDF reader, wbc/urdf_document.hpp)
//   DIR/<name>.rsdf        its contact surfaces; the controller uses the planar surfaces
//                          RightFoot, LeftFoot, RightHand, LeftHand (mc_rtc's names)
//   DIR/<name>.robot.xml   what the files above do not say: the frames of the sensors and
//                          soles, the half-sitting posture, where the scene is for this robot,
//                          the base height that counts as a fall
// where <name> is the folder's own name (models/jvrc1 -> jvrc1.urdf). Configure time only
// (tinyxml2, allocates).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "wbc/model.hpp"
#include "wbc/surfaces.hpp"

namespace hrp4 {

struct PostureAngle {
  std::string joint;
  double degrees = 0.0;
};

// Placement of the scenarios' scene for this robot (world frame, soles' midpoint at the origin):
// the table top height, the right palm's target on it, the box's near side (its centre height).
struct SceneLayout {
  double table_height_m = 0.70;
  double right_palm_x_m = 0.40, right_palm_y_m = -0.30;
  double box_side_x_m = 0.40, box_y_m = 0.30, box_z_m = 0.85;
  // Where the palms' approaches end, off the table and the box side (optional; 0: the scenario
  // file's approach_offset_m). A robot whose arm barely reaches its table needs a lower one.
  double palm_approach_offset_m = 0.0;
};

struct RobotConfig {
  std::string name;  // the folder's name
  std::string urdf_path, rsdf_path, config_path;
  std::string imu_frame;
  std::array<std::string, 2> sole_frames;  // right, left: flat on the floor at reset
  std::array<std::string, 4> ft_frames;    // right ankle, left ankle, right wrist, left wrist
  std::vector<PostureAngle> half_sitting;  // unlisted joints at zero
  SceneLayout scene;
  // The root link's height below which the robot has fallen (summaries only; <fall>).
  double fall_height_m = 0.45;
};

enum class RobotStatus : uint8_t {
  kOk,
  kNoFolder,     // DIR is not a folder
  kConfigError,  // DIR/<name>.robot.xml missing, not XML, or a missing / bad element
  kUrdfError,    // the URDF does not load (the message has the reader's)
  kRsdfError,
  kMissingFrame,    // a frame named by the config is not in the URDF
  kMissingJoint,    // a posture joint is not in the URDF
  kMissingSurface,  // one of the four surfaces is absent
};

[[nodiscard]] const char* to_string(RobotStatus status);

struct RobotError {
  RobotStatus status = RobotStatus::kOk;
  char message[320] = {};
};

// Reads DIR/<name>.robot.xml and fills the paths (the files themselves are not read).
[[nodiscard]] RobotStatus read_robot_config(const char* dir, RobotConfig& config,
                                            RobotError* error = nullptr);

// read_robot_config, then the URDF into `model` and the RSDF into `surfaces`, and checks every
// frame, posture joint and surface the config and the controller name.
[[nodiscard]] RobotStatus load_robot(const char* dir, RobotConfig& config, wbc::Model& model,
                                     wbc::SurfaceSet& surfaces, RobotError* error = nullptr);

// The bundled HRP-4's folder (share/hrp4_balance/models/hrp4, hrp4/data_dir.hpp).
[[nodiscard]] std::string default_robot_dir();
// `dir` when it is a folder; else the data directory's `dir` or `models/<dir>` when one of them
// is (so that "models/jvrc1" and "jvrc1" work from any working directory); else `dir`.
[[nodiscard]] std::string find_robot_dir(const std::string& dir);

// Sets `q` to the config's half-sitting (unlisted joints zero) and places the base so that the
// right sole is flat (its frame parallel to the world's) and the midpoint of the two sole
// centres is at the world origin. False when a posture joint or a sole frame is missing.
[[nodiscard]] bool set_half_sitting(const wbc::Model& model, const RobotConfig& config,
                                    wbc::Configuration& q);

}  // namespace hrp4
