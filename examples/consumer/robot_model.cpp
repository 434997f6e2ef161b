// Loads the installed robot description (its path is the first argument, e.g.
// ${hrp4_balance_DATA_DIR}/models/hrp4/hrp4.urdf) with hrp4_balance::wbc_loaders and checks
// it against the figures its README documents: 34 joints, 39.00 kg in total. Also built
// against hrp4_balance::sim and hrp4_balance::hal_can_master, so that their headers and link
// interfaces (ODE, tinyxml2) are exercised from the installed package.
#include <cmath>
#include <cstdio>
#include <memory>

#include "hal/can/can_robot_hal.hpp"
#include "sim/sim_robot_hal.hpp"
#include "wbc/model.hpp"
#include "wbc/urdf_loader.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: robot_model URDF\n");
    return 2;
  }
  auto model = std::make_unique<wbc::Model>();
  wbc::UrdfError error;
  if (wbc::load_urdf_file(argv[1], *model, &error) != wbc::UrdfStatus::kOk) {
    std::fprintf(stderr, "%s: %s\n", argv[1], error.message);
    return 1;
  }
  const bool joints_ok = model->n_joints == 34;
  const bool mass_ok = std::abs(model->total_mass_kg - 39.00) < 0.005;
  std::printf("%s: %d joints (34 expected) %s, %.3f kg (39.00 expected) %s\n", argv[1],
              model->n_joints, joints_ok ? "ok" : "FAILED", model->total_mass_kg,
              mass_ok ? "ok" : "FAILED");
  return joints_ok && mass_ok ? 0 : 1;
}
