// Construction of the ODE world (create()): the robot's tree (SceneConfig::robot) into ODE bodies,
// hinges, force-torque sensors and collision boxes, then the environment and the warm-up of ODE's
// lazy allocations. Configure time only: allocates. The stepping is physics_world.cpp.
#include <ode/ode.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "physics_world_ode.hpp"
#include "sim/physics_world.hpp"

namespace sim {

using namespace detail;

namespace {

enum GeomTag : uintptr_t { kTagRobot = 1, kTagFloor = 2, kTagTable = 3, kTagBox = 4 };

void set_tag(dGeomID g, GeomTag tag) { dGeomSetData(g, reinterpret_cast<void*>(tag)); }

// Mass properties accumulated in a body's reference frame.
struct MassAccum {
  double m = 0.0;
  Vector3 first = Vector3::Zero();
  Matrix3 inertia_origin = Matrix3::Zero();  // about the reference origin
  void add(double mass, const Vector3& com, const Matrix3& inertia_com) {
    m += mass;
    first += mass * com;
    inertia_origin +=
        inertia_com + mass * (com.squaredNorm() * Matrix3::Identity() - com * com.transpose());
  }
  [[nodiscard]] Vector3 com() const { return m > 0.0 ? Vector3(first / m) : Vector3::Zero(); }
  [[nodiscard]] Matrix3 inertia_com() const {
    const Vector3 c = com();
    return inertia_origin - m * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
  }
};

struct Piece {
  double m = 0.0;
  Vector3 com = Vector3::Zero();
  Matrix3 inertia = Matrix3::Zero();
};

// Cuts a link's equivalent uniform box (principal axes of `inertia`, one along `n`) by the plane
// through `p` with normal `n`; `near` gets the part on the side of `origin`. Fractions are
// clamped to [2 %, 98 %] so that neither piece is empty.
bool split_box(double m, const Vector3& com, const Matrix3& inertia, const Vector3& p,
               const Vector3& n, const Vector3& origin, Piece& near, Piece& far) {
  if (m <= 0.0) return false;
  Eigen::SelfAdjointEigenSolver<Matrix3> es(inertia);
  const Matrix3 V = es.eigenvectors();
  const Vector3 lam = es.eigenvalues();
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(V.col(i).dot(n)) > std::abs(V.col(k).dot(n))) k = i;
  if (std::abs(V.col(k).dot(n)) < 0.999) return false;
  Vector3 d2;  // squared box edge lengths along the principal axes
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    d2[i] = std::max(0.0, 6.0 / m * (lam[a] + lam[b] - lam[i]));
  }
  const double h = 0.5 * std::sqrt(d2[k]);
  if (h <= 0.0) return false;
  const Vector3 u =
      V.col(k).dot(n) > 0.0 ? Vector3(V.col(k)) : Vector3(-V.col(k));  // = n, principal
  const double s_raw = u.dot(p - com);  // plane coordinate from the CoM along u
  const double sigma = u.dot(origin - p) >= 0.0 ? 1.0 : -1.0;
  const double s = std::clamp(s_raw, -h + 0.04 * h, h - 0.04 * h);
  auto make = [&](double a, double b) {
    Piece piece;
    const double len = b - a;
    piece.m = m * len / (2.0 * h);
    piece.com = com + u * (0.5 * (a + b));
    Vector3 e = d2;
    e[k] = len * len;
    Vector3 diag;
    for (int i = 0; i < 3; ++i) {
      const int a2 = (i + 1) % 3, b2 = (i + 2) % 3;
      diag[i] = piece.m / 12.0 * (e[a2] + e[b2]);
    }
    piece.inertia = V * diag.asDiagonal() * V.transpose();
    return piece;
  };
  if (sigma > 0.0) {
    near = make(s, h);
    far = make(-h, s);
  } else {
    near = make(-h, s);
    far = make(s, h);
  }
  return true;
}

}  // namespace

