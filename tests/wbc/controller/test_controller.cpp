// The whole-body QP controller on scripted HRP-4 scenes (hrp4_scenes.hpp). Oracles: Newton's
// law for the whole robot (sum of contact forces = m (cdd - g)), the friction pyramids and
// force bounds, the region's half-spaces, the KKT conditions of the QP it built, the moment
// balance behind the CoM admittance matrix, and the targets the tasks must reach.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "alloc_counter.hpp"
#include "hrp4_scenes.hpp"

namespace wbc::test {
namespace {

// Newton for the whole robot: sum f = m (cdd - g), cdd = Jcom qdd + drift at the solved qdd.
Vector3 newton_residual(const Hrp4Scene& s) {
  const Data& d = s.data->dynamics;
  const Vector3 cdd = d.com_jacobian * s.output.qdd + d.com_drift_mps2;
  Vector3 sum = Vector3::Zero();
  for (int c = 0; c < s.input.contacts.size(); ++c) sum += s.output.contact_forces_N[c];
  return sum - s.model->total_mass_kg * (cdd - s.model->gravity_mps2);
}

// Checks the physical invariants of the last solved tick (the controller's dynamics data still
// hold the state the QP was built at).
void expect_physical(const Hrp4Scene& s, const char* where) {
  ASSERT_EQ(s.output.status, ControllerStatus::kOk) << where;
  EXPECT_LT(newton_residual(s).norm(), 1e-6 * s.model->total_mass_kg * 9.81) << where;
  for (int c = 0; c < s.input.contacts.size(); ++c) {
    const ContactConstraint& k = s.input.contacts[c];
    const Vector3 f = s.output.contact_forces_N[c];
    const Vector3 m = s.output.contact_moments_Nm[c];
    const Matrix3 r = frame_placement(*s.model, s.data->dynamics, k.frame).linear();
    const double fn = r.col(2).dot(f);
    const double ft1 = r.col(0).dot(f), ft2 = r.col(1).dot(f);
    EXPECT_GE(fn, k.min_normal_force_N - 1e-6) << where << " contact " << c;
    EXPECT_LE(fn, k.max_normal_force_N + 1e-6) << where << " contact " << c;
    // The 4-edge pyramid inside the cone: |ft1| + |ft2| <= mu fn.
    EXPECT_LE(std::abs(ft1) + std::abs(ft2), k.friction * fn + 1e-6) << where << " contact " << c;
    // Unilateral point forces: the centre of pressure lies in the polygon's bounding box.
    if (fn > 1.0) {
      const Vector3 ml = r.transpose() * m;  // surface axes: ml = p x f summed, p in the plane
      const double cop_x = -ml.y() / fn, cop_y = ml.x() / fn;
      double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
      for (const auto& p : k.points_m) {
        xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
        ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
      }
      // Points lie in the plane z = 0, so tangential forces add no moment about x or y.
      EXPECT_GE(cop_x, xmin - 1e-9) << where;
      EXPECT_LE(cop_x, xmax + 1e-9) << where;
      EXPECT_GE(cop_y, ymin - 1e-9) << where;
      EXPECT_LE(cop_y, ymax + 1e-9) << where;
    }
  }
  for (int j = 0; j < s.model->n_joints; ++j) {
    const double tmax = s.model->limits[j].effort_max;
    if (std::isfinite(tmax)) {
      EXPECT_LE(std::abs(s.output.torques_Nm(j)), tmax + 1e-6) << where;
    }
  }
}

TEST(Controller, StandingForcesBalanceGravityAndRespectCones) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  for (int i = 0; i < 200; ++i) {
    ASSERT_EQ(s.step(), ControllerStatus::kOk) << "tick " << i;
    expect_physical(s, "standing");
  }
  // Standing still: the feet carry the weight, half each within a third.
  const double weight = s.model->total_mass_kg * 9.81;
  const double fz = s.output.contact_forces_N[0].z() + s.output.contact_forces_N[1].z();
  EXPECT_NEAR(fz, weight, 1e-3 * weight);
  EXPECT_GT(s.output.contact_forces_N[0].z(), weight / 6);
  EXPECT_GT(s.output.contact_forces_N[1].z(), weight / 6);
  EXPECT_GT(s.output.balance_margin_m, 0.0);
}

TEST(Controller, TorquesAndContactWrenchesSatisfyTheFullDynamics) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kTable), 0);
  ASSERT_EQ(s.step(), ControllerStatus::kOk);
  // RNEA at the solved qdd minus the contact wrenches through the frame Jacobians must be
  // [0 (unactuated base); the output torques].
  Data d = s.data->dynamics;  // the state the QP was built at
  VectorV id;
  ASSERT_EQ(inverse_dynamics(*s.model, d, s.output.qdd, id), DynamicsStatus::kOk);
  Matrix6V jac;
  for (int c = 0; c < s.input.contacts.size(); ++c) {
    frame_jacobian(*s.model, d, s.input.contacts[c].frame, jac);
    Vector6 w;
    w << s.output.contact_forces_N[c], s.output.contact_moments_Nm[c];
    id -= jac.transpose() * w;
  }
  const double scale = s.model->total_mass_kg * 9.81;
  EXPECT_LT(id.head(6).cwiseAbs().maxCoeff(), 1e-6 * scale);
  EXPECT_LT((id.tail(s.model->n_joints) - s.output.torques_Nm).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

TEST(Controller, PalmsReachContactsAndForcesConvergeInThePushStance) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.run_to(SceneStage::kPushBox), 0);
  expect_physical(s, "push box");
  // Force admittance: measured (spring) forces at their targets.
  const double table = s.input.measured_forces_N[s.table_contact].z();
  const double box = -s.input.measured_forces_N[s.box_contact].x();
  EXPECT_NEAR(table, kTableForce_N, 1.0);
  EXPECT_NEAR(box, kBoxForce_N, 1.0);
  // The QP's own force distribution carries the same forces.
  EXPECT_NEAR(s.output.contact_forces_N[s.table_contact].z(), kTableForce_N, 2.0);
  EXPECT_NEAR(-s.output.contact_forces_N[s.box_contact].x(), kBoxForce_N, 2.0);
  // Palms where they were sent (in the plane of their surfaces).
  const Isometry3 rh = s.surface_pose(s.right_hand);
  const Isometry3 lh = s.surface_pose(s.left_hand);
  EXPECT_NEAR(rh.translation().x(), 0.40, 2e-3);
  EXPECT_NEAR(rh.translation().y(), -0.30, 2e-3);
  EXPECT_NEAR(lh.translation().y(), 0.30, 2e-3);
  EXPECT_NEAR(lh.translation().z(), 0.85, 2e-3);
  EXPECT_GT(s.output.balance_margin_m, 0.0);
}

