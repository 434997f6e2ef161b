// Oracle: our rigid-body dynamics (wbc/dynamics.hpp over a model from wbc::load_urdf_file)
// against MuJoCo's, on models converted from the same URDF by the test's own converter.
//
// Conventions. Ours (Pinocchio free-flyer): v = [v_B (base origin velocity, base axes),
// w_B (base axes), qd]. MuJoCo free joint: qvel = [v_W (world axes), w_B (base axes), qd in
// MuJoCo's tree order]. So qvel = T v with T = blockdiag(R, I3, P) (R = base->world, P the
// joint permutation by name), and:
//   * kinetic energy: v^T M v = qvel^T M_mj qvel          =>  M = T^T M_mj T
//   * power: tau . v = qfrc . qvel                         =>  tau = T^T qfrc
//   * accelerations: qacc = d/dt(T v) = T vdot + Tdot v, with Tdot v = [R (w_B x v_B); 0; 0]
//     (d/dt(R v_B) = R (w_B x v_B + vdot_B)). Then tau = T^T (M_mj qacc + h_mj)
//     = M vdot + T^T (h_mj + M_mj Tdot v), hence h = T^T (h_mj + M_mj c), c = [R (w_B x v_B); 0].
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "mujoco_oracle.hpp"
#include "urdf_tree.hpp"
#include "wbc/dynamics.hpp"
#include "wbc/model.hpp"
#include "wbc/urdf_loader.hpp"

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

const std::string kShared = BALANCE_SHARED_DIR;
const std::string kModels = WBC_MODELS_DIR;

// Both sides are exact recursive algorithms in double precision: agreement is at rounding
// level (measured ~2e-15). The tolerances leave ~3 orders of margin and still catch any
// convention slip (a wrong inertia rotation gives ~1e-3).
constexpr double kRel = 1e-11;  // relative: |diff|_max / |ref|_max
constexpr double kAbs = 1e-12;  // absolute: CoM (m), placements, Jacobians
// integrate is compared to a midpoint-rule flow whose own error is < 3e-11 (see below).
constexpr double kIntegrate = 1e-10;

double max_abs(const MatrixXd& a) { return a.size() == 0 ? 0.0 : a.cwiseAbs().maxCoeff(); }
double rel_err(const MatrixXd& ours, const MatrixXd& ref) {
  return max_abs(ours - ref) / std::max(max_abs(ref), 1e-300);
}

struct Stats {
  int states = 0;
  double mass_matrix = 0.0;   // relative
  double nonlinear = 0.0;     // relative
  double gravity = 0.0;       // relative
  double inverse_dyn = 0.0;   // relative
  double com = 0.0;           // absolute, m
  double com_velocity = 0.0;  // absolute, m/s
  double momentum = 0.0;      // relative
  double placement = 0.0;     // absolute (position m and rotation entries)
  double jacobian = 0.0;      // absolute
  double velocity = 0.0;      // relative
  double drift = 0.0;         // relative
  double energy = 0.0;        // relative
  double integrate = 0.0;     // absolute
};

// MuJoCo indices of our joints, mapped by name.
struct Mapping {
  std::vector<int> tree_joint;  // our joint j -> UrdfTree joint index
  std::vector<int> mj_dof;      // our joint j -> MuJoCo dof
  std::vector<int> mj_qpos;     // our joint j -> MuJoCo qpos address
  int root_body = -1;
};

Mapping map_joints(const oracle::UrdfTree& tree, const wbc::Model& model, const mjModel* m) {
  Mapping map;
  for (int j = 0; j < model.n_joints; ++j) {
    const std::string name = model.joint_names[static_cast<size_t>(j)].c_str();
    const auto it = tree.joint_index.find(name);
    EXPECT_NE(it, tree.joint_index.end()) << name;
    map.tree_joint.push_back(it == tree.joint_index.end() ? -1 : it->second);
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    EXPECT_GE(id, 0) << name;
    map.mj_dof.push_back(id < 0 ? 0 : m->jnt_dofadr[id]);
    map.mj_qpos.push_back(id < 0 ? 0 : m->jnt_qposadr[id]);
  }
  map.root_body =
      mj_name2id(m, mjOBJ_BODY, tree.links[static_cast<size_t>(tree.root)].name.c_str());
  return map;
}

Eigen::Matrix3d mj_rotation(const mjData* d, int body) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) r(i, k) = d->xmat[9 * body + 3 * i + k];
  }
  return r;
}

struct State {
  wbc::Configuration q;
  wbc::VectorV v;
  std::vector<double> tree_q;  // by UrdfTree joint index
};

