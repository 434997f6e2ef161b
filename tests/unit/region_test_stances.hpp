#pragma once
// Random humanoid stances for the balance-region tests (test-only), with fixed seeds
// (std::mt19937): flat feet, non-coplanar feet (one foot raised and tilted up to 20 deg), a hand
// on a table (0.7 m high, normal +z), a hand on a wall (normal horizontal), and random
// multi-contact sets of 2 to 32 points. Friction 0.3..1.0, fmin 0 or small, fmax absent or
// 200..1000 N, mass 20..80 kg, 1 to 8 CoM accelerations (vertices of a box of +-0.2..0.5 m/s^2
// around 0, or random), CoM bounds the default box [-1,1]x[-1,1]x[0,2].
//
// Also: describe() (a full, copy-pasteable text of a problem for failure messages), the
// deterministic 17-point stance of the paper's experiments, and region helpers that need no
// oracle (support over vertices, structural checks of a Region).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "balance/balance_region.hpp"
#include "balance/problem.hpp"
#include "balance/region.hpp"

namespace balance {
// Readable statuses in GoogleTest messages (found by argument-dependent lookup).
inline void PrintTo(RegionStatus s, std::ostream* os) { *os << to_string(s); }
}  // namespace balance

namespace balance::test {

inline double uniform(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  return d(rng);
}
inline int uniform_int(std::mt19937& rng, int lo, int hi) {  // inclusive
  std::uniform_int_distribution<int> d(lo, hi);
  return d(rng);
}
inline bool coin(std::mt19937& rng, double p_true) { return uniform(rng, 0.0, 1.0) < p_true; }

inline Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Eigen::Vector3d v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-3) return v.normalized();
  }
}

inline constexpr RegionMethod kMethods[3] = {RegionMethod::kStaticPolygon, RegionMethod::kExact,
                                             RegionMethod::kProjection};

inline bool usable(RegionStatus s) {
  return s == RegionStatus::kOk || s == RegionStatus::kIterationLimit;
}

// Random unit directions (in the x-y plane for the static polygon).
inline std::vector<Eigen::Vector3d> directions(unsigned seed, int count, bool planar) {
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < count; ++k) {
    if (planar) {
      const double th = uniform(rng, 0.0, 2.0 * std::numbers::pi);
      out.emplace_back(std::cos(th), std::sin(th), 0.0);
    } else {
      out.push_back(random_unit(rng));
    }
  }
  return out;
}

// Parameters shared by the points of one contact surface.
struct SurfaceParams {
  double friction = 0.7;
  double fmin_N = 0.0;
  double fmax_N = kInfinity;
};

inline SurfaceParams random_surface_params(std::mt19937& rng) {
  SurfaceParams s;
  s.friction = uniform(rng, 0.3, 1.0);
  s.fmin_N = coin(rng, 0.5) ? 0.0 : uniform(rng, 0.0, 5.0);
  s.fmax_N = coin(rng, 0.4) ? kInfinity : uniform(rng, 200.0, 1000.0);
  return s;
}

// Appends `count` (1..8) points of a rectangle of half sizes (hx, hy) in its local frame
// (x along R e_x, y along R e_y, normal R e_z), centred at `center`: the 4 corners first, then
// the 4 edge midpoints. The tangent is default_tangent(normal).
inline void add_rectangle(BalanceProblem& p, const Eigen::Vector3d& center,
                          const Eigen::Matrix3d& R, double hx, double hy, int count,
                          const SurfaceParams& s) {
  const double local[8][2] = {{hx, hy},  {-hx, hy},  {-hx, -hy}, {hx, -hy},
                              {0.0, hy}, {-hx, 0.0}, {0.0, -hy}, {hx, 0.0}};
  for (int k = 0; k < count && k < 8; ++k) {
    ContactPoint c;
    const Eigen::Vector3d pos = center + R * Eigen::Vector3d(local[k][0], local[k][1], 0.0);
    if (!make_contact(pos, R.col(2), s.friction, s.fmin_N, s.fmax_N, &c)) continue;
    if (!p.contacts.push_back(c)) return;
  }
}