namespace detail {

bool ode_ready() {
  static const bool ok = [] {
    if (dInitODE2(0) == 0) return false;
    dSetErrorHandler(&PhysicsWorld::Impl::on_error);
    dSetDebugHandler(&PhysicsWorld::Impl::on_debug);
    dSetMessageHandler(&PhysicsWorld::Impl::on_message);
    return dCheckConfiguration("ODE_double_precision") != 0;
  }();
  if (!ok) return false;
  thread_local const bool thread_ok = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  return thread_ok;
}

}  // namespace detail

PhysicsWorld::PhysicsWorld() : ode_(std::make_unique<OdeStorage>()) {}

PhysicsWorld::~PhysicsWorld() { destroy(); }

void PhysicsWorld::destroy() {
  if (contacts_ != nullptr) dJointGroupDestroy(static_cast<dJointGroupID>(contacts_));
  for (void* g : robot_geoms_) dGeomDestroy(G(g));
  if (floor_geom_ != nullptr) dGeomDestroy(G(floor_geom_));
  if (table_geom_ != nullptr) dGeomDestroy(G(table_geom_));
  if (box_geom_ != nullptr) dGeomDestroy(G(box_geom_));
  if (world_ != nullptr) dWorldDestroy(static_cast<dWorldID>(world_));  // bodies, joints
  contacts_ = floor_geom_ = table_geom_ = box_geom_ = box_body_ = world_ = space_ = nullptr;
  robot_geoms_.clear();
  robot_geom_ft_part_.clear();
  links_.clear();
  joints_.clear();
  bodies_.clear();
  fts_.clear();
  collision_pairs_.clear();
  sole_frames_.clear();
  imu_frame_ = -1;
  robot_mass_ = 0.0;
  status_ = Status::kNotReady;
}

// The robot's tree into the world's links, joints, bodies, sensors and collision boxes
// (depth first, bodies parents first), then the ODE bodies, hinges and geoms.
struct PhysicsWorld::RobotBuilder {
  struct GeomSpec {
    int body;
    int ft_part;
    Isometry3 in_ref;
    Vector3 size;
  };
  // The plane of the sensor a link carries (far_part < 0: none).
  struct SensorPlane {
    int far_part = -1;
    Vector3 p = Vector3::Zero();
    Vector3 n = Vector3::UnitZ();
  };

  PhysicsWorld& w;
  const SceneConfig& config;
  const RobotDescription& robot;
  std::vector<MassAccum> mass;
  std::vector<Isometry3> link_in_ref;
  std::vector<int> body_parent;  // parent body (-1: root)
  std::vector<GeomSpec> geoms;
  std::vector<MassAccum> far_mass;  // per sensor (build order): the part beyond it, ref frame
  std::vector<int> joint_slot;      // movable joint index (file order)
  Status build = Status::kOk;

  [[nodiscard]] Status read_tree(int& root);
  [[nodiscard]] bool is_ft(const std::string& name) const {
    return std::find(config.ft_sensor_frames.begin(), config.ft_sensor_frames.end(), name) !=
           config.ft_sensor_frames.end();
  }
  int new_body(int parent) {
    w.bodies_.emplace_back();
    mass.emplace_back();
    body_parent.push_back(parent);
    return static_cast<int>(w.bodies_.size()) - 1;
  }
  static void add_inertial(MassAccum& acc, const Isometry3& in_ref, const LinkInertial& in) {
    if (!in.present || in.mass_kg <= 0.0) return;
    const Isometry3 t = in_ref * in.origin;
    acc.add(in.mass_kg, t.translation(), t.linear() * in.inertia * t.linear().transpose());
  }
  void process(int link, int body, const Isometry3& in_ref, int part);
  [[nodiscard]] bool add_ft_sensor(const RobotLink& link, int body, const Isometry3& in_ref,
                                   int part, int ft_joint, SensorPlane& plane);
  [[nodiscard]] Status order_ft_sensors();
  [[nodiscard]] Status mass_properties();
  [[nodiscard]] Status create_ode_bodies_and_joints();
  void create_geoms();
};

