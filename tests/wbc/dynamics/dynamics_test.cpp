// Rigid-body algorithms against independent oracles: finite differences of placements along
// the configuration manifold, kinetic / potential energy computed body by body from
// placements, the Lagrangian (Christoffel) form of h, energy balance of simulated motions, free
// fall, centroidal momentum summed body by body. Random tree models (fixed seeds) and the URDF
// models when available.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>

#include "dynamics_test_models.hpp"

namespace wbc::test {
namespace {

constexpr int kStates = 3;  // random states per model and check

class Dynamics : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = std::make_unique<Model>();
    const std::string message = load_case(GetParam(), *model_);
    if (message.rfind("SKIP:", 0) == 0) GTEST_SKIP() << message;
    ASSERT_EQ(message, "");
    data_ = std::make_unique<Data>();
    init_data(*model_, *data_);
    nv_ = model_->nv();
    rng_.seed(static_cast<uint32_t>(std::hash<std::string>{}(GetParam()) & 0xffffu) + 7u);
  }
  void fk(const Configuration& q, const VectorV& v) {
    ASSERT_EQ(forward_kinematics(*model_, *data_, q, v), DynamicsStatus::kOk);
  }
  void fk(Data& d, const Configuration& q, const VectorV& v) const {
    ASSERT_EQ(forward_kinematics(*model_, d, q, v), DynamicsStatus::kOk);
  }
  VectorV zero_v() const { return VectorV::Zero(nv_); }
  VectorV unit(int k) const {
    VectorV e = VectorV::Zero(nv_);
    e[k] = 1.0;
    return e;
  }
  void report(const char* what, double value) const {
    std::printf("[ %s ] %s: max error %.3g\n", GetParam().c_str(), what, value);
  }
  // Test-side potential energy from the body placements: sum of -m g . c.
  double placement_potential(const Data& d) const {
    double pe = 0.0;
    for (int i = 0; i < model_->bodies.size(); ++i) {
      const Inertia& in = model_->bodies[i].inertia;
      pe -= in.mass_kg * model_->gravity_mps2.dot(d.body_placement[i] * in.com_m);
    }
    return pe;
  }
  // World CoM velocity and angular velocity of every body by central differences of the
  // placements along q(t) = q (+) v t.
  void body_velocities_fd(const Configuration& q, const VectorV& v,
                          std::array<Vector3, kMaxBodies>& com_velocity,
                          std::array<Vector3, kMaxBodies>& omega) {
    const double h = 1e-6;
    auto plus = std::make_unique<Data>();
    auto minus = std::make_unique<Data>();
    init_data(*model_, *plus);
    init_data(*model_, *minus);
    fk(*plus, moved(*model_, q, v, h), zero_v());
    fk(*minus, moved(*model_, q, v, -h), zero_v());
    for (int i = 0; i < model_->bodies.size(); ++i) {
      const Vector3& c = model_->bodies[i].inertia.com_m;
      com_velocity[i] = (plus->body_placement[i] * c - minus->body_placement[i] * c) / (2 * h);
      omega[i] = rotation_log(plus->body_placement[i].linear() *
                              minus->body_placement[i].linear().transpose()) /
                 (2 * h);
    }
  }

  std::unique_ptr<Model> model_;
  std::unique_ptr<Data> data_;
  int nv_ = 0;
  std::mt19937 rng_;
};

