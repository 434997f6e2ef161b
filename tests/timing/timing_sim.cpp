// Instruction counts of one ODE substep (1 ms) of the simulator, HRP-4 standing in
// half-sitting on the firmware's compliant servos (100 x effort N m/rad) with the table and the
// box: 20 substeps counted after 300 ms of settling. The simulation's own speed, not the
// controller's.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "callgrind_count.hpp"
#include "sim/physics_world.hpp"
#include "sim_robot_fixture.hpp"

int main(int argc, char** argv) {
  if (argc != 2 || std::strcmp(argv[1], "sim_substep") != 0) {
    std::fprintf(stderr, "usage: %s sim_substep\n", argv[0]);
    return 2;
  }
  sim::SceneConfig c;
  c.robot = test_support::sim_robot(TIMING_HRP4_URDF);
  c.servo.stiffness_per_effort_per_rad = 100.0;
  sim::PhysicsWorld w;
  if (w.create(c) != sim::Status::kOk) return 1;
  std::vector<double> q(static_cast<std::size_t>(w.num_joints()), 0.0);
  const struct {
    const char* name;
    double deg;
  } half_sitting[] = {{"R_HIP_P", -22},   {"R_KNEE_P", 41},      {"R_ANKLE_P", -19},
                      {"L_HIP_P", -22},   {"L_KNEE_P", 41},      {"L_ANKLE_P", -19},
                      {"CHEST_P", 8},     {"R_SHOULDER_R", -10}, {"L_SHOULDER_R", 10},
                      {"R_ELBOW_P", -30}, {"L_ELBOW_P", -30}};
  for (const auto& e : half_sitting)
    q[static_cast<std::size_t>(w.joint_index(e.name))] = e.deg * M_PI / 180.0;
  if (w.reset(q) != sim::Status::kOk || w.set_joint_commands(q) != sim::Status::kOk) return 1;
  if (w.step(300) != sim::Status::kOk) return 1;
  sim::Status st = sim::Status::kOk;
  int max_contacts = 0, max_rows = 0;
  for (int i = 0; i < 20; ++i) {
    timing::count("sim_substep", [&] { st = w.step(1); });
    if (st != sim::Status::kOk) return 1;
    max_contacts = std::max(max_contacts, w.num_contacts());
    max_rows = std::max(max_rows, w.constraint_rows());
  }
  timing::info("sim_substep", "contacts_max", max_contacts);
  timing::info("sim_substep", "constraint_rows_max", max_rows);
  return 0;
}