Status PhysicsWorld::RobotBuilder::read_tree(int& root) {
  // The description is the caller's plain struct: check that it is a tree.
  const int n_links = static_cast<int>(robot.links.size());
  std::vector<int> parent_joint(n_links, -1);
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const int parent = robot.joints[j].parent_link, child = robot.joints[j].child_link;
    if (parent < 0 || parent >= n_links || child < 0 || child >= n_links)
      return Status::kBadDescription;
    if (parent_joint[child] >= 0) return Status::kBadDescription;  // two parents
    parent_joint[child] = static_cast<int>(j);
  }
  root = -1;
  for (int l = 0; l < n_links; ++l)
    if (parent_joint[l] < 0) {
      if (root >= 0) return Status::kBadDescription;  // two roots
      root = l;
    }
  if (root < 0) return Status::kBadDescription;

  w.links_.resize(n_links);
  for (int l = 0; l < n_links; ++l) w.links_[l].name = robot.links[l].name;
  link_in_ref.assign(n_links, Isometry3::Identity());
  int movable = 0;
  for (const RobotJoint& j : robot.joints)
    if (j.type != RobotJointType::kFixed) ++movable;
  if (movable > kMaxJoints) return Status::kCapacityExceeded;
  if (config.ft_sensor_frames.size() > static_cast<std::size_t>(kMaxFtSensors))
    return Status::kCapacityExceeded;
  joint_slot.assign(robot.joints.size(), -1);
  {
    int next = 0;
    for (std::size_t j = 0; j < robot.joints.size(); ++j)
      if (robot.joints[j].type != RobotJointType::kFixed) joint_slot[j] = next++;
  }
  w.joints_.resize(movable);
  return Status::kOk;
}

// A sensor on `link` (its fixed child `ft_joint`): the link keeps one rigid body; its equivalent
// uniform box is cut only to know the mass properties of the part beyond the sensor (its two
// pieces add up to the link). False (build set) when the layout is not supported.
bool PhysicsWorld::RobotBuilder::add_ft_sensor(const RobotLink& link, int body,
                                               const Isometry3& in_ref, int part, int ft_joint,
                                               SensorPlane& plane) {
  if (!in_ref.isApprox(Isometry3::Identity()) || part >= 0) {
    build = Status::kUnsupportedModel;  // the sensor link must carry its own body
    return false;
  }
  plane.far_part = static_cast<int>(w.fts_.size());
  far_mass.emplace_back();
  const Isometry3 s = robot.joints[ft_joint].origin;
  plane.p = s.translation();
  plane.n = s.linear().col(2);
  FtInfo ft;
  ft.name = robot.links[robot.joints[ft_joint].child_link].name;
  ft.body = body;
  ft.in_ref = s;
  w.fts_.push_back(ft);
  const LinkInertial& in = link.inertial;
  if (!(in.present && in.mass_kg > 0.0)) {
    build = Status::kUnsupportedModel;  // nothing to split
    return false;
  }
  Piece near_piece, far_piece;
  const Vector3 com = in.origin.translation();
  const Matrix3 inertia = in.origin.linear() * in.inertia * in.origin.linear().transpose();
  if (!split_box(in.mass_kg, com, inertia, plane.p, plane.n, Vector3::Zero(), near_piece,
                 far_piece)) {
    build = Status::kUnsupportedModel;
    return false;
  }
  mass[body].add(near_piece.m, near_piece.com, near_piece.inertia);
  mass[body].add(far_piece.m, far_piece.com, far_piece.inertia);
  far_mass[plane.far_part].add(far_piece.m, far_piece.com, far_piece.inertia);
  return true;
}