State random_state(const oracle::UrdfTree& tree, const wbc::Model& model, const Mapping& map,
                   oracle::Rng& rng) {
  State s;
  s.q = wbc::neutral_configuration(model);
  s.q.base_position_m = Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  s.q.base_orientation = rng.unit_quaternion();
  s.tree_q.assign(tree.joints.size(), 0.0);
  s.v.setZero(model.nv());
  for (int i = 0; i < 3; ++i) s.v[i] = rng.uniform(-1.0, 1.0);
  for (int i = 3; i < 6; ++i) s.v[i] = rng.uniform(-2.0, 2.0);
  for (int j = 0; j < model.n_joints; ++j) {
    const auto& joint = tree.joints[static_cast<size_t>(map.tree_joint[static_cast<size_t>(j)])];
    const double x = oracle::random_joint_position(joint, rng);
    s.q.joint_positions[j] = x;
    s.tree_q[static_cast<size_t>(map.tree_joint[static_cast<size_t>(j)])] = x;
    s.v[6 + j] = rng.uniform(-3.0, 3.0);
  }
  return s;
}

void set_mujoco_state(const mjModel* m, mjData* d, const Mapping& map, const State& s,
                      const Eigen::Matrix3d& r) {
  mju_zero(d->qpos, m->nq);
  mju_zero(d->qvel, m->nv);
  for (int i = 0; i < 3; ++i) d->qpos[i] = s.q.base_position_m[i];
  d->qpos[3] = s.q.base_orientation.w();
  d->qpos[4] = s.q.base_orientation.x();
  d->qpos[5] = s.q.base_orientation.y();
  d->qpos[6] = s.q.base_orientation.z();
  const Vector3d v_world = r * s.v.head<3>();
  for (int i = 0; i < 3; ++i) {
    d->qvel[i] = v_world[i];
    d->qvel[3 + i] = s.v[3 + i];
  }
  for (size_t j = 0; j < map.mj_dof.size(); ++j) {
    d->qpos[map.mj_qpos[j]] = s.q.joint_positions[static_cast<Index>(j)];
    d->qvel[map.mj_dof[j]] = s.v[6 + static_cast<Index>(j)];
  }
}