TEST(Controller, EveryTickOfTheScriptIsPhysicalAndInsideTheRegion) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  double worst_margin = balance::kInfinity;
  int ticks = 0, max_iterations = 0;
  s.on_tick = [&](const Hrp4Scene& scene, ControllerStatus st) {
    ++ticks;
    if (st != ControllerStatus::kOk) return;  // counted by run_to
    expect_physical(scene, "script");
    if (scene.input.region)
      worst_margin =
          std::min(worst_margin, balance::signed_margin_m(*scene.input.region, scene.output.com_m));
    max_iterations = std::max(max_iterations, scene.output.qp_iterations);
  };
  EXPECT_EQ(s.run_to(SceneStage::kPushBox), 0);
  EXPECT_GT(ticks, 1000);
  EXPECT_GT(worst_margin, -1e-3);
  std::printf("%d ticks, worst balance margin %.4f m, max QP iterations %d\n", ticks, worst_margin,
              max_iterations);
}

TEST(Controller, RunsOnTheNewestRegionTheBalanceWorkerPublished) {
  // Timing-dependent by nature (which tick sees which region): invariants only.
  balance::RegionWorker worker;
  balance::RegionSettings rs;
  rs.tolerance_m = 1e-3;
  ASSERT_TRUE(worker.start(balance::RegionMethod::kExact, rs));
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  s.worker = &worker;
  ASSERT_TRUE(s.update_region());
  int with_region = 0, ticks = 0;
  double worst_margin = balance::kInfinity;
  s.on_tick = [&](const Hrp4Scene& scene, ControllerStatus st) {
    ++ticks;
    if (st != ControllerStatus::kOk || !scene.input.region) return;
    ++with_region;
    worst_margin =
        std::min(worst_margin, balance::signed_margin_m(*scene.input.region, scene.output.com_m));
  };
  EXPECT_EQ(s.run_to(SceneStage::kPushBox), 0);
  EXPECT_GT(with_region, ticks * 9 / 10);
  EXPECT_GT(worst_margin, -1e-3);
  EXPECT_GE(worker.computed_count(), 3u);
  worker.stop();
}