// Depth first from `link` (on `body`, placed at `in_ref` in its reference frame). `part`: the
// sensor whose far side the link is on (-1: none).
void PhysicsWorld::RobotBuilder::process(int link, int body, const Isometry3& in_ref, int part) {
  if (build != Status::kOk) return;
  w.links_[link].body = body;
  w.links_[link].ft_part = part;
  link_in_ref[link] = in_ref;
  const RobotLink& L = robot.links[link];
  // An FT sensor on this link?
  int ft_joint = -1;
  for (std::size_t j = 0; j < robot.joints.size(); ++j)
    if (robot.joints[j].parent_link == link && robot.joints[j].type == RobotJointType::kFixed &&
        is_ft(robot.links[robot.joints[j].child_link].name)) {
      if (ft_joint >= 0) {
        build = Status::kUnsupportedModel;  // two sensors on one link
        return;
      }
      ft_joint = static_cast<int>(j);
    }
  SensorPlane plane;
  if (ft_joint >= 0) {
    if (!add_ft_sensor(L, body, in_ref, part, ft_joint, plane)) return;
  } else {
    add_inertial(mass[body], in_ref, L.inertial);
    if (part >= 0) add_inertial(far_mass[part], in_ref, L.inertial);
  }
  const int far_part = plane.far_part;
  // Which side of the sensor plane an item at `x` (reference frame) is on.
  const double origin_side = plane.n.dot(Vector3::Zero() - plane.p);
  auto side = [&](const Vector3& x) {
    if (far_part < 0) return part;
    const double sx = plane.n.dot(x - plane.p);
    return (sx * origin_side > 0.0 || (sx == 0.0 && origin_side == 0.0)) ? -1 : far_part;
  };
  for (const CollisionBox& b : L.collision_boxes) {
    const Isometry3 t = in_ref * b.origin;
    geoms.push_back({body, side(t.translation()), t, b.size_m});
  }
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const RobotJoint& uj = robot.joints[j];
    if (uj.parent_link != link) continue;
    const int child = uj.child_link;
    const Isometry3 t = in_ref * uj.origin;
    const int child_part = static_cast<int>(j) == ft_joint ? far_part : side(t.translation());
    if (uj.type == RobotJointType::kFixed) {
      process(child, body, t, child_part);
      continue;
    }
    if (uj.type != RobotJointType::kRevolute && uj.type != RobotJointType::kContinuous) {
      build = Status::kUnsupportedModel;
      return;
    }
    JointInfo& ji = w.joints_[joint_slot[j]];
    ji.name = uj.name;
    ji.parent_body = body;
    ji.parent_ft_part = child_part;
    ji.in_parent_ref = t;
    ji.axis = uj.axis;
    ji.limited = uj.type == RobotJointType::kRevolute && uj.has_limit && uj.lower < uj.upper;
    ji.lower = uj.lower;
    ji.upper = uj.upper;
    ji.effort = uj.effort * config.servo.effort_scale;
    ji.velocity_limit = uj.velocity;
    const int nb = new_body(body);
    ji.child_body = nb;
    w.bodies_[nb].parent_joint = joint_slot[j];
    process(child, nb, Isometry3::Identity(), -1);
  }
}

// FT order = configured order (renumber the parts).
Status PhysicsWorld::RobotBuilder::order_ft_sensors() {
  if (w.fts_.size() != config.ft_sensor_frames.size()) return Status::kBadConfig;
  std::vector<FtInfo> ordered;
  std::vector<MassAccum> ordered_mass;
  std::vector<int> renumber(w.fts_.size(), -1);
  for (const std::string& name : config.ft_sensor_frames) {
    const int i = w.ft_index(name.c_str());
    if (i < 0 || renumber[i] >= 0) return Status::kBadConfig;
    renumber[i] = static_cast<int>(ordered.size());
    ordered.push_back(w.fts_[i]);
    ordered_mass.push_back(far_mass[i]);
  }
  w.fts_ = ordered;
  far_mass = ordered_mass;
  for (LinkInfo& l : w.links_)
    if (l.ft_part >= 0) l.ft_part = renumber[l.ft_part];
  for (JointInfo& j : w.joints_)
    if (j.parent_ft_part >= 0) j.parent_ft_part = renumber[j.parent_ft_part];
  for (GeomSpec& g : geoms)
    if (g.ft_part >= 0) g.ft_part = renumber[g.ft_part];
  return Status::kOk;
}

