// The projection method's volume measure (balance/src/projection_volume_measure.cpp) on outer
// polytopes held as dual hulls, as projection_region.cpp holds them: against analytic volumes
// (cube, its corner) and, on random polytopes (fixed seeds), against Monte Carlo estimates.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <random>
#include <vector>

#include "balance/convex_hull3.hpp"
#include "projection_volume_measure.hpp"

namespace {

using balance::ConvexHull3;
using balance::HullStatus;
using balance::detail::VolumeMeasureScratch;
using Eigen::Vector3d;

struct Outer {
  std::vector<std::byte> memory;
  ConvexHull3 hull;
  VolumeMeasureScratch scratch;
  // The scratch arrays (in the library they are carved from the BalanceData block).
  std::vector<double> cut_volume;
  std::vector<std::uint32_t> cut_inner_gen, face_mark, point_mark;
  std::vector<int> queue;
  std::vector<Vector3d> polygon, clipped;
  Vector3d x_in = Vector3d::Zero();
  std::vector<Vector3d> normals;  // the planes n . x <= h
  std::vector<double> offsets;

  // The polytope of the planes (x_in strictly inside each).
  void build(const std::vector<Vector3d>& n, const std::vector<double>& h, Vector3d interior) {
    const balance::HullCapacity cap{512, 1024};
    memory.assign(balance::hull_memsize(cap), std::byte{0});
    ASSERT_EQ(balance::hull_create(cap, memory.data(), memory.size(), &hull), HullStatus::kOk);
    const auto faces = static_cast<std::size_t>(cap.max_faces);
    cut_volume.assign(faces, 0.0);
    cut_inner_gen.assign(faces, 0);
    face_mark.assign(faces, 0);
    point_mark.assign(static_cast<std::size_t>(cap.max_points), 0);
    queue.assign(faces, 0);
    polygon.assign(faces, Vector3d::Zero());
    clipped.assign(faces + 1, Vector3d::Zero());
    scratch = VolumeMeasureScratch{cut_volume.data(), cut_inner_gen.data(), face_mark.data(),
                                   point_mark.data(),  0,                    queue.data(),
                                   polygon.data(),     clipped.data(),       cap.max_faces,
                                   cap.max_points};
    x_in = interior;
    normals = n;
    offsets = h;
    std::vector<Vector3d> dual;
    for (std::size_t k = 0; k < n.size(); ++k) dual.push_back(n[k] / (h[k] - n[k].dot(x_in)));
    ASSERT_EQ(balance::hull_init(hull, dual.data(), static_cast<int>(dual.size()), 1e-12),
              HullStatus::kOk);
  }
  void add_plane(const Vector3d& n, double h) {
    normals.push_back(n);
    offsets.push_back(h);
    ASSERT_EQ(balance::hull_add_point(hull, n / (h - n.dot(x_in)), -1), HullStatus::kOk);
  }
  // The dual face of the outer vertex farthest along n (the support vertex).
  int support_face(const Vector3d& n) const {
    int best = -1;
    double best_v = -1e300;
    for (int f = 0; f < hull.face_slots_used; ++f) {
      if (!hull.faces[f].alive) continue;
      const double v = n.dot(x_in + hull.faces[f].normal / hull.faces[f].offset);
      if (v > best_v) {
        best_v = v;
        best = f;
      }
    }
    return best;
  }
  double cut(const Vector3d& n, double b) {
    return balance::detail::outer_cut_volume(hull, x_in, n, b, support_face(n), scratch);
  }
  double volume() { return balance::detail::outer_polytope_volume(hull, x_in, scratch); }
  bool inside(const Vector3d& p) const {
    for (std::size_t k = 0; k < normals.size(); ++k)
      if (normals[k].dot(p) > offsets[k]) return false;
    return true;
  }
};

std::vector<Vector3d> cube_normals() {
  std::vector<Vector3d> n;
  for (int a = 0; a < 3; ++a)
    for (const double s : {1.0, -1.0}) {
      Vector3d v = Vector3d::Zero();
      v[a] = s;
      n.push_back(v);
    }
  return n;
}

TEST(ProjectionVolumeMeasure, CubeAndItsCuts) {
  Outer o;
  o.build(cube_normals(), std::vector<double>(6, 1.0), Vector3d(0.1, -0.2, 0.3));
  EXPECT_NEAR(o.volume(), 8.0, 1e-12);
  EXPECT_NEAR(o.cut(Vector3d::UnitX(), 0.5), 2.0, 1e-12);     // the slab 0.5 <= x <= 1
  EXPECT_NEAR(o.cut(-Vector3d::UnitZ(), -0.25), 5.0, 1e-12);  // -z >= -0.25: z <= 0.25
  // x + y + z >= 2: the corner tetrahedron with legs 1.
  const Vector3d d = Vector3d::Ones().normalized();
  EXPECT_NEAR(o.cut(d, 2.0 / std::sqrt(3.0)), 1.0 / 6.0, 1e-12);
  EXPECT_EQ(o.cut(Vector3d::UnitY(), 1.5), 0.0);  // beyond the polytope
}

// Random polytopes circumscribing the unit sphere inside a box: whole volume and cuts against
// a Monte Carlo count (100000 points, a few standard deviations), and the invalidation rule:
// where outer_change_reaches() says a new plane does not reach a cut, its volume is unchanged.
TEST(ProjectionVolumeMeasure, RandomPolytopesAgainstMonteCarlo) {
  std::mt19937 rng(12);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(-1.0, 1.0), depth(0.3, 0.9);
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<Vector3d> n = cube_normals();
    std::vector<double> h(6, 1.3);
    for (int k = 0; k < 30; ++k) {
      n.push_back(Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized());
      h.push_back(1.0);
    }
    Outer o;
    o.build(n, h, Vector3d(0.05, 0.0, -0.05));
    const int samples = 100000;
    std::vector<Vector3d> pts(samples);
    for (Vector3d& p : pts) p = 1.3 * Vector3d(unit(rng), unit(rng), unit(rng));
    const double box = std::pow(2.6, 3);
    auto mc = [&](const Vector3d& d, double b) {
      int hits = 0;
      for (const Vector3d& p : pts) hits += o.inside(p) && d.dot(p) >= b;
      return box * hits / samples;
    };
    const double whole = mc(Vector3d::UnitX(), -1e9);
    EXPECT_NEAR(o.volume(), whole, 4.0 * box * std::sqrt(whole / box / samples)) << trial;
    std::vector<Vector3d> dirs;
    std::vector<double> offs, before;
    for (int c = 0; c < 6; ++c) {
      dirs.push_back(Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized());
      offs.push_back(depth(rng));
      const double v = o.cut(dirs[c], offs[c]), e = mc(dirs[c], offs[c]);
      EXPECT_NEAR(v, e, 4.0 * box * std::sqrt(std::fmax(e, 1e-3) / box / samples) + 1e-9)
          << trial << " cut " << c;
      before.push_back(v);
    }
    // A new support plane near one cut's direction.
    const Vector3d np = (dirs[0] + 0.3 * Vector3d(gauss(rng), gauss(rng), gauss(rng))).normalized();
    o.add_plane(np, 0.95 * (np.dot(o.x_in + o.hull.faces[o.support_face(np)].normal /
                                                o.hull.faces[o.support_face(np)].offset)));
    for (int c = 0; c < 6; ++c) {
      const double after = o.cut(dirs[c], offs[c]);
      if (!balance::detail::outer_change_reaches(o.hull, o.x_in, dirs[c], offs[c])) {
        EXPECT_NEAR(after, before[c], 1e-12) << trial << " cut " << c;
      }
      EXPECT_LE(after, before[c] + 1e-12);  // cutting the outer polytope only removes volume
    }
  }
}

}  // namespace