// (1) frame Jacobian = derivative of the frame placement along q (+) e_k eps; (2) J v = frame
// velocity.
TEST_P(Dynamics, FrameJacobianMatchesFiniteDifferences) {
  const double eps = 1e-6;
  double worst_j = 0.0, worst_v = 0.0;
  auto d2 = std::make_unique<Data>();
  init_data(*model_, *d2);
  Matrix6V jac;
  for (int s = 0; s < kStates; ++s) {
    const Configuration q = random_configuration(*model_, rng_);
    const VectorV v = random_vector(nv_, rng_, 1.0);
    fk(q, v);
    for (int f = 0; f < model_->frames.size(); ++f) {
      frame_jacobian(*model_, *data_, f, jac);
      ASSERT_EQ(jac.cols(), nv_);
      for (int k = 0; k < nv_; ++k) {
        fk(*d2, moved(*model_, q, unit(k), eps), zero_v());
        const Isometry3 xp = frame_placement(*model_, *d2, f);
        fk(*d2, moved(*model_, q, unit(k), -eps), zero_v());
        const Isometry3 xm = frame_placement(*model_, *d2, f);
        Vector6 fd;
        fd.head<3>() = (xp.translation() - xm.translation()) / (2 * eps);
        fd.tail<3>() = rotation_log(xp.linear() * xm.linear().transpose()) / (2 * eps);
        const double err = (fd - jac.col(k)).norm();
        worst_j = std::max(worst_j, err);
        ASSERT_LT(err, 1e-7) << "frame " << f << " column " << k;
      }
      const Vector6 jv = jac * v;
      const double err = (jv - frame_velocity(*model_, *data_, f)).norm();
      worst_v = std::max(worst_v, err);
      ASSERT_LT(err, 1e-12 * (1.0 + jv.norm())) << "frame " << f;
    }
  }
  report("frame Jacobian vs FD", worst_j);
  report("J v vs frame velocity", worst_v);
}

// (3) frame drift = d/dt (J(q(t)) v) along q(t) = q (+) v t (qdd = 0); and the classical
// acceleration of each frame origin from the second difference of its world position.
TEST_P(Dynamics, FrameDriftMatchesFiniteDifferences) {
  double worst_drift = 0.0, worst_point = 0.0;
  auto d2 = std::make_unique<Data>();
  init_data(*model_, *d2);
  Matrix6V jp, jm;
  for (int s = 0; s < kStates; ++s) {
    const Configuration q = random_configuration(*model_, rng_);
    const VectorV v = random_vector(nv_, rng_, 1.0);
    fk(q, v);
    const double h = 1e-5;
    auto dp = std::make_unique<Data>();
    auto dm = std::make_unique<Data>();
    init_data(*model_, *dp);
    init_data(*model_, *dm);
    fk(*dp, moved(*model_, q, v, h), zero_v());
    fk(*dm, moved(*model_, q, v, -h), zero_v());
    const double h2 = 1e-3;
    auto ep = std::make_unique<Data>();
    auto em = std::make_unique<Data>();
    init_data(*model_, *ep);
    init_data(*model_, *em);
    fk(*ep, moved(*model_, q, v, h2), zero_v());
    fk(*em, moved(*model_, q, v, -h2), zero_v());
    for (int f = 0; f < model_->frames.size(); ++f) {
      const Vector6 drift = frame_drift(*model_, *data_, f);
      frame_jacobian(*model_, *dp, f, jp);
      frame_jacobian(*model_, *dm, f, jm);
      const Vector6 fd = (jp * v - jm * v) / (2 * h);
      const double err = (fd - drift).norm();
      worst_drift = std::max(worst_drift, err);
      ASSERT_LT(err, 1e-6 * (1.0 + drift.norm())) << "frame " << f;
      const Vector3 p0 = frame_placement(*model_, *data_, f).translation();
      const Vector3 pp = frame_placement(*model_, *ep, f).translation();
      const Vector3 pm = frame_placement(*model_, *em, f).translation();
      const Vector3 acc = (pp - 2.0 * p0 + pm) / (h2 * h2);
      const double err_p = (acc - drift.head<3>()).norm();
      worst_point = std::max(worst_point, err_p);
      ASSERT_LT(err_p, 1e-5 * (1.0 + drift.norm())) << "frame " << f;
    }
  }
  report("frame drift vs FD of J v", worst_drift);
  report("frame linear drift vs 2nd difference of position", worst_point);
}