// Mass properties (every body needs a positive mass for ODE), the links in their bodies, the
// parts beyond the sensors, then the IMU and sole frames.
Status PhysicsWorld::RobotBuilder::mass_properties() {
  for (std::size_t b = 0; b < w.bodies_.size(); ++b) {
    if (!(mass[b].m > 0.0)) return Status::kUnsupportedModel;
    w.bodies_[b].mass = mass[b].m;
    w.bodies_[b].com_in_ref = mass[b].com();
    w.robot_mass_ += mass[b].m;
  }
  const int n_links = static_cast<int>(w.links_.size());
  for (int l = 0; l < n_links; ++l) {
    const int b = w.links_[l].body;
    w.links_[l].in_body = Eigen::Translation3d(-w.bodies_[b].com_in_ref) * link_in_ref[l];
  }
  for (std::size_t i = 0; i < w.fts_.size(); ++i) {
    FtInfo& ft = w.fts_[i];
    ft.far_mass = far_mass[i].m;
    ft.far_com_in_body = far_mass[i].com() - w.bodies_[ft.body].com_in_ref;
    ft.far_inertia = far_mass[i].inertia_com();
    // Beyond the sensor: the far part and every body hanging from it (fingers).
    ft.child_mass = ft.far_mass;
    for (std::size_t b = 0; b < w.bodies_.size(); ++b) {
      for (int j = w.bodies_[b].parent_joint; j >= 0;
           j = w.bodies_[w.joints_[j].parent_body].parent_joint) {
        if (w.joints_[j].parent_ft_part == static_cast<int>(i)) {
          ft.child_mass += w.bodies_[b].mass;
          break;
        }
      }
    }
  }
  w.imu_frame_ = w.frame_index(config.imu_frame.c_str());
  if (!config.imu_frame.empty() && w.imu_frame_ < 0) return Status::kBadConfig;
  for (const std::string& s : config.sole_frames) {
    const int f = w.frame_index(s.c_str());
    if (f < 0) return Status::kBadConfig;
    w.sole_frames_.push_back(f);
  }
  return Status::kOk;
}

// ODE bodies at the zero posture (base at the origin), then the joints (their zero angle is the
// posture at creation).
Status PhysicsWorld::RobotBuilder::create_ode_bodies_and_joints() {
  dWorldID world = static_cast<dWorldID>(w.world_);
  for (std::size_t b = 0; b < w.bodies_.size(); ++b) {
    dBodyID body = dBodyCreate(world);
    w.bodies_[b].ode_body = body;
    const Matrix3 I = mass[b].inertia_com();
    dMass m;
    dMassSetParameters(&m, mass[b].m, 0.0, 0.0, 0.0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2),
                       I(1, 2));
    if (dMassCheck(&m) == 0) return Status::kUnsupportedModel;
    dBodySetMass(body, &m);
  }
  std::array<double, kMaxJoints> zero{};
  w.place_bodies(Isometry3::Identity(), std::span<const double>(zero.data(), w.joints_.size()));
  w.ode_->joint_feedback.assign(w.joints_.size(), dJointFeedback{});
  for (std::size_t j = 0; j < w.joints_.size(); ++j) {
    JointInfo& ji = w.joints_[j];
    dJointID h = dJointCreateHinge(world, nullptr);
    ji.ode_joint = h;
    // body1 = child: ODE's hinge angle is body1 relative to body2, the URDF sign.
    dJointAttach(h, B(w.bodies_[ji.child_body].ode_body), B(w.bodies_[ji.parent_body].ode_body));
    const Isometry3 t = w.body_ref_pose(ji.parent_body) * ji.in_parent_ref;
    const Vector3 a = t.translation(), ax = t.linear() * ji.axis;
    dJointSetHingeAnchor(h, a.x(), a.y(), a.z());
    dJointSetHingeAxis(h, ax.x(), ax.y(), ax.z());
    // No ODE stops: at a stop ODE applies the motor's full FMax explicitly, which kicks a
    // light link commanded to its limit (e.g. a thumb at 0). The servo target is clamped to
    // the URDF range instead (compute_servo_targets).
    dJointSetHingeParam(h, dParamFMax, std::max(0.0, ji.effort));
    dJointSetHingeParam(h, dParamVel, 0.0);
    dJointSetFeedback(h, &w.ode_->joint_feedback[j]);
    w.ode_->motor_cfm[j] = dJointGetHingeParam(h, dParamCFM);
  }
  return Status::kOk;
}