inline Eigen::Matrix3d random_tilt(std::mt19937& rng, double max_angle_rad) {
  const double phi = uniform(rng, 0.0, 2.0 * std::numbers::pi);
  const Eigen::Vector3d axis(std::cos(phi), std::sin(phi), 0.0);
  return Eigen::AngleAxisd(uniform(rng, -max_angle_rad, max_angle_rad), axis).toRotationMatrix();
}

// Accelerations: 1..8 vertices of a box of half sizes 0.2..0.5 m/s^2 around 0, or random
// points in [-0.5, 0.5]^3.
inline void random_accelerations(std::mt19937& rng, BalanceProblem& p, int count) {
  p.com_accelerations_mps2.clear();
  if (count == 1 && coin(rng, 0.3)) {
    (void)p.com_accelerations_mps2.push_back(Eigen::Vector3d::Zero());
    return;
  }
  if (coin(rng, 0.6)) {
    const Eigen::Vector3d h(uniform(rng, 0.2, 0.5), uniform(rng, 0.2, 0.5), uniform(rng, 0.2, 0.5));
    int order[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    std::shuffle(order, order + 8, rng);
    for (int k = 0; k < count && k < 8; ++k) {
      const int v = order[k];
      (void)p.com_accelerations_mps2.push_back(Eigen::Vector3d(
          (v & 1) ? h.x() : -h.x(), (v & 2) ? h.y() : -h.y(), (v & 4) ? h.z() : -h.z()));
    }
  } else {
    for (int k = 0; k < count && k < 8; ++k)
      (void)p.com_accelerations_mps2.push_back(Eigen::Vector3d(
          uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5)));
  }
}

inline void default_com_box(BalanceProblem& p) {
  set_com_box(p, Eigen::Vector3d(-1.0, -1.0, 0.0), Eigen::Vector3d(1.0, 1.0, 2.0));
}

inline void random_mass_and_accelerations(std::mt19937& rng, BalanceProblem& p) {
  p.mass_kg = uniform(rng, 20.0, 80.0);
  random_accelerations(rng, p, uniform_int(rng, 1, 8));
  default_com_box(p);
}

enum class StanceKind { kFlatFeet, kNonCoplanarFeet, kHandOnTable, kHandOnWall, kMultiContact };

inline const char* to_string(StanceKind kind) {
  switch (kind) {
    case StanceKind::kFlatFeet:
      return "flat-feet";
    case StanceKind::kNonCoplanarFeet:
      return "non-coplanar-feet";
    case StanceKind::kHandOnTable:
      return "hand-on-table";
    case StanceKind::kHandOnWall:
      return "hand-on-wall";
    case StanceKind::kMultiContact:
      return "multi-contact";
  }
  return "?";
}

// Foot: 0.22 m (x) by 0.13 m (y) rectangle.
inline constexpr double kFootHalfLength = 0.11;
inline constexpr double kFootHalfWidth = 0.065;
inline constexpr double kFootY = 0.1;

inline void add_flat_feet(std::mt19937& rng, BalanceProblem& p, int left_points, int right_points) {
  const double dx = uniform(rng, -0.1, 0.1);
  const SurfaceParams s = random_surface_params(rng);
  add_rectangle(p, Eigen::Vector3d(dx, kFootY, 0.0), Eigen::Matrix3d::Identity(), kFootHalfLength,
                kFootHalfWidth, left_points, s);
  add_rectangle(p, Eigen::Vector3d(-dx, -kFootY, 0.0), Eigen::Matrix3d::Identity(), kFootHalfLength,
                kFootHalfWidth, right_points, s);
}