// (4) M symmetric positive definite; v^T M v = 2 KE with KE from finite-difference body
// velocities; kinetic_energy() agrees; M a + h = inverse_dynamics(a).
TEST_P(Dynamics, MassMatrixMatchesKineticEnergyAndRnea) {
  double worst_ke = 0.0, worst_id = 0.0;
  std::array<Vector3, kMaxBodies> vc{}, w{};
  VectorV tau, tau0;
  for (int s = 0; s < kStates; ++s) {
    const Configuration q = random_configuration(*model_, rng_);
    const VectorV v = random_vector(nv_, rng_, 1.0);
    fk(q, v);
    compute_mass_matrix(*model_, *data_);
    compute_nonlinear_effects(*model_, *data_);
    const MatrixVV m = data_->mass_matrix;
    ASSERT_EQ(m.rows(), nv_);
    EXPECT_EQ((m - m.transpose()).cwiseAbs().maxCoeff(), 0.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(m), Eigen::EigenvaluesOnly);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);

    body_velocities_fd(q, v, vc, w);
    double ke = 0.0;
    for (int i = 0; i < model_->bodies.size(); ++i) {
      const Inertia& in = model_->bodies[i].inertia;
      const Matrix3 r = data_->body_placement[i].linear();
      ke += 0.5 * in.mass_kg * vc[i].squaredNorm() +
            0.5 * w[i].dot(r * in.rotational_inertia_kgm2 * r.transpose() * w[i]);
    }
    const double vmv = 0.5 * v.dot(m * v);
    const double err = std::max(std::abs(vmv - ke), std::abs(kinetic_energy(*model_, *data_) - ke));
    worst_ke = std::max(worst_ke, err / ke);
    EXPECT_LT(err, 1e-8 * ke);

    const VectorV a = random_vector(nv_, rng_, 2.0);
    ASSERT_EQ(inverse_dynamics(*model_, *data_, a, tau), DynamicsStatus::kOk);
    const VectorV expected = m * a + data_->nonlinear_effects;
    const double e_id = (tau - expected).norm() / (1.0 + expected.norm());
    worst_id = std::max(worst_id, e_id);
    EXPECT_LT(e_id, 1e-12);
    ASSERT_EQ(inverse_dynamics(*model_, *data_, zero_v(), tau0), DynamicsStatus::kOk);
    EXPECT_LT((tau0 - data_->nonlinear_effects).norm(), 1e-10 * (1.0 + tau0.norm()));
  }
  report("KE relative (v'Mv/2, kinetic_energy vs FD body velocities)", worst_ke);
  report("inverse_dynamics vs M a + h (relative)", worst_id);
}

// (5) h - g = C(q, v) v from finite differences of M: joint rows are Lagrange's equations
// (the joint coordinates are true coordinates): (Mdot v)_j - 1/2 d/dq_j (v^T M v); base rows are
// the Euler-Poincare equations of the body-frame momentum mu = (M v)_base:
// (Mdot v)_b + v_b x* mu.
TEST_P(Dynamics, NonlinearEffectsMatchLagrangianForm) {
  const double eps = 1e-6;
  double worst = 0.0;
  auto d2 = std::make_unique<Data>();
  init_data(*model_, *d2);
  for (int s = 0; s < kStates; ++s) {
    const Configuration q = random_configuration(*model_, rng_);
    const VectorV v = random_vector(nv_, rng_, 1.0);
    fk(q, v);
    compute_mass_matrix(*model_, *data_);
    compute_nonlinear_effects(*model_, *data_);
    const VectorV cv = data_->nonlinear_effects - data_->gravity_torques;
    fk(*d2, moved(*model_, q, v, eps), zero_v());
    compute_mass_matrix(*model_, *d2);
    const MatrixVV mp = d2->mass_matrix;
    fk(*d2, moved(*model_, q, v, -eps), zero_v());
    compute_mass_matrix(*model_, *d2);
    const VectorV mdot_v = (mp - d2->mass_matrix) * v / (2 * eps);
    VectorV expected = mdot_v;
    for (int k = 6; k < nv_; ++k) {
      fk(*d2, moved(*model_, q, unit(k), eps), zero_v());
      compute_mass_matrix(*model_, *d2);
      const double tp = v.dot(d2->mass_matrix * v);
      fk(*d2, moved(*model_, q, unit(k), -eps), zero_v());
      compute_mass_matrix(*model_, *d2);
      const double tm = v.dot(d2->mass_matrix * v);
      expected[k] -= 0.5 * (tp - tm) / (2 * eps);
    }
    const Vector6 mu = (data_->mass_matrix * v).head<6>();
    const Vector3 vb = v.head<3>(), wb = v.segment<3>(3);
    expected.head<3>() += wb.cross(mu.head<3>());
    expected.segment<3>(3) += wb.cross(mu.tail<3>()) + vb.cross(mu.head<3>());
    const double err = (cv - expected).norm() / (1.0 + expected.norm());
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-7);
  }
  report("C(q,v) v vs Christoffel / Euler-Poincare form (relative)", worst);
}