void PhysicsWorld::RobotBuilder::create_geoms() {
  for (const GeomSpec& g : geoms) {
    dGeomID geom = dCreateBox(nullptr, g.size.x(), g.size.y(), g.size.z());
    set_tag(geom, kTagRobot);
    dGeomSetBody(geom, B(w.bodies_[g.body].ode_body));
    w.robot_geom_ft_part_.push_back(g.ft_part);
    const Isometry3 in_body = Eigen::Translation3d(-w.bodies_[g.body].com_in_ref) * g.in_ref;
    dGeomSetOffsetPosition(geom, in_body.translation().x(), in_body.translation().y(),
                           in_body.translation().z());
    dMatrix3 r;
    from_mat(in_body.linear(), r);
    dGeomSetOffsetRotation(geom, r);
    w.robot_geoms_.push_back(geom);
  }
}

Status PhysicsWorld::build_robot() {
  RobotBuilder rb{*this, config_, config_.robot, {}, {}, {}, {}, {}, {}, Status::kOk};
  int root = -1;
  if (const Status s = rb.read_tree(root); s != Status::kOk) return s;
  const int root_body = rb.new_body(-1);
  rb.process(root, root_body, Isometry3::Identity(), -1);
  if (rb.build != Status::kOk) return rb.build;
  if (const Status s = rb.order_ft_sensors(); s != Status::kOk) return s;
  if (const Status s = rb.mass_properties(); s != Status::kOk) return s;
  if (const Status s = rb.create_ode_bodies_and_joints(); s != Status::kOk) return s;
  rb.create_geoms();
  return Status::kOk;
}

// The ODE world, its stepping arena and the contact model (before any body).
Status PhysicsWorld::create_world() {
  const SceneConfig& config = config_;
  const double dt = config.time_step_s;
  if (!(dt > 0.0) || !(config.contact.stiffness_N_per_m > 0.0) ||
      !(config.contact.damping_N_s_per_m >= 0.0) || !(config.servo.gain_per_s >= 0.0) ||
      config.servo.gain_per_s * dt >= 2.0 || !(config.box.mass_kg > 0.0) ||
      config.box.size_m.minCoeff() <= 0.0 || config.sensors.ft_average_substeps < 1 ||
      config.sensors.ft_average_substeps > kMaxFtAverageSubsteps)
    return Status::kBadConfig;

  dWorldID world = dWorldCreate();
  world_ = world;
  dWorldSetGravity(world, 0.0, 0.0, -config.gravity_m_s2);
  dWorldSetAutoDisableFlag(world, 0);
  dWorldSetContactSurfaceLayer(world, 0.0);
  if (config.quick_step_iterations < 1) return Status::kBadConfig;
  dWorldSetQuickStepNumIterations(world, config.quick_step_iterations);
  ode_->predict = config.predict_servo_states && !config.use_quick_step;
  // Reserve the stepping arena once (default policy grows it by 20 % whenever it is short).
  dWorldStepReserveInfo reserve{sizeof(dWorldStepReserveInfo), 1.5f,
                                config.step_memory_reserve_bytes};
  if (dWorldSetStepMemoryReservationPolicy(world, &reserve) == 0) return Status::kOdeUnavailable;
  contacts_ = dJointGroupCreate(0);

  const double k = config.contact.stiffness_N_per_m, c = config.contact.damping_N_s_per_m;
  soft_erp_ = dt * k / (dt * k + c);
  soft_cfm_ = 1.0 / (dt * k + c);
  return Status::kOk;
}