TEST(Controller, RobustRegionWithManyFacesOnlyTheNearestBecomeRows) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  s.robust = true;
  s.region_tolerance_m = 1e-5;  // a fine region: many faces near any boundary point
  ASSERT_TRUE(s.update_region());
  EXPECT_EQ(s.run_to(SceneStage::kTable), 0);
  // Drive the CoM backwards, away from the hand, against the region's faces there.
  s.input.com.enabled = true;
  s.input.com.target_m = s.output.com_m + Vector3(-0.25, 0.1, 0.0);
  s.input.com.stiffness = 4.0;
  s.input.com.damping = 4.0;
  // A wide activation distance: more planes qualify than the row budget takes.
  s.settings.balance.activation_distance_m = 0.25;
  s.settings.balance.damping_mps = 0.5;
  int max_rows = 0, max_faces = 0, not_nearest = 0;
  double worst_margin = balance::kInfinity;
  s.on_tick = [&](const Hrp4Scene& scene, ControllerStatus st) {
    if (st != ControllerStatus::kOk || !scene.input.region) return;
    max_rows = std::max(max_rows, scene.output.balance_rows);
    // The rows are the nearest planes: none left out is nearer than one taken.
    const balance::Region& region = *scene.input.region;
    const auto& taken = scene.data->selected_planes;
    auto distance = [&](int h) {
      return region.halfspaces[h].offset - region.halfspaces[h].normal.dot(scene.output.com_m);
    };
    double farthest_taken = -balance::kInfinity;
    for (int i = 0; i < taken.size(); ++i)
      farthest_taken = std::max(farthest_taken, distance(taken[i]));
    for (int h = 0; h < region.halfspaces.size(); ++h) {
      bool in = false;
      for (int i = 0; i < taken.size(); ++i) in = in || taken[i] == h;
      if (!in && taken.size() > 0 && distance(h) < farthest_taken - 1e-12) ++not_nearest;
    }
    max_faces = std::max(max_faces, scene.input.region->halfspaces.size());
    worst_margin =
        std::min(worst_margin, balance::signed_margin_m(*scene.input.region, scene.output.com_m));
  };
  for (int i = 0; i < 600; ++i) ASSERT_EQ(s.step(), ControllerStatus::kOk) << i;
  EXPECT_GT(max_faces, 100) << "a robust multi-contact region has many faces";
  EXPECT_EQ(max_rows, s.settings.balance.max_planes) << "the row budget was never reached";
  EXPECT_EQ(not_nearest, 0);
  EXPECT_GT(worst_margin, -1e-3);
  std::printf("robust regions: up to %d faces, up to %d rows, worst margin %.4f m\n", max_faces,
              max_rows, worst_margin);
}