// (7) g(q) is the gradient of the potential energy along q (+) e_k t (all rows); its base
// rows are minus the weight wrench in the base frame; potential_energy() agrees.
TEST_P(Dynamics, GravityTorquesArePotentialGradient) {
  const double eps = 1e-6;
  double worst = 0.0;
  auto d2 = std::make_unique<Data>();
  init_data(*model_, *d2);
  for (int s = 0; s < kStates; ++s) {
    const Configuration q = random_configuration(*model_, rng_);
    const VectorV v = random_vector(nv_, rng_, 1.0);
    fk(q, v);
    compute_nonlinear_effects(*model_, *data_);
    compute_com(*model_, *data_);
    const double pe = placement_potential(*data_);
    EXPECT_NEAR(potential_energy(*model_, *data_), pe, 1e-10 * (1.0 + std::abs(pe)));
    VectorV grad(nv_);
    for (int k = 0; k < nv_; ++k) {
      fk(*d2, moved(*model_, q, unit(k), eps), zero_v());
      const double pp = placement_potential(*d2);
      fk(*d2, moved(*model_, q, unit(k), -eps), zero_v());
      grad[k] = (pp - placement_potential(*d2)) / (2 * eps);
    }
    const double err = (grad - data_->gravity_torques).norm() / (1.0 + grad.norm());
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-7);
    // Weight wrench: total mass at the CoM, in the base frame about the base origin.
    double mass = 0.0;
    Vector3 moment = Vector3::Zero();
    for (int i = 0; i < model_->bodies.size(); ++i) {
      const Inertia& in = model_->bodies[i].inertia;
      mass += in.mass_kg;
      moment += in.mass_kg * (data_->body_placement[i] * in.com_m);
    }
    const Isometry3& base = data_->body_placement[0];
    const Vector3 com = moment / mass;
    const Vector3 weight = mass * model_->gravity_mps2;
    Vector6 wrench;
    wrench.head<3>() = base.linear().transpose() * weight;
    wrench.tail<3>() = base.linear().transpose() * (com - base.translation()).cross(weight);
    EXPECT_LT((data_->gravity_torques.head<6>() + wrench).norm(), 1e-10 * (1.0 + wrench.norm()));
  }
  report("g(q) vs gradient of the potential (relative)", worst);
}

// CoM position from the placements, Jcom vs finite differences, velocity = Jcom v, drift vs
// d/dt (Jcom v) along the motion.
TEST_P(Dynamics, ComMatchesFiniteDifferences) {
  const double eps = 1e-6;
  double worst_j = 0.0, worst_d = 0.0;
  auto d2 = std::make_unique<Data>();
  init_data(*model_, *d2);
  for (int s = 0; s < kStates; ++s) {
    const Configuration q = random_configuration(*model_, rng_);
    const VectorV v = random_vector(nv_, rng_, 1.0);
    fk(q, v);
    compute_com(*model_, *data_);
    double mass = 0.0;
    Vector3 moment = Vector3::Zero();
    for (int i = 0; i < model_->bodies.size(); ++i) {
      const Inertia& in = model_->bodies[i].inertia;
      mass += in.mass_kg;
      moment += in.mass_kg * (data_->body_placement[i] * in.com_m);
    }
    EXPECT_LT((data_->com_m - moment / mass).norm(), 1e-12);
    for (int k = 0; k < nv_; ++k) {
      fk(*d2, moved(*model_, q, unit(k), eps), zero_v());
      compute_com(*model_, *d2);
      const Vector3 cp = d2->com_m;
      fk(*d2, moved(*model_, q, unit(k), -eps), zero_v());
      compute_com(*model_, *d2);
      const Vector3 fd = (cp - d2->com_m) / (2 * eps);
      const double err = (fd - data_->com_jacobian.col(k)).norm();
      worst_j = std::max(worst_j, err);
      EXPECT_LT(err, 1e-8) << "column " << k;
    }
    EXPECT_LT((data_->com_jacobian * v - data_->com_velocity_mps).norm(), 1e-12);
    const double h = 1e-5;
    fk(*d2, moved(*model_, q, v, h), zero_v());
    compute_com(*model_, *d2);
    const Vector3 jvp = d2->com_jacobian * v;
    fk(*d2, moved(*model_, q, v, -h), zero_v());
    compute_com(*model_, *d2);
    const Vector3 fd = (jvp - d2->com_jacobian * v) / (2 * h);
    const double err = (fd - data_->com_drift_mps2).norm();
    worst_d = std::max(worst_d, err);
    EXPECT_LT(err, 1e-6 * (1.0 + fd.norm()));
  }
  report("Jcom vs FD", worst_j);
  report("CoM drift vs FD", worst_d);
}

