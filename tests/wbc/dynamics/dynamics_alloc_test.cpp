// (9) A full control-cycle update (kinematics, M, h, CoM, centroidal, frame queries, inverse
// dynamics, integration) makes no heap allocation.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "dynamics_test_models.hpp"

namespace wbc::test {
namespace {

void full_update(const Model& model, Data& data, Configuration& q, const VectorV& v,
                 const VectorV& a, Matrix6V& jac, VectorV& tau, double& sink) {
  if (forward_kinematics(model, data, q, v) != DynamicsStatus::kOk) sink += 1e9;
  compute_mass_matrix(model, data);
  compute_nonlinear_effects(model, data);
  compute_com(model, data);
  compute_centroidal_momentum(model, data);
  for (int f = 0; f < model.frames.size(); f += 3) {
    frame_jacobian(model, data, f, jac);
    sink += jac(0, 0) + frame_velocity(model, data, f)[0] + frame_drift(model, data, f)[1] +
            frame_placement(model, data, f).translation().x();
  }
  if (inverse_dynamics(model, data, a, tau) != DynamicsStatus::kOk) sink += 1e9;
  sink += kinetic_energy(model, data) + potential_energy(model, data) + tau[0];
  integrate(model, q, v, 0.005, q);
}

TEST(DynamicsAllocation, FullUpdateDoesNotAllocate) {
  for (const char* name : {"random7", "random4", "hrp4", "jvrc1"}) {
    auto model = std::make_unique<Model>();
    const std::string message = load_case(name, *model);
    if (!message.empty()) {
      std::printf("%s: %s\n", name, message.c_str());
      continue;
    }
    auto data = std::make_unique<Data>();
    init_data(*model, *data);
    std::mt19937 rng(11);
    Configuration q = random_configuration(*model, rng);
    const VectorV v = random_vector(model->nv(), rng, 1.0);
    const VectorV a = random_vector(model->nv(), rng, 1.0);
    Matrix6V jac;
    VectorV tau;
    double sink = 0.0;
    balance::test::AllocationGuard guard;
    for (int k = 0; k < 3; ++k) full_update(*model, *data, q, v, a, jac, tau, sink);
    guard.release();
    EXPECT_EQ(guard.count(), 0u) << name << ": " << guard.report();
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace
}  // namespace wbc::test