TEST(Controller, RemovingAContactRampsItsForceToZeroFirst) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kPushBox), 0);
  const int box = s.box_contact;
  ASSERT_EQ(box, s.input.contacts.size() - 1);
  const int task = s.input.force_tasks.size() - 1;
  ASSERT_EQ(s.input.force_tasks[task].contact, box);
  // Ramp out over 1 s: force bound and target to zero; every tick physical.
  const double t0 = s.time_s;
  while (s.time_s < t0 + 1.5) {
    const double r = 1.0 - smooth_step(s.time_s, t0, 1.0);
    s.input.contacts[box].max_normal_force_N = 2.0 * kBoxForce_N * r;
    s.input.force_tasks[task].target_normal_force_N = kBoxForce_N * r;
    ASSERT_EQ(s.step(), ControllerStatus::kOk);
    expect_physical(s, "ramp out");
  }
  EXPECT_LT(s.output.contact_forces_N[box].norm(), 1e-6);
  EXPECT_LT(s.input.measured_forces_N[box].norm(), 1.0) << "the palm backs off the box";
  // Now the contact can go without a jump in the other forces; as a scenario would, a pose
  // task takes over the palm where the contact leaves it.
  const Vector3 table_before = s.output.contact_forces_N[s.table_contact];
  FrameTask hold;
  hold.frame = s.input.contacts[box].frame;
  hold.target = s.surface_pose(s.left_hand);
  (void)s.input.frame_tasks.push_back(hold);
  s.input.force_tasks.pop_back();
  s.input.contacts.pop_back();
  s.box_contact = -1;
  ASSERT_TRUE(s.update_region());
  ASSERT_EQ(s.step(), ControllerStatus::kOk);
  EXPECT_LT((s.output.contact_forces_N[s.table_contact] - table_before).norm(), 1.0);
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(s.step(), ControllerStatus::kOk);
    expect_physical(s, "after removal");
  }
}

TEST(Controller, BalanceConstraintStopsACoMTaskThatLeavesTheRegion) {
  for (const bool constrained : {true, false}) {
    Hrp4Scene s;
    ASSERT_TRUE(s.ok);
    s.settings.balance.enabled = constrained;
    ASSERT_EQ(s.run_to(SceneStage::kStanding), 0);
    // Ask the CoM to go 25 cm forward: far outside the feet's support polygon.
    s.input.com.enabled = true;
    s.input.com.target_m = s.output.com_m + Vector3(0.25, 0.0, 0.0);
    s.input.com.stiffness = 4.0;
    s.input.com.damping = 4.0;
    double worst_margin = balance::kInfinity;
    for (int i = 0; i < 600; ++i) {
      if (s.step() != ControllerStatus::kOk) break;
      worst_margin = std::min(worst_margin, balance::signed_margin_m(*s.region, s.output.com_m));
    }
    if (constrained) {
      EXPECT_GT(worst_margin, -1e-3) << "the damper lets the CoM out";
      EXPECT_LT(worst_margin, s.settings.balance.activation_distance_m)
          << "the CoM never approached the boundary: the test would not test the constraint";
      EXPECT_GT(s.output.balance_rows, 0);
    } else {
      EXPECT_LT(worst_margin, -0.02) << "without the constraint the CoM task should leave";
    }
  }
}

TEST(Controller, PostureTaskConvergesAndJointDampersHoldLimits) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kStanding), 0);
  const int elbow = s.model->find_joint("R_ELBOW_P");
  const int shoulder = s.model->find_joint("L_SHOULDER_P");
  ASSERT_GE(elbow, 0);
  ASSERT_GE(shoulder, 0);
  const double target = s.input.q.joint_positions(elbow) - 0.3;
  s.input.posture.target_rad(elbow) = target;
  // Beyond the upper limit: the damper must stop the joint inside.
  const double qmax = s.model->limits[shoulder].position_max;
  s.input.posture.target_rad(shoulder) = qmax + 0.5;
  s.input.posture.weight = 10.0;
  double max_shoulder = -1e9;
  for (int i = 0; i < 800; ++i) {
    ASSERT_EQ(s.step(), ControllerStatus::kOk) << i;
    max_shoulder = std::max(max_shoulder, s.input.q.joint_positions(shoulder));
  }
  EXPECT_NEAR(s.input.q.joint_positions(elbow), target, 2e-3);
  EXPECT_LE(max_shoulder, qmax);
  EXPECT_GT(max_shoulder, qmax - s.settings.joint_dampers.activation_distance_rad);
}