// (8) A_G v = sum of body momenta about the CoM (finite-difference body velocities); linear
// rows of A_G = m Jcom; A_G_dot v vs d/dt (A_G(q(t)) v).
TEST_P(Dynamics, CentroidalMomentumMatchesBodySums) {
  double worst_h = 0.0, worst_d = 0.0;
  std::array<Vector3, kMaxBodies> vc{}, w{};
  auto d2 = std::make_unique<Data>();
  init_data(*model_, *d2);
  for (int s = 0; s < kStates; ++s) {
    const Configuration q = random_configuration(*model_, rng_);
    const VectorV v = random_vector(nv_, rng_, 1.0);
    fk(q, v);
    compute_com(*model_, *data_);
    compute_centroidal_momentum(*model_, *data_);
    body_velocities_fd(q, v, vc, w);
    Vector6 hg = Vector6::Zero();
    double mass = 0.0;
    for (int i = 0; i < model_->bodies.size(); ++i) {
      const Inertia& in = model_->bodies[i].inertia;
      const Isometry3& x = data_->body_placement[i];
      const Vector3 c = x * in.com_m;
      const Matrix3 iw = x.linear() * in.rotational_inertia_kgm2 * x.linear().transpose();
      hg.head<3>() += in.mass_kg * vc[i];
      hg.tail<3>() += iw * w[i] + (c - data_->com_m).cross(in.mass_kg * vc[i]);
      mass += in.mass_kg;
    }
    const double err = (hg - data_->centroidal_momentum).norm() / (1.0 + hg.norm());
    worst_h = std::max(worst_h, err);
    EXPECT_LT(err, 1e-8);
    EXPECT_LT((data_->centroidal_matrix * v - data_->centroidal_momentum).norm(),
              1e-11 * (1.0 + hg.norm()));
    EXPECT_LT(
        (data_->centroidal_matrix.topRows<3>() - mass * data_->com_jacobian).cwiseAbs().maxCoeff(),
        1e-11 * mass);
    const double h = 1e-5;
    fk(*d2, moved(*model_, q, v, h), zero_v());
    compute_com(*model_, *d2);
    compute_centroidal_momentum(*model_, *d2);
    const Vector6 ap = d2->centroidal_matrix * v;
    fk(*d2, moved(*model_, q, v, -h), zero_v());
    compute_com(*model_, *d2);
    compute_centroidal_momentum(*model_, *d2);
    const Vector6 fd = (ap - d2->centroidal_matrix * v) / (2 * h);
    const double err_d = (fd - data_->centroidal_drift).norm() / (1.0 + fd.norm());
    worst_d = std::max(worst_d, err_d);
    EXPECT_LT(err_d, 1e-6);
  }
  report("A_G v vs body momenta (relative)", worst_h);
  report("A_G_dot v vs FD (relative)", worst_d);
}