// The floor, the table and the box, and the fixed collision pairs (no self-collision of the
// robot).
Status PhysicsWorld::build_environment() {
  const SceneConfig& config = config_;
  dWorldID world = static_cast<dWorldID>(world_);
  floor_geom_ = dCreatePlane(nullptr, 0.0, 0.0, 1.0, 0.0);
  set_tag(G(floor_geom_), kTagFloor);
  const TableConfig& tc = config.table;
  if (tc.enabled) {
    if (!(tc.x_max > tc.x_min && tc.y_max > tc.y_min && tc.top_z > 0.0)) return Status::kBadConfig;
    table_geom_ = dCreateBox(nullptr, tc.x_max - tc.x_min, tc.y_max - tc.y_min, tc.top_z);
    dGeomSetPosition(G(table_geom_), 0.5 * (tc.x_min + tc.x_max), 0.5 * (tc.y_min + tc.y_max),
                     0.5 * tc.top_z);
    set_tag(G(table_geom_), kTagTable);
  }
  if (config.box.enabled) {
    dBodyID box = dBodyCreate(world);
    box_body_ = box;
    dMass m;
    dMassSetBoxTotal(&m, config.box.mass_kg, config.box.size_m.x(), config.box.size_m.y(),
                     config.box.size_m.z());
    dBodySetMass(box, &m);
    box_geom_ =
        dCreateBox(nullptr, config.box.size_m.x(), config.box.size_m.y(), config.box.size_m.z());
    set_tag(G(box_geom_), kTagBox);
    dGeomSetBody(G(box_geom_), box);
  }
  const ContactConfig& cc = config.contact;
  for (std::size_t gi = 0; gi < robot_geoms_.size(); ++gi) {
    void* g = robot_geoms_[gi];
    const auto part = static_cast<int8_t>(robot_geom_ft_part_[gi]);
    collision_pairs_.push_back(
        {g, floor_geom_, static_cast<uint8_t>(ContactPair::kRobotFloor), part, cc.mu_robot_floor});
    if (table_geom_ != nullptr)
      collision_pairs_.push_back({g, table_geom_, static_cast<uint8_t>(ContactPair::kRobotTable),
                                  part, cc.mu_robot_table});
    if (box_geom_ != nullptr)
      collision_pairs_.push_back(
          {g, box_geom_, static_cast<uint8_t>(ContactPair::kRobotBox), part, cc.mu_robot_box});
  }
  if (box_geom_ != nullptr) {
    if (table_geom_ != nullptr)
      collision_pairs_.push_back({box_geom_, table_geom_,
                                  static_cast<uint8_t>(ContactPair::kBoxTable), -1,
                                  cc.mu_box_table});
    collision_pairs_.push_back({box_geom_, floor_geom_,
                                static_cast<uint8_t>(ContactPair::kBoxFloor), -1, cc.mu_box_floor});
  }
  return Status::kOk;
}

// All the allocations ODE makes lazily: the contact joint arena, the per-thread collision data
// and the stepping arena. reset() overwrites the state.
Status PhysicsWorld::warm_up() {
  dWorldID world = static_cast<dWorldID>(world_);
  {
    dContact dummy{};
    for (int i = 0; i < kMaxContacts; ++i)
      dJointCreateContact(world, static_cast<dJointGroupID>(contacts_), &dummy);
    dJointGroupEmpty(static_cast<dJointGroupID>(contacts_));
  }
  status_ = Status::kOk;
  std::array<double, kMaxJoints> zero{};
  if (const Status s = reset(std::span<const double>(zero.data(), joints_.size()));
      s != Status::kOk)
    return s;
  if (const Status s = step(1); s != Status::kOk) return s;
  status_ = Status::kNotReady;  // the user's reset() starts the run
  return Status::kOk;
}

Status PhysicsWorld::create(const SceneConfig& config) {
  destroy();
  config_ = config;
  if (!ode_ready()) return Status::kOdeUnavailable;
  if (const Status s = create_world(); s != Status::kOk) return s;
  if (!config.robot.empty()) {
    if (const Status s = build_robot(); s != Status::kOk) return s;
  }
  if (const Status s = build_environment(); s != Status::kOk) return s;
  return warm_up();
}

}  // namespace sim