TEST(Controller, MovingContactFollowsItsCommandedSlide) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kTable), 0);
  const Isometry3 before = s.surface_pose(s.right_hand);
  ContactConstraint& c = s.input.contacts[s.table_contact];
  c.reference_velocity(1) = 0.04;  // slide 4 cm/s to the left along the table
  for (int i = 0; i < 200; ++i) {
    ASSERT_EQ(s.step(), ControllerStatus::kOk);
    expect_physical(s, "sliding");
  }
  const Isometry3 after = s.surface_pose(s.right_hand);
  EXPECT_NEAR(after.translation().y() - before.translation().y(), 0.04, 4e-3);
  EXPECT_NEAR(after.translation().x(), before.translation().x(), 2e-3);
  EXPECT_NEAR(s.input.measured_forces_N[s.table_contact].z(), kTableForce_N, 3.0);
}

TEST(Controller, ComAdmittanceMatrixFollowsTheMomentBalance) {
  // Oracle: with the moment balance r x f + c x m g = 0 holding for (c, f), the CoM shifted by
  // K df satisfies it again (x and y rows) for f + df (gain 1).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double m = 39.0, g = 9.81;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3 r(u(rng), u(rng), 0.5 + 0.5 * u(rng));
    const Vector3 df(10 * u(rng), 10 * u(rng), 10 * u(rng));
    const Eigen::Matrix3d k = com_admittance_matrix(r, m, g, 1.0);
    const Vector3 dc = k * df;
    const Vector3 moment = r.cross(df) + dc.cross(Vector3(0, 0, -m * g));
    EXPECT_NEAR(moment.x(), 0.0, 1e-9);
    EXPECT_NEAR(moment.y(), 0.0, 1e-9);
    EXPECT_EQ(dc.z(), 0.0);
  }
}

TEST(Controller, ComAdmittanceMovesTheCoMTowardsMoreHandForce) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kTable), 0);
  // Ask for more downward push on the table than measured: the CoM must move towards the
  // hand (forward and to the right), as the moment balance predicts.
  s.input.com_admittance.enabled = true;
  s.input.com_admittance.contact = s.table_contact;
  s.input.com_admittance.target_force_N = Vector3(0, 0, kTableForce_N + 15.0);
  s.input.com_admittance.gain = 1.0;
  const Vector3 c0 = s.output.com_m;
  for (int i = 0; i < 100; ++i) ASSERT_EQ(s.step(), ControllerStatus::kOk);
  const Vector3 v = s.output.com_admittance_velocity_mps;
  EXPECT_GT(v.x(), 0.0);
  EXPECT_LT(v.y(), 0.0);
  const Vector3 dc = s.output.com_m - c0;
  EXPECT_GT(dc.x(), 1e-3);
  EXPECT_LT(dc.y(), -1e-4);
}

// KKT conditions of a solved QP, computed here from the problem data and the multipliers:
// stationarity, primal feasibility, dual signs and complementarity (scaled residuals).
struct Kkt {
  double stationarity = 0, primal = 0, complementarity = 0;
  int wrong_signs = 0;
};
Kkt kkt_of(const QpProblem& qp, const QpWorkspace& w) {
  Kkt k;
  const int n = qp.n;
  const QpVector x = w.x.head(n);
  QpVector residual = qp.H.topLeftCorner(n, n) * x + qp.g.head(n) - w.z_bound.head(n);
  if (qp.me > 0) residual -= qp.A_eq.topRows(qp.me).leftCols(n).transpose() * w.y_eq.head(qp.me);
  if (qp.mi > 0) residual -= qp.C.topRows(qp.mi).leftCols(n).transpose() * w.z_in.head(qp.mi);
  k.stationarity = residual.cwiseAbs().maxCoeff() / (1.0 + qp.g.head(n).cwiseAbs().maxCoeff());
  auto side = [&](double value, double lo, double hi, double z) {
    const double scale = 1.0 + std::abs(value);
    k.primal = std::max(k.primal, std::max(lo - value, value - hi) / scale);
    if (z > 0) k.complementarity = std::max(k.complementarity, z * std::abs(value - lo) / scale);
    if (z < 0) k.complementarity = std::max(k.complementarity, -z * std::abs(value - hi) / scale);
    if ((z > 0 && !std::isfinite(lo)) || (z < 0 && !std::isfinite(hi))) ++k.wrong_signs;
  };
  for (int i = 0; i < qp.me; ++i) {
    const double ax = qp.A_eq.row(i).head(n).dot(x);
    k.primal = std::max(k.primal, std::abs(ax - qp.b_eq(i)) / (1.0 + std::abs(qp.b_eq(i))));
  }
  for (int i = 0; i < qp.mi; ++i) side(qp.C.row(i).head(n).dot(x), qp.l(i), qp.u(i), w.z_in(i));
  for (int i = 0; i < n; ++i) side(x(i), qp.x_lower(i), qp.x_upper(i), w.z_bound(i));
  return k;
}

