// Cost of the per-cycle rigid-body computations of the controller on the robot models:
// forward kinematics + M + h + CoM (+ centroidal) + a few frame Jacobians and drifts.
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "wbc/dynamics.hpp"
#include "wbc/urdf_loader.hpp"

namespace {

struct Setup {
  wbc::Model model;
  wbc::Data data;
  wbc::Configuration q;
  wbc::VectorV v;
  bool ok = false;
};

Setup& setup(const std::string& path) {
  static Setup s;
  static std::string loaded;
  if (loaded == path) return s;
  loaded = path;
  s.ok = wbc::load_urdf_file(path.c_str(), s.model) == wbc::UrdfStatus::kOk;
  if (!s.ok) return s;
  wbc::init_data(s.model, s.data);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  s.q = wbc::neutral_configuration(s.model);
  for (int j = 0; j < s.model.n_joints; ++j) s.q.joint_positions[j] = 0.5 * u(rng);
  s.q.base_orientation = wbc::Quaternion(1.0, 0.1, -0.2, 0.05).normalized();
  s.v.resize(s.model.nv());
  for (int i = 0; i < s.model.nv(); ++i) s.v[i] = u(rng);
  return s;
}

const char* model_path(int which) {
  switch (which) {
    case 0:
      return WBC_MODELS_DIR "/hrp4/hrp4.urdf";
    case 1:
      return BALANCE_SHARED_DIR "/models/jvrc1/jvrc1.urdf";
    default:
      return BALANCE_SHARED_DIR "/models/hrp4c/HRP4Cmain.urdf";
  }
}

template <int Part>
void BM_Dynamics(benchmark::State& state) {
  Setup& s = setup(model_path(static_cast<int>(state.range(0))));
  if (!s.ok) {
    state.SkipWithError("model not loaded");
    return;
  }
  state.SetLabel(std::string(s.model.robot_name.c_str()) + " nv=" + std::to_string(s.model.nv()));
  wbc::Matrix6V jac;
  const int frames[4] = {0, s.model.frames.size() / 3, 2 * s.model.frames.size() / 3,
                         s.model.frames.size() - 1};
  for (auto _ : state) {
    s.data.fk_valid = false;  // times the kinematics, not the repeat of the same call
    (void)wbc::forward_kinematics(s.model, s.data, s.q, s.v);
    if (Part == 0 || Part == 2) wbc::compute_mass_matrix(s.model, s.data);
    if (Part == 0 || Part == 3) wbc::compute_nonlinear_effects(s.model, s.data);
    if (Part == 0) {
      wbc::compute_com(s.model, s.data);
      for (int f : frames) {
        wbc::frame_jacobian(s.model, s.data, f, jac);
        benchmark::DoNotOptimize(wbc::frame_drift(s.model, s.data, f));
      }
    }
    if (Part == 4) {
      wbc::compute_com(s.model, s.data);
      wbc::compute_centroidal_momentum(s.model, s.data);
    }
    benchmark::DoNotOptimize(s.data.mass_matrix.data());
    benchmark::ClobberMemory();
  }
}

}  // namespace

// 0: FK + M + h + CoM + 4 frame Jacobians and drifts (the per-cycle set); 1: FK only;
// 2: FK + M; 3: FK + h; 4: FK + CoM + centroidal.
BENCHMARK(BM_Dynamics<0>)->Name("cycle_set")->DenseRange(0, 2);
BENCHMARK(BM_Dynamics<1>)->Name("forward_kinematics")->DenseRange(0, 2);
BENCHMARK(BM_Dynamics<2>)->Name("fk_mass_matrix")->DenseRange(0, 2);
BENCHMARK(BM_Dynamics<3>)->Name("fk_nonlinear_effects")->DenseRange(0, 2);
BENCHMARK(BM_Dynamics<4>)->Name("fk_com_centroidal")->DenseRange(0, 2);
BENCHMARK_MAIN();