// (7, 8) Free fall (tau = 0): qdd = -M^-1 h accelerates the CoM at g and keeps the angular
// momentum about the CoM constant: Jcom qdd + drift = g, A_G qdd + A_G_dot v = [m g; 0].
TEST_P(Dynamics, FreeFallAcceleratesComAtGravity) {
  double worst = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const Configuration q = random_configuration(*model_, rng_);
    const VectorV v = random_vector(nv_, rng_, 1.0);
    fk(q, v);
    compute_mass_matrix(*model_, *data_);
    compute_nonlinear_effects(*model_, *data_);
    compute_com(*model_, *data_);
    compute_centroidal_momentum(*model_, *data_);
    const Eigen::VectorXd qdd =
        -Eigen::MatrixXd(data_->mass_matrix).llt().solve(Eigen::VectorXd(data_->nonlinear_effects));
    const Vector3 acc = data_->com_jacobian * qdd + data_->com_drift_mps2;
    const double err = (acc - model_->gravity_mps2).norm();
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-8);
    Vector6 expected = Vector6::Zero();
    double mass = 0.0;
    for (const Body& b : model_->bodies) mass += b.inertia.mass_kg;
    expected.head<3>() = mass * model_->gravity_mps2;
    const Vector6 rate = data_->centroidal_matrix * qdd + data_->centroidal_drift;
    EXPECT_LT((rate - expected).norm(), 1e-8 * mass);
    worst = std::max(worst, (rate - expected).norm() / mass);
  }
  report("free-fall CoM acceleration / centroidal rate", worst);
}

// (6) Energy balance of a simulated motion: forward dynamics qdd = M^-1 (tau - h), RK4 on
// (R, p, q_joints, v) with the base rotation integrated as a matrix (Rdot = R [w]x, pdot = R v)
// so the simulation does not use integrate(). d(KE + PE)/dt = v^T tau (5-point stencil), and
// with tau = 0 the energy is conserved.
TEST_P(Dynamics, EnergyBalanceOfSimulatedMotion) {
  const int nj = model_->n_joints;
  struct State {
    Matrix3 r;
    Vector3 p;
    VectorJ qj;
    VectorV v;
  };
  auto config_of = [&](const State& x) {
    Configuration c;
    c.base_position_m = x.p;
    c.base_orientation = Quaternion(x.r).normalized();
    c.joint_positions = x.qj;
    return c;
  };
  // Torque amplitudes scaled by the joint inertia (light finger links would otherwise see
  // accelerations too fast for the step and the stencil).
  {
    const Configuration qs = random_configuration(*model_, rng_);
    fk(qs, zero_v());
    compute_mass_matrix(*model_, *data_);
  }
  Eigen::VectorXd amp(nj), omega(nj), phase(nj);
  for (int j = 0; j < nj; ++j) {
    amp[j] = uniform(rng_, 0.0, 20.0) * data_->mass_matrix(6 + j, 6 + j);
    omega[j] = uniform(rng_, 5.0, 30.0);
    phase[j] = uniform(rng_, 0.0, 6.0);
  }
  bool with_torque = true;
  auto torque = [&](double t) {
    VectorV tau = VectorV::Zero(nv_);
    if (!with_torque) return tau;
    for (int j = 0; j < nj; ++j) tau[6 + j] = amp[j] * std::sin(omega[j] * t + phase[j]);
    return tau;
  };
  struct Deriv {
    Matrix3 r;
    Vector3 p;
    VectorJ qj;
    VectorV a;
  };
  auto deriv = [&](const State& x, double t, Deriv& d) {
    fk(config_of(x), x.v);
    compute_mass_matrix(*model_, *data_);
    compute_nonlinear_effects(*model_, *data_);
    const Eigen::VectorXd rhs = Eigen::VectorXd(torque(t) - data_->nonlinear_effects);
    d.a = Eigen::MatrixXd(data_->mass_matrix).llt().solve(rhs);
    Vector3 w = x.v.segment<3>(3);
    Matrix3 wx;
    wx << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    d.r = x.r * wx;
    d.p = x.r * x.v.head<3>();
    d.qj = x.v.tail(nj);
  };
  auto energy = [&](const State& x) {
    fk(config_of(x), x.v);
    compute_com(*model_, *data_);
    return kinetic_energy(*model_, *data_) + potential_energy(*model_, *data_);
  };
  const double dt = 1e-4;
  const int steps = 400;
  for (int pass = 0; pass < 2; ++pass) {
    with_torque = pass == 0;
    const Configuration q0 = random_configuration(*model_, rng_);
    State x{q0.base_orientation.toRotationMatrix(), q0.base_position_m, q0.joint_positions,
            random_vector(nv_, rng_, 0.5)};
    std::vector<double> e, power, scale;
    for (int k = 0; k <= steps; ++k) {
      const double t = k * dt;
      e.push_back(energy(x));
      power.push_back(x.v.dot(torque(t)));
      scale.push_back(std::abs(x.v.tail(nj).cwiseAbs().dot(torque(t).tail(nj).cwiseAbs())));
      Deriv k1, k2, k3, k4;
      auto step = [&](const State& s0, const Deriv& d, double h) {
        State s = s0;
        s.r += h * d.r;
        s.p += h * d.p;
        s.qj += h * d.qj;
        s.v += h * d.a;
        return s;
      };
      deriv(x, t, k1);
      deriv(step(x, k1, dt / 2), t + dt / 2, k2);
      deriv(step(x, k2, dt / 2), t + dt / 2, k3);
      deriv(step(x, k3, dt), t + dt, k4);
      x.r += dt / 6 * (k1.r + 2 * k2.r + 2 * k3.r + k4.r);
      x.p += dt / 6 * (k1.p + 2 * k2.p + 2 * k3.p + k4.p);
      x.qj += dt / 6 * (k1.qj + 2 * k2.qj + 2 * k3.qj + k4.qj);
      x.v += dt / 6 * (k1.a + 2 * k2.a + 2 * k3.a + k4.a);
    }
    if (with_torque) {
      double worst = 0.0;
      for (int k = 2; k + 2 <= steps; ++k) {
        const double de = (-e[k + 2] + 8 * e[k + 1] - 8 * e[k - 1] + e[k - 2]) / (12 * dt);
        const double err = std::abs(de - power[k]) / (1.0 + scale[k]);
        worst = std::max(worst, err);
      }
      EXPECT_LT(worst, 1e-6);
      report("d(KE+PE)/dt vs v'tau (relative)", worst);
    } else {
      double drift = 0.0;
      for (double ek : e) drift = std::max(drift, std::abs(ek - e[0]));
      const double ke0 = std::abs(e[0]) + 1.0;
      EXPECT_LT(drift, 1e-9 * ke0);
      report("energy drift with tau = 0 (relative)", drift / ke0);
    }
  }
}