void expect_kkt(const Hrp4Scene& s, const char* where) {
  const Kkt k = kkt_of(s.data->qp, s.data->qp_workspace);
  EXPECT_LT(k.stationarity, 1e-8) << where;
  EXPECT_LT(k.primal, 1e-8) << where;
  EXPECT_LT(k.complementarity, 1e-6) << where;
  EXPECT_EQ(k.wrong_signs, 0) << where;
}

TEST(Controller, KktOfEveryQpTheScriptBuilt) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  Kkt worst;
  int solved = 0;
  s.on_tick = [&](const Hrp4Scene& scene, ControllerStatus st) {
    if (st != ControllerStatus::kOk) return;
    ++solved;
    expect_kkt(scene, "script");
    const Kkt k = kkt_of(scene.data->qp, scene.data->qp_workspace);
    worst.stationarity = std::max(worst.stationarity, k.stationarity);
    worst.primal = std::max(worst.primal, k.primal);
    worst.complementarity = std::max(worst.complementarity, k.complementarity);
  };
  EXPECT_EQ(s.run_to(SceneStage::kPushBox), 0);
  const QpProblem& qp = s.data->qp;
  std::printf(
      "%d QPs (push box: n=%d me=%d mi=%d, %d active): worst stationarity %.1e, "
      "primal %.1e, complementarity %.1e\n",
      solved, qp.n, qp.me, qp.mi, s.data->qp_workspace.active_count, worst.stationarity,
      worst.primal, worst.complementarity);
}

// When the contact set changes, the previous working set is carried into the new QP's rows and
// columns (build_qp). Oracle: the same QP solved cold (no warm start) in a workspace of its own;
// the strictly convex QP has one optimum, so both solutions agree to rounding.
TEST(Controller, WarmStartAcrossContactChangesGivesTheColdSolution) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  auto cold = std::make_unique<QpWorkspace>();
  QpSettings cold_settings;
  cold_settings.warm_start = false;
  int previous_contacts = -1, changes = 0, warm_iterations = 0, cold_iterations = 0;
  double worst = 0.0;
  s.on_tick = [&](const Hrp4Scene& scene, ControllerStatus st) {
    const int contacts = scene.input.contacts.size();
    const bool changed = previous_contacts >= 0 && contacts != previous_contacts;
    previous_contacts = contacts;
    if (!changed || st != ControllerStatus::kOk) return;
    ++changes;
    cold->active_count = 0;
    ASSERT_EQ(solve_qp(scene.data->qp, cold_settings, *cold), QpStatus::kOptimal);
    const int n = scene.data->qp.n;
    const double diff =
        (cold->x.head(n) - scene.data->qp_workspace.x.head(n)).cwiseAbs().maxCoeff();
    worst = std::max(worst, diff / (1.0 + cold->x.head(n).cwiseAbs().maxCoeff()));
    warm_iterations += scene.data->qp_workspace.iterations;
    cold_iterations += cold->iterations;
  };
  EXPECT_EQ(s.run_to(SceneStage::kPushBox), 0);
  EXPECT_GE(changes, 2);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(warm_iterations, cold_iterations);
  std::printf(
      "%d contact changes: relative difference to the cold solve %.1e; iterations %d "
      "(warm) vs %d (cold)\n",
      changes, worst, warm_iterations, cold_iterations);
}