// Loads `urdf_text` with our loader and the test's converter and compares at `n_states`
// random states.
void compare_with_mujoco(const std::string& urdf_text, int n_states, uint64_t seed, Stats& st) {
  st = Stats{};
  const oracle::UrdfTree tree = oracle::parse_urdf_string(urdf_text);
  auto model = std::make_unique<wbc::Model>();
  wbc::UrdfError err;
  const wbc::UrdfStatus ls = wbc::load_urdf_string(urdf_text.c_str(), *model, &err);
  EXPECT_EQ(ls, wbc::UrdfStatus::kOk) << wbc::to_string(ls) << ": " << err.message;
  if (ls != wbc::UrdfStatus::kOk) return;
  // Loader contract: joint index = file order of the movable joints.
  EXPECT_EQ(model->n_joints, static_cast<int>(tree.movable_joints.size()));
  for (size_t j = 0; j < tree.movable_joints.size() && static_cast<int>(j) < model->n_joints; ++j) {
    EXPECT_STREQ(model->joint_names[j].c_str(),
                 tree.joints[static_cast<size_t>(tree.movable_joints[j])].name.c_str());
  }
  oracle::MujocoModel mj(oracle::urdf_to_mjcf(tree));
  const mjModel* m = mj.m;
  mjData* d = mj.d;
  const int nv = model->nv();
  EXPECT_EQ(m->nv, nv);
  if (m->nv != nv) return;
  const Mapping map = map_joints(tree, *model, m);
  auto data = std::make_unique<wbc::Data>();
  wbc::init_data(*model, *data);

  // Link frames to compare: every URDF link that is a frame of our model.
  std::vector<std::pair<int, int>> frames;  // (our frame, MuJoCo body)
  for (const auto& link : tree.links) {
    const int f = model->find_frame(link.name.c_str());
    EXPECT_GE(f, 0) << "our model has no frame for link " << link.name;
    if (f >= 0) frames.emplace_back(f, mj_name2id(m, mjOBJ_BODY, link.name.c_str()));
  }

  oracle::Rng rng(seed);
  std::vector<mjtNum> full_m(static_cast<size_t>(nv * nv));
  std::vector<mjtNum> jacp(static_cast<size_t>(3 * nv)), jacr(static_cast<size_t>(3 * nv));
  for (int k = 0; k < n_states; ++k) {
    const State s = random_state(tree, *model, map, rng);
    const Eigen::Matrix3d r = s.q.base_orientation.toRotationMatrix();
    set_mujoco_state(m, d, map, s, r);
    mj_forward(m, d);

    MatrixXd t = MatrixXd::Zero(nv, nv);  // qvel = T v
    t.block<3, 3>(0, 0) = r;
    t.block<3, 3>(3, 3).setIdentity();
    for (int j = 0; j < model->n_joints; ++j) t(map.mj_dof[static_cast<size_t>(j)], 6 + j) = 1.0;
    VectorXd c = VectorXd::Zero(nv);  // Tdot v
    c.head<3>() = r * s.v.segment<3>(3).cross(s.v.head<3>());

    mj_fullM(m, full_m.data(), d->qM);
    const MatrixXd m_mj =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            full_m.data(), nv, nv);
    const VectorXd h_mj = Eigen::Map<const VectorXd>(d->qfrc_bias, nv);
    const MatrixXd m_ref = t.transpose() * m_mj * t;
    const VectorXd h_ref = t.transpose() * (h_mj + m_mj * c);

    ASSERT_EQ(wbc::forward_kinematics(*model, *data, s.q, s.v), wbc::DynamicsStatus::kOk);
    wbc::compute_mass_matrix(*model, *data);
    wbc::compute_nonlinear_effects(*model, *data);
    wbc::compute_com(*model, *data);
    wbc::compute_centroidal_momentum(*model, *data);
    const MatrixXd m_ours = data->mass_matrix;
    const VectorXd h_ours = data->nonlinear_effects;
    ASSERT_EQ(m_ours.rows(), nv);
    ASSERT_EQ(h_ours.size(), nv);
    const double em = rel_err(m_ours, m_ref);
    const double eh = rel_err(h_ours, h_ref);
    EXPECT_LE(em, kRel) << "state " << k << "\nours-ref (M):\n"
                        << (m_ours - m_ref).cwiseAbs().colwise().maxCoeff();
    EXPECT_LE(eh, kRel) << "state " << k << "\nours:\n"
                        << h_ours.transpose() << "\nref:\n"
                        << h_ref.transpose();
    st.mass_matrix = std::max(st.mass_matrix, em);
    st.nonlinear = std::max(st.nonlinear, eh);

    // Kinetic energy, body by body on our side.
    const double ke_ref = 0.5 * s.v.dot(m_ref * s.v);
    const double eke = std::abs(wbc::kinetic_energy(*model, *data) - ke_ref) / ke_ref;
    EXPECT_LE(eke, kRel) << "state " << k;
    st.energy = std::max(st.energy, eke);

    // CoM, its velocity and the centroidal momentum (MuJoCo: subtree of the root).
    const Vector3d com_ref(d->subtree_com + 3 * map.root_body);
    const double ec = (data->com_m - com_ref).cwiseAbs().maxCoeff();
    EXPECT_LE(ec, kAbs) << "state " << k;
    st.com = std::max(st.com, ec);
    mj_subtreeVel(m, d);
    const Vector3d com_vel_ref(d->subtree_linvel + 3 * map.root_body);
    const double ecv = (data->com_velocity_mps - com_vel_ref).cwiseAbs().maxCoeff();
    EXPECT_LE(ecv, 10.0 * kAbs) << "state " << k;
    st.com_velocity = std::max(st.com_velocity, ecv);
    wbc::Vector6 h_ref6;
    h_ref6.head<3>() = model->total_mass_kg * com_vel_ref;
    h_ref6.tail<3>() = Vector3d(d->subtree_angmom + 3 * map.root_body);
    const double ehg = rel_err(data->centroidal_momentum, h_ref6);
    EXPECT_LE(ehg, kRel) << "state " << k << "\nours " << data->centroidal_momentum.transpose()
                         << "\nref  " << h_ref6.transpose();
    st.momentum = std::max(st.momentum, ehg);

    // Gravity torques g(q) = h(q, 0): MuJoCo at zero velocity.
    {
      const VectorXd qvel_saved = Eigen::Map<const VectorXd>(d->qvel, nv);
      mju_zero(d->qvel, nv);
      mj_forward(m, d);
      const VectorXd g_ref = t.transpose() * Eigen::Map<const VectorXd>(d->qfrc_bias, nv);
      const double eg = rel_err(data->gravity_torques, g_ref);
      EXPECT_LE(eg, kRel) << "state " << k;
      st.gravity = std::max(st.gravity, eg);
      Eigen::Map<VectorXd>(d->qvel, nv) = qvel_saved;
      mj_forward(m, d);
    }

    // Frame placements, Jacobians, velocities and drifts. MuJoCo's classical body
    // acceleration (mj_objectAcceleration after mj_rnePostConstraint at qacc = Tdot v, i.e.
    // vdot = 0) includes the gravity offset of its world body acceleration [0; -g].
    Eigen::Map<VectorXd>(d->qacc, nv) = c;
    mj_rnePostConstraint(m, d);
    for (const auto& [f, b] : frames) {
      const wbc::Isometry3 x = wbc::frame_placement(*model, *data, f);
      const double ep =
          std::max((x.translation() - Vector3d(d->xpos + 3 * b)).cwiseAbs().maxCoeff(),
                   (x.linear() - mj_rotation(d, b)).cwiseAbs().maxCoeff());
      EXPECT_LE(ep, kAbs) << "frame " << model->frames[f].name.c_str() << " state " << k;
      st.placement = std::max(st.placement, ep);

      mj_jacBody(m, d, jacp.data(), jacr.data(), b);
      MatrixXd j_mj(6, nv);
      j_mj.topRows(3) = Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>>(
          jacp.data(), 3, nv);
      j_mj.bottomRows(3) =
          Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>>(jacr.data(),
                                                                                      3, nv);
      const MatrixXd j_ref = j_mj * t;
      wbc::Matrix6V j_ours;
      wbc::frame_jacobian(*model, *data, f, j_ours);
      const double ej = max_abs(MatrixXd(j_ours) - j_ref);
      EXPECT_LE(ej, kAbs) << "frame " << model->frames[f].name.c_str() << " state " << k;
      st.jacobian = std::max(st.jacobian, ej);

      mjtNum vel[6], acc[6];
      mj_objectVelocity(m, d, mjOBJ_XBODY, b, vel,
                        0);  // XBODY: the body frame (BODY is the inertial frame)
      mj_objectAcceleration(m, d, mjOBJ_XBODY, b, acc, 0);
      wbc::Vector6 v_ref, a_ref;  // ours: [linear; angular]
      v_ref << vel[3], vel[4], vel[5], vel[0], vel[1], vel[2];
      a_ref << acc[3], acc[4], acc[5], acc[0], acc[1], acc[2];
      a_ref.head<3>() += model->gravity_mps2;
      const double ev = rel_err(wbc::frame_velocity(*model, *data, f), v_ref);
      EXPECT_LE(ev, kRel) << "frame " << model->frames[f].name.c_str() << " state " << k;
      st.velocity = std::max(st.velocity, ev);
      const wbc::Vector6 a_ours = wbc::frame_drift(*model, *data, f);
      const double ea = max_abs(a_ours - a_ref) / std::max(1.0, max_abs(a_ref));
      EXPECT_LE(ea, kRel) << "frame " << model->frames[f].name.c_str() << " state " << k
                          << "\nours " << a_ours.transpose() << "\nref  " << a_ref.transpose();
      st.drift = std::max(st.drift, ea);
    }

    // Inverse dynamics at a random acceleration: MuJoCo's mj_inverse at qacc = T a + Tdot v.
    wbc::VectorV a(nv);
    for (int i = 0; i < nv; ++i) a[i] = rng.uniform(-5.0, 5.0);
    Eigen::Map<VectorXd>(d->qacc, nv) = t * VectorXd(a) + c;
    mj_inverse(m, d);
    const VectorXd tau_ref = t.transpose() * Eigen::Map<const VectorXd>(d->qfrc_inverse, nv);
    wbc::VectorV tau;
    ASSERT_EQ(wbc::inverse_dynamics(*model, *data, a, tau), wbc::DynamicsStatus::kOk);
    const double eid = rel_err(VectorXd(tau), tau_ref);
    EXPECT_LE(eid, kRel) << "state " << k;
    st.inverse_dyn = std::max(st.inverse_dyn, eid);

    // integrate: the exact flow of a constant body twist vs MuJoCo's mj_integratePos used as a
    // midpoint rule: orientation steps are exact rotations, the position uses the world
    // velocity R(t_mid) v_B of each substep (its error dt h^2 |w|^2 |v| / 24 < 3e-11).
    {
      const double dt = 0.05;
      const int n_sub = 2000;
      const double h = dt / n_sub;
      std::vector<mjtNum> qpos(d->qpos, d->qpos + m->nq);
      std::vector<mjtNum> qvel(d->qvel, d->qvel + nv);
      std::vector<mjtNum> spin(static_cast<size_t>(nv), 0.0);
      for (int a3 = 3; a3 < 6; ++a3) spin[static_cast<size_t>(a3)] = s.v[a3];
      std::vector<mjtNum> mid;
      for (int i = 0; i < n_sub; ++i) {
        mid = qpos;
        mj_integratePos(m, mid.data(), spin.data(), 0.5 * h);
        const Vector3d v_world = Eigen::Quaterniond(mid[3], mid[4], mid[5], mid[6]).normalized() *
                                 Vector3d(s.v.head<3>());
        for (int a3 = 0; a3 < 3; ++a3) qvel[static_cast<size_t>(a3)] = v_world[a3];
        mj_integratePos(m, qpos.data(), qvel.data(), h);
      }
      wbc::Configuration q_out = wbc::neutral_configuration(*model);
      wbc::integrate(*model, s.q, s.v, dt, q_out);
      double ei =
          (q_out.base_position_m - Vector3d(qpos[0], qpos[1], qpos[2])).cwiseAbs().maxCoeff();
      Eigen::Quaterniond q_ref(qpos[3], qpos[4], qpos[5], qpos[6]);
      ei = std::max(ei, (q_out.base_orientation.toRotationMatrix() - q_ref.toRotationMatrix())
                            .cwiseAbs()
                            .maxCoeff());
      for (int j = 0; j < model->n_joints; ++j) {
        ei = std::max(ei, std::abs(q_out.joint_positions[j] -
                                   qpos[static_cast<size_t>(map.mj_qpos[static_cast<size_t>(j)])]));
      }
      EXPECT_LE(ei, kIntegrate) << "state " << k;
      st.integrate = std::max(st.integrate, ei);
    }
    ++st.states;
  }
  return;
}