std::vector<std::string> cases() {
  std::vector<std::string> c;
  for (int k = 0; k < 8; ++k) c.push_back("random" + std::to_string(k));
  c.push_back("jvrc1");
  c.push_back("hrp4c");
  c.push_back("hrp4");
  return c;
}

INSTANTIATE_TEST_SUITE_P(Models, Dynamics, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           return param_info.param;
                         });

// integrate() is the exact flow of a constant body twist: compare with a fine RK4 of
// Rdot = R [w]x, pdot = R v; joints move linearly.
TEST(Integrate, MatchesTwistFlow) {
  Model model;
  make_random_model(77, 4, model);
  std::mt19937 rng(5);
  double worst = 0.0;
  for (int s = 0; s < 20; ++s) {
    const Configuration q = random_configuration(model, rng);
    const VectorV v = random_vector(model.nv(), rng, s < 5 ? 1e-7 : 3.0);
    const double dt = uniform(rng, 0.01, 1.0);
    Configuration out = q;
    integrate(model, q, v, dt, out);
    Matrix3 r = q.base_orientation.toRotationMatrix();
    Vector3 p = q.base_position_m;
    const Vector3 lin = v.head<3>();
    Matrix3 wx;
    const Vector3 w = v.segment<3>(3);
    wx << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    const int n = 4000;
    const double h = dt / n;
    for (int k = 0; k < n; ++k) {
      const Matrix3 k1 = r * wx, k2 = (r + h / 2 * k1) * wx, k3 = (r + h / 2 * k2) * wx,
                    k4 = (r + h * k3) * wx;
      const Vector3 l1 = r * lin, l2 = (r + h / 2 * k1) * lin, l3 = (r + h / 2 * k2) * lin,
                    l4 = (r + h * k3) * lin;
      r += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      p += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
    }
    const double err = std::max((out.base_orientation.toRotationMatrix() - r).norm(),
                                (out.base_position_m - p).norm());
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-10) << "sample " << s;
    EXPECT_NEAR(out.base_orientation.norm(), 1.0, 1e-14);
    EXPECT_LT((out.joint_positions - (q.joint_positions + v.tail(model.n_joints) * dt)).norm(),
              1e-14);
  }
  std::printf("integrate vs RK4 twist flow: max error %.3g\n", worst);
  // In place.
  Configuration q = random_configuration(model, rng);
  const VectorV v = random_vector(model.nv(), rng, 1.0);
  Configuration expected = q;
  integrate(model, q, v, 0.1, expected);
  integrate(model, q, v, 0.1, q);
  EXPECT_EQ(q.base_position_m, expected.base_position_m);
  EXPECT_EQ(q.joint_positions, expected.joint_positions);
}