// A contact whose force task ends (the push of push-box: its normal becomes a constrained
// axis) starts the next QP with its edge weights at their zero bounds: the warm start must
// still give the cold solve's optimum, and then warm-start the following ticks as before.
TEST(Controller, WarmStartWhenAForceTaskEndsGivesTheColdSolution) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kPushBox), 0);
  const int box = s.box_contact;
  const int task = s.input.force_tasks.size() - 1;
  ASSERT_EQ(s.input.force_tasks[task].contact, box);
  auto cold = std::make_unique<QpWorkspace>();
  QpSettings cold_settings;
  cold_settings.warm_start = false;
  s.input.force_tasks.pop_back();
  s.input.contacts[box].constrained_axes[2] = true;
  s.input.contacts[box].reference_velocity.setZero();
  s.input.contacts[box].reference_acceleration.setZero();
  double worst = 0.0;
  for (int tick = 0; tick < 20; ++tick) {
    ASSERT_EQ(s.step(), ControllerStatus::kOk);
    expect_physical(s, "force task ended");
    cold->active_count = 0;
    ASSERT_EQ(solve_qp(s.data->qp, cold_settings, *cold), QpStatus::kOptimal);
    const int n = s.data->qp.n;
    const double diff = (cold->x.head(n) - s.data->qp_workspace.x.head(n)).cwiseAbs().maxCoeff();
    worst = std::max(worst, diff / (1.0 + cold->x.head(n).cwiseAbs().maxCoeff()));
    if (tick == 0)
      std::printf("force task ended: %d active-set changes (warm) vs %d (cold)\n",
                  s.data->qp_workspace.iterations, cold->iterations);
  }
  EXPECT_LT(worst, 1e-9);
}

// The per-tick budget of active-set changes: from a cold start in the push stance (many
// changes) each tick makes at most the budget, holds (the last command, zero velocity) and
// continues from its working set; the first solved tick has the optimum of its own QP, which a
// cold uncapped solve gives independently.
TEST(Controller, PerTickChangeBudgetHoldsThenContinuesToTheColdSolution) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kPushBox), 0);
  constexpr int kBudget = 2;
  s.settings.max_active_set_changes_per_tick = kBudget;
  s.data->qp_workspace.active_count = 0;  // cold start: more changes than one tick's budget
  int held = 0, max_changes = 0;
  ControllerStatus st = ControllerStatus::kQpContinued;
  while (st == ControllerStatus::kQpContinued && held < 200) {
    const Configuration command = s.input.q;
    st = s.step();
    max_changes = std::max(max_changes, s.output.qp_iterations);
    if (st == ControllerStatus::kQpContinued) {
      ++held;
      EXPECT_TRUE(s.output.hold);
      EXPECT_EQ(s.output.q_next.joint_positions, command.joint_positions);
      EXPECT_EQ(s.output.v_next.norm(), 0.0);
    }
  }
  ASSERT_EQ(st, ControllerStatus::kOk) << held << " held ticks";
  expect_physical(s, "after the continued ticks");
  EXPECT_GE(held, 1);
  EXPECT_LE(max_changes, kBudget);
  auto cold = std::make_unique<QpWorkspace>();
  QpSettings cold_settings;
  cold_settings.warm_start = false;
  ASSERT_EQ(solve_qp(s.data->qp, cold_settings, *cold), QpStatus::kOptimal);
  const int n = s.data->qp.n;
  const double diff = (cold->x.head(n) - s.data->qp_workspace.x.head(n)).cwiseAbs().maxCoeff();
  EXPECT_LT(diff / (1.0 + cold->x.head(n).cwiseAbs().maxCoeff()), 1e-9);
  std::printf("budget %d: %d held ticks, then optimal; the cold solve needs %d changes\n", kBudget,
              held, cold->iterations);
}

TEST(Controller, InfeasibleContactsGiveAStatusAndAFiniteHold) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kStanding), 0);
  const Configuration q_before = s.input.q;
  // No torque at any joint and no force at the feet: the only motion left is free fall, which
  // the fixed-foot constraints forbid. (More foot force than the weight is not infeasible: the
  // CoM may accelerate upwards.)
  auto weak = std::make_unique<Model>(*s.model);
  for (int j = 0; j < weak->n_joints; ++j) weak->limits[j].effort_max = 0.0;
  auto data = make_controller_data();
  ASSERT_EQ(init_controller(*weak, s.settings, *data), ControllerStatus::kOk);
  for (auto& c : s.input.contacts) c.max_normal_force_N = 0.0;
  const ControllerStatus st = update(*weak, s.settings, *data, s.input, s.output);
  EXPECT_EQ(st, ControllerStatus::kQpInfeasible) << to_string(st);
  EXPECT_TRUE(s.output.hold);
  EXPECT_TRUE(s.output.q_next.joint_positions.isApprox(q_before.joint_positions, 0.0));
  EXPECT_TRUE(s.output.v_next.isZero(0.0));
  EXPECT_TRUE(s.output.qdd.allFinite());
  EXPECT_TRUE(s.output.torques_Nm.allFinite());
}