// Left foot flat, right foot raised by 0..0.3 m, moved by up to 0.2 m and tilted up to 20 deg.
inline void add_non_coplanar_feet(std::mt19937& rng, BalanceProblem& p, int left_points,
                                  int right_points) {
  const SurfaceParams s = random_surface_params(rng);
  add_rectangle(p, Eigen::Vector3d(0.0, kFootY, 0.0), Eigen::Matrix3d::Identity(), kFootHalfLength,
                kFootHalfWidth, left_points, s);
  const Eigen::Vector3d c(uniform(rng, -0.2, 0.2), -kFootY - uniform(rng, 0.0, 0.1),
                          uniform(rng, 0.0, 0.3));
  const Eigen::Matrix3d R =
      random_tilt(rng, 20.0 * std::numbers::pi / 180.0) *
      Eigen::AngleAxisd(uniform(rng, -0.3, 0.3), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  add_rectangle(p, c, R, kFootHalfLength, kFootHalfWidth, right_points, random_surface_params(rng));
}

// Hand on a table top 0.7 m high, normal +z, a square of 8 cm.
inline void add_hand_on_table(std::mt19937& rng, BalanceProblem& p, int points) {
  const Eigen::Vector3d c(uniform(rng, 0.3, 0.55),
                          (coin(rng, 0.5) ? 1.0 : -1.0) * uniform(rng, 0.1, 0.4), 0.7);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(uniform(rng, -0.5, 0.5), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  add_rectangle(p, c, R, 0.04, 0.04, points, random_surface_params(rng));
}

// Hand on a wall: the wall is in front (x = 0.45..0.6, normal -x) or on a side
// (y = +-0.45..0.6, normal -+y), hand 1.0..1.4 m high, a square of 8 cm.
inline void add_hand_on_wall(std::mt19937& rng, BalanceProblem& p, int points) {
  const int side = uniform_int(rng, 0, 2);  // 0: front, 1: left, 2: right
  const double dist = uniform(rng, 0.45, 0.6), h = uniform(rng, 1.0, 1.4);
  Eigen::Vector3d n, c;
  const double along = uniform(rng, -0.3, 0.3);
  if (side == 0) {
    n = -Eigen::Vector3d::UnitX();
    c = Eigen::Vector3d(dist, along, h);
  } else {
    const double sy = side == 1 ? 1.0 : -1.0;
    n = Eigen::Vector3d(0.0, -sy, 0.0);
    c = Eigen::Vector3d(along, sy * dist, h);
  }
  // Local frame: z = n, x = a horizontal direction in the wall, y = z x x (vertical).
  Eigen::Matrix3d R;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(n).normalized();
  R.col(0) = x;
  R.col(1) = n.cross(x);
  R.col(2) = n;
  add_rectangle(p, c, R, 0.04, 0.04, points, random_surface_params(rng));
}

inline int random_friction_sides(std::mt19937& rng) {
  const int sides[] = {4, 6, 8, 8, 8, 12, 16};
  return sides[uniform_int(rng, 0, 6)];
}

// One stance of the given kind. kMultiContact draws 2..32 points over 1..4 surfaces (feet,
// table, wall; up to 8 points each).
inline BalanceProblem make_stance(std::mt19937& rng, StanceKind kind) {
  BalanceProblem p;
  p.friction_sides = random_friction_sides(rng);
  switch (kind) {
    case StanceKind::kFlatFeet:
      add_flat_feet(rng, p, 4, 4);
      break;
    case StanceKind::kNonCoplanarFeet:
      add_non_coplanar_feet(rng, p, 4, 4);
      break;
    case StanceKind::kHandOnTable:
      add_flat_feet(rng, p, 4, 4);
      add_hand_on_table(rng, p, uniform_int(rng, 1, 4));
      break;
    case StanceKind::kHandOnWall:
      if (coin(rng, 0.5))
        add_flat_feet(rng, p, 4, 4);
      else
        add_non_coplanar_feet(rng, p, 4, 4);
      add_hand_on_wall(rng, p, uniform_int(rng, 1, 4));
      break;
    case StanceKind::kMultiContact: {
      const int n = uniform_int(rng, 2, 32);
      const int min_surfaces = std::max(1, (n + 7) / 8);
      const int surfaces = uniform_int(rng, min_surfaces, std::min(4, n));
      int count[4] = {1, 1, 1, 1};
      for (int k = surfaces; k < 4; ++k) count[k] = 0;
      for (int left = n - surfaces; left > 0;) {
        const int k = uniform_int(rng, 0, surfaces - 1);
        if (count[k] < 8) {
          ++count[k];
          --left;
        }
      }
      if (count[1] > 0 && coin(rng, 0.35)) {
        add_non_coplanar_feet(rng, p, count[0], count[1]);
      } else if (count[1] > 0) {
        add_flat_feet(rng, p, count[0], count[1]);
      } else {
        add_rectangle(p, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), kFootHalfLength,
                      kFootHalfWidth, count[0], random_surface_params(rng));
      }
      // A third and fourth surface: table or wall at random.
      for (int k = 2; k < 4; ++k) {
        if (count[k] == 0) continue;
        if (coin(rng, 0.5))
          add_hand_on_table(rng, p, count[k]);
        else
          add_hand_on_wall(rng, p, count[k]);
      }
      break;
    }
  }
  random_mass_and_accelerations(rng, p);
  return p;
}

inline StanceKind kind_of_index(int i) { return static_cast<StanceKind>(i % 5); }

// The paper's configuration (4 surfaces, 17 points): two flat feet, a hand on a table (4
// points), a hand on a wall (a pentagon, 5 points); the acceleration set of its figure:
// +-0.4 x, +-0.3 y, +-0.3 z m/s^2 (8 vertices); mass 39 kg (HRP-4).
inline BalanceProblem seventeen_point_stance() {
  BalanceProblem p;
  p.mass_kg = 39.0;
  SurfaceParams feet{0.7, 0.0, kInfinity};
  add_rectangle(p, Eigen::Vector3d(0.0, kFootY, 0.0), Eigen::Matrix3d::Identity(), kFootHalfLength,
                kFootHalfWidth, 4, feet);
  add_rectangle(p, Eigen::Vector3d(0.05, -kFootY, 0.0), Eigen::Matrix3d::Identity(),
                kFootHalfLength, kFootHalfWidth, 4, feet);
  add_rectangle(p, Eigen::Vector3d(0.45, 0.3, 0.7), Eigen::Matrix3d::Identity(), 0.04, 0.04, 4,
                SurfaceParams{0.6, 0.0, 300.0});
  Eigen::Vector3d pentagon[5];
  for (int k = 0; k < 5; ++k) {
    const double th = 2.0 * std::numbers::pi * k / 5.0;
    pentagon[k] = Eigen::Vector3d(0.5, -0.3 + 0.05 * std::cos(th), 1.2 + 0.05 * std::sin(th));
  }
  if (!add_surface_contact(p, pentagon, 5, -Eigen::Vector3d::UnitX(), 0.8, 0.0, 200.0))
    p.contacts.clear();
  for (int v = 0; v < 8; ++v)
    (void)p.com_accelerations_mps2.push_back(
        Eigen::Vector3d((v & 1) ? 0.4 : -0.4, (v & 2) ? 0.3 : -0.3, (v & 4) ? 0.3 : -0.3));
  default_com_box(p);
  return p;
}

// Full text of a problem (17 significant digits): enough to rebuild it in a reproducer.
inline std::string describe(const BalanceProblem& p) {
  std::ostringstream s;
  s.precision(17);
  s << "mass " << p.mass_kg << " gravity (" << p.gravity_mps2.transpose() << ") sides "
    << p.friction_sides << "\n";
  for (int i = 0; i < p.contacts.size(); ++i) {
    const ContactPoint& c = p.contacts[i];
    s << "  contact " << i << ": r (" << c.position_m.transpose() << ") u (" << c.normal.transpose()
      << ") t1 (" << c.tangent1.transpose() << ") mu " << c.friction << " fmin " << c.fmin_N
      << " fmax " << c.fmax_N << "\n";
  }
  for (int j = 0; j < p.com_accelerations_mps2.size(); ++j)
    s << "  acceleration " << j << ": (" << p.com_accelerations_mps2[j].transpose() << ")\n";
  for (int k = 0; k < p.com_bounds.size(); ++k)
    s << "  bound " << k << ": (" << p.com_bounds[k].normal.transpose()
      << ") . c <= " << p.com_bounds[k].offset << "\n";
  return s.str();
}

// ---- Region helpers (no oracle) -------------------------------------------------------------

// max_v d . v over the region's vertices (-inf if none).
inline double vertex_support(const Region& r, const Eigen::Vector3d& d) {
  double h = -kInfinity;
  for (const Eigen::Vector3d& v : r.vertices) h = std::max(h, d.dot(v));
  return h;
}

// max over halfspaces of (a . x - b): > 0 outside.
inline double halfspace_violation(const Region& r, const Eigen::Vector3d& x) {
  double worst = -kInfinity;
  for (const Halfspace3& h : r.halfspaces) worst = std::max(worst, h.normal.dot(x) - h.offset);
  return worst;
}

inline bool all_finite(const Region& r) {
  for (const Eigen::Vector3d& v : r.vertices)
    if (!v.allFinite()) return false;
  for (const Halfspace3& h : r.halfspaces)
    if (!h.normal.allFinite() || !std::isfinite(h.offset)) return false;
  return std::isfinite(r.stats.measure) && std::isfinite(r.stats.max_support_gap_m);
}

// Structural checks of a kOk / kIterationLimit region (test 2). Returns "" when all hold,
// else a description of the first failures. eps: slack on vertex-in-halfspace and planarity.
// dent_eps: how far a face-loop vertex may be inside the chord of its neighbours (a face made of
// nearly coplanar hull triangles next to a sliver facet that was not merged into it can be
// slightly non-convex although the polytope is convex); max_dent receives the largest seen.
inline std::string check_region_structure(const Region& r, double eps = 1e-7,
                                          double dent_eps = 1e-4, double* max_dent = nullptr) {
  std::ostringstream err;
  err.precision(17);
  int errors = 0;
  auto fail = [&](const std::string& what) {
    if (errors++ < 8) err << what << "\n";
  };
  if (!all_finite(r)) fail("non-finite value in the region");
  const int nv = r.vertices.size(), nh = r.halfspaces.size();
  for (int k = 0; k < nh; ++k) {
    const double n = r.halfspaces[k].normal.norm();
    if (std::abs(n - 1.0) > 1e-12) {
      std::ostringstream s;
      s << "halfspace " << k << " normal not unit: |a| = " << n;
      fail(s.str());
    }
  }
  for (int k = 0; k < nh; ++k)
    for (int v = 0; v < nv; ++v) {
      const Halfspace3& h = r.halfspaces[k];
      const double slack = h.offset - h.normal.dot(r.vertices[v]);
      if (slack < -eps) {
        std::ostringstream s;
        s << "vertex " << v << " (" << r.vertices[v].transpose() << ") violates halfspace " << k
          << " (" << h.normal.transpose() << ") <= " << h.offset << " by " << -slack;
        fail(s.str());
      }
    }
  if (r.dimension == 2) {
    if (nv < 3) fail("2D region with fewer than 3 vertices");
    if (nh != nv) fail("2D region: halfspace count != vertex count");
    double area2 = 0.0;
    for (int k = 0; k < nv; ++k) {
      const Eigen::Vector3d& a = r.vertices[k];
      const Eigen::Vector3d& b = r.vertices[(k + 1) % nv];
      const Eigen::Vector3d& c = r.vertices[(k + 2) % nv];
      area2 += a.x() * b.y() - b.x() * a.y();
      if (a.z() != 0.0) fail("2D vertex with z != 0");
      const double turn = (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
      if (turn <= 0.0) {
        std::ostringstream s;
        s << "2D polygon not strictly convex CCW at vertex " << (k + 1) % nv << ": turn " << turn;
        fail(s.str());
      }
    }
    if (!(area2 > 0.0)) fail("2D polygon area not positive (not CCW)");
    for (int k = 0; k < nh && k < nv; ++k) {
      const Halfspace3& h = r.halfspaces[k];
      if (h.normal.z() != 0.0) fail("2D halfspace with a z component");
      const double e0 = std::abs(h.normal.dot(r.vertices[k]) - h.offset);
      const double e1 = std::abs(h.normal.dot(r.vertices[(k + 1) % nv]) - h.offset);
      if (e0 > eps || e1 > eps) {
        std::ostringstream s;
        s << "2D halfspace " << k << " not through vertices k, k+1: " << e0 << " " << e1;
        fail(s.str());
      }
    }
    return err.str();
  }
  // 3D: faces.
  if (r.dimension != 3) fail("dimension not 2 or 3");
  if (r.face_start.size() != nh + 1) {
    fail("face_start size != halfspaces + 1");
    return err.str();
  }
  if (r.face_start[0] != 0 || r.face_start[nh] != r.face_indices.size()) {
    fail("face_start does not cover face_indices");
    return err.str();
  }
  std::set<std::pair<int, int>> edges;
  int half_edges = 0;
  std::vector<int> used(static_cast<std::size_t>(nv), 0);
  for (int f = 0; f < nh; ++f) {
    const int a = r.face_start[f], b = r.face_start[f + 1];
    if (b - a < 3) {
      fail("face " + std::to_string(f) + " has fewer than 3 vertices");
      continue;
    }
    bool bad_index = false;
    for (int k = a; k < b; ++k)
      if (r.face_indices[k] < 0 || r.face_indices[k] >= nv) bad_index = true;
    if (bad_index) {
      fail("face " + std::to_string(f) + " has a vertex index out of range");
      continue;
    }
    const Halfspace3& h = r.halfspaces[f];
    Eigen::Vector3d newell = Eigen::Vector3d::Zero();
    for (int k = a; k < b; ++k) {
      const int i0 = r.face_indices[k], i1 = r.face_indices[k + 1 < b ? k + 1 : a];
      const int i2 = r.face_indices[k + 2 < b ? k + 2 : a + (k + 2 - b)];
      used[static_cast<std::size_t>(i0)] = 1;
      const Eigen::Vector3d& p0 = r.vertices[i0];
      const Eigen::Vector3d& p1 = r.vertices[i1];
      const Eigen::Vector3d& p2 = r.vertices[i2];
      newell += p0.cross(p1);
      const double plane = std::abs(h.normal.dot(p0) - h.offset);
      if (plane > eps) {
        std::ostringstream s;
        s << "face " << f << " not planar: vertex " << i0 << " is " << plane << " off its plane";
        fail(s.str());
      }
      // Convex, CCW from outside: every turn is to the left around the outward normal, up to
      // eps: a reflex vertex may be at most eps from the chord of its neighbours.
      const double turn = h.normal.dot((p1 - p0).cross(p2 - p1));
      const double chord = (p2 - p0).norm();
      const double dent = chord > 0.0 ? -turn / chord : (turn < 0.0 ? kInfinity : 0.0);
      if (max_dent) *max_dent = std::max(*max_dent, dent);
      if (dent > dent_eps) {
        std::ostringstream s;
        s << "face " << f << " loop not convex CCW at vertex " << i1 << ": the vertex is " << dent
          << " m inside the chord of its neighbours " << i0 << ", " << i2 << " (edges "
          << (p1 - p0).norm() << ", " << (p2 - p1).norm() << " m, face has " << b - a
          << " vertices)";
        fail(s.str());
      }
      if (!edges.insert({i0, i1}).second) {
        std::ostringstream s;
        s << "directed edge " << i0 << "->" << i1 << " used twice";
        fail(s.str());
      }
      ++half_edges;
    }
    if (!(newell.dot(h.normal) > 0.0)) {
      std::ostringstream s;
      s << "face " << f
        << " loop is clockwise seen from outside (Newell . a = " << newell.dot(h.normal) << ")";
      fail(s.str());
    }
  }
  for (const auto& e : edges)
    if (!edges.count({e.second, e.first})) {
      std::ostringstream s;
      s << "edge " << e.first << "->" << e.second << " has no twin: polytope not closed";
      fail(s.str());
      break;
    }
  for (int v = 0; v < nv; ++v)
    if (!used[static_cast<std::size_t>(v)]) fail("vertex " + std::to_string(v) + " in no face");
  const int euler = nv - half_edges / 2 + nh;
  if (euler != 2) fail("Euler characteristic V - E + F = " + std::to_string(euler) + " != 2");
  return err.str();
}

}  // namespace balance::test