// (10) Input statuses.
TEST(Statuses, SizeNanAndQuaternion) {
  auto model = std::make_unique<Model>();
  make_random_model(3, 6, *model);
  auto data = std::make_unique<Data>();
  init_data(*model, *data);
  std::mt19937 rng(9);
  const Configuration q = random_configuration(*model, rng);
  const VectorV v = random_vector(model->nv(), rng, 1.0);
  ASSERT_EQ(forward_kinematics(*model, *data, q, v), DynamicsStatus::kOk);
  const Isometry3 reference = data->body_placement[6];

  Configuration bad = q;
  bad.joint_positions.resize(5);
  EXPECT_EQ(forward_kinematics(*model, *data, bad, v), DynamicsStatus::kBadSize);
  EXPECT_EQ(forward_kinematics(*model, *data, q, VectorV::Zero(model->nv() - 1)),
            DynamicsStatus::kBadSize);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  bad = q;
  bad.joint_positions[2] = nan;
  EXPECT_EQ(forward_kinematics(*model, *data, bad, v), DynamicsStatus::kNanInput);
  bad = q;
  bad.base_position_m.y() = inf;
  EXPECT_EQ(forward_kinematics(*model, *data, bad, v), DynamicsStatus::kNanInput);
  bad = q;
  bad.base_orientation.x() = nan;
  EXPECT_EQ(forward_kinematics(*model, *data, bad, v), DynamicsStatus::kNanInput);
  VectorV bad_v = v;
  bad_v[4] = nan;
  EXPECT_EQ(forward_kinematics(*model, *data, q, bad_v), DynamicsStatus::kNanInput);

  // Slightly off-unit quaternions are renormalised (same placements); far ones rejected.
  bad = q;
  bad.base_orientation.coeffs() *= 1.0009;
  ASSERT_EQ(forward_kinematics(*model, *data, bad, v), DynamicsStatus::kOk);
  EXPECT_LT((data->body_placement[6].matrix() - reference.matrix()).norm(), 1e-12);
  bad.base_orientation.coeffs() = q.base_orientation.coeffs() * 0.998;
  EXPECT_EQ(forward_kinematics(*model, *data, bad, v), DynamicsStatus::kBadQuaternion);
  bad.base_orientation.coeffs().setZero();
  EXPECT_EQ(forward_kinematics(*model, *data, bad, v), DynamicsStatus::kBadQuaternion);

  ASSERT_EQ(forward_kinematics(*model, *data, q, v), DynamicsStatus::kOk);
  VectorV tau;
  EXPECT_EQ(inverse_dynamics(*model, *data, VectorV::Zero(3), tau), DynamicsStatus::kBadSize);
  VectorV a = VectorV::Zero(model->nv());
  a[7] = inf;
  EXPECT_EQ(inverse_dynamics(*model, *data, a, tau), DynamicsStatus::kNanInput);
  a[7] = 0.0;
  EXPECT_EQ(inverse_dynamics(*model, *data, a, tau), DynamicsStatus::kOk);
  EXPECT_EQ(tau.size(), model->nv());
  for (auto s : {DynamicsStatus::kOk, DynamicsStatus::kNanInput, DynamicsStatus::kBadSize,
                 DynamicsStatus::kBadQuaternion, DynamicsStatus::kBadIndex}) {
    EXPECT_GT(std::string(to_string(s)).size(), 0u);
  }
  // Out-of-range frames give a neutral answer instead of reading out of bounds.
  Matrix6V j;
  frame_jacobian(*model, *data, model->frames.size(), j);
  EXPECT_EQ(j.cols(), model->nv());
  EXPECT_EQ(j.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(frame_placement(*model, *data, -1).isApprox(Isometry3::Identity()));
}

}  // namespace
}  // namespace wbc::test