TEST(Controller, BadInputsGiveStatusesNeverNaN) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kStanding), 0);
  {
    ControllerInput in = s.input;
    in.q.joint_positions(3) = std::nan("");
    EXPECT_EQ(update(*s.model, s.settings, *s.data, in, s.output), ControllerStatus::kNanInput);
    EXPECT_TRUE(s.output.hold);
    EXPECT_TRUE(s.output.q_next.joint_positions.allFinite());
  }
  {
    ControllerInput in = s.input;
    in.measured_forces_N[0].x() = std::nan("");
    EXPECT_EQ(update(*s.model, s.settings, *s.data, in, s.output), ControllerStatus::kNanInput);
  }
  {
    ControllerInput in = s.input;
    in.contacts[0].frame = 10000;  // unknown frame
    EXPECT_EQ(update(*s.model, s.settings, *s.data, in, s.output), ControllerStatus::kBadInput);
  }
  {
    ControllerInput in = s.input;
    in.contacts[0].points_m.clear();  // empty polygon
    EXPECT_EQ(update(*s.model, s.settings, *s.data, in, s.output), ControllerStatus::kBadInput);
  }
  {
    ControllerInput in = s.input;
    ForceAdmittanceTask t;
    t.contact = 0;  // a foot whose normal axis is constrained: cannot regulate force
    (void)in.force_tasks.push_back(t);
    EXPECT_EQ(update(*s.model, s.settings, *s.data, in, s.output), ControllerStatus::kBadInput);
  }
  {
    ControllerInput in = s.input;
    in.contacts[1].min_normal_force_N = 10;
    in.contacts[1].max_normal_force_N = 5;  // inconsistent bounds
    EXPECT_EQ(update(*s.model, s.settings, *s.data, in, s.output), ControllerStatus::kBadInput);
  }
  {
    ControllerInput in = s.input;
    in.q.base_orientation.coeffs() *= 3.0;  // not a rotation
    EXPECT_EQ(update(*s.model, s.settings, *s.data, in, s.output),
              ControllerStatus::kDynamicsError);
    EXPECT_TRUE(s.output.q_next.joint_positions.allFinite());
  }
  // And the controller recovers on the next good input.
  EXPECT_EQ(s.step(), ControllerStatus::kOk);
}

TEST(Controller, NoAllocationDuringTheControlStep) {
  Hrp4Scene s;
  ASSERT_TRUE(s.ok);
  ASSERT_EQ(s.run_to(SceneStage::kPushBox), 0);
  balance::test::AllocationGuard guard;
  int failures = 0;
  for (int i = 0; i < 50; ++i)
    if (update(*s.model, s.settings, *s.data, s.input, s.output) != ControllerStatus::kOk)
      ++failures;
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(n, 0u) << guard.report();
}

TEST(Controller, DeterministicBitForBit) {
  Hrp4Scene a, b;
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(a.run_to(SceneStage::kPushBox), 0);
  EXPECT_EQ(b.run_to(SceneStage::kPushBox), 0);
  EXPECT_EQ(a.input.q.joint_positions, b.input.q.joint_positions);
  EXPECT_EQ(a.input.q.base_position_m, b.input.q.base_position_m);
  EXPECT_EQ(a.output.qdd, b.output.qdd);
  for (int c = 0; c < a.input.contacts.size(); ++c)
    EXPECT_EQ(a.output.contact_forces_N[c], b.output.contact_forces_N[c]);
}

}  // namespace
}  // namespace wbc::test