void report(const char* name, const Stats& s, double seconds) {
  std::printf(
      "[oracle mujoco] %s: %d states, %.2f s; max rel err M %.2e, h %.2e, g %.2e, ID %.2e, "
      "momentum %.2e, frame vel %.2e, drift %.2e, KE %.2e; max abs err CoM %.2e m, CoM vel "
      "%.2e m/s, placement %.2e, Jacobian %.2e, integrate %.2e\n",
      name, s.states, seconds, s.mass_matrix, s.nonlinear, s.gravity, s.inverse_dyn, s.momentum,
      s.velocity, s.drift, s.energy, s.com, s.com_velocity, s.placement, s.jacobian, s.integrate);
}

void run_file(const char* name, const std::string& path, int n_states, uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  // Physically invalid inertias (HRP-4C has 14) are replaced on both sides alike.
  std::vector<std::string> repaired;
  const std::string urdf = oracle::repair_invalid_inertias(oracle::read_text_file(path), &repaired);
  Stats s;
  compare_with_mujoco(urdf, n_states, seed, s);
  std::printf("[oracle mujoco] %s: %zu invalid inertias repaired before the comparison\n", name,
              repaired.size());
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(name, s, secs);
  EXPECT_EQ(s.states, n_states);
}

TEST(MujocoOracle, RandomSyntheticModels) {
  const auto t0 = std::chrono::steady_clock::now();
  Stats all;
  for (uint64_t seed : {101u, 202u, 303u}) {
    Stats s;
    compare_with_mujoco(oracle::random_urdf(seed, 12), 20, seed * 7, s);
    all.states += s.states;
    all.mass_matrix = std::max(all.mass_matrix, s.mass_matrix);
    all.nonlinear = std::max(all.nonlinear, s.nonlinear);
    all.gravity = std::max(all.gravity, s.gravity);
    all.inverse_dyn = std::max(all.inverse_dyn, s.inverse_dyn);
    all.momentum = std::max(all.momentum, s.momentum);
    all.velocity = std::max(all.velocity, s.velocity);
    all.drift = std::max(all.drift, s.drift);
    all.energy = std::max(all.energy, s.energy);
    all.com = std::max(all.com, s.com);
    all.com_velocity = std::max(all.com_velocity, s.com_velocity);
    all.placement = std::max(all.placement, s.placement);
    all.jacobian = std::max(all.jacobian, s.jacobian);
    all.integrate = std::max(all.integrate, s.integrate);
  }
  report("random synthetic (3 models)", all,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_EQ(all.states, 60);
}

TEST(MujocoOracle, Jvrc1) {
  const std::string path = kShared + "/models/jvrc1/jvrc1.urdf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared models absent: " << path;
  run_file("JVRC-1", path, 60, 1);
}

TEST(MujocoOracle, Hrp4c) {
  const std::string path = kShared + "/models/hrp4c/HRP4Cmain.urdf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared models absent: " << path;
  run_file("HRP-4C", path, 60, 2);
}

TEST(MujocoOracle, Hrp4) {
  const std::string path = kModels + "/hrp4/hrp4.urdf";
  ASSERT_TRUE(std::filesystem::exists(path)) << "our HRP-4 model is missing: " << path;
  run_file("HRP-4", path, 60, 3);
}

}  // namespace
