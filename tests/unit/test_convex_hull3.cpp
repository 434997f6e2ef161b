// Incremental 3D convex hull: invariants after every insertion, qhull as the independent oracle
// (vertex sets and volumes), the dual use (half-space intersection vs brute force), facets.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "balance/capacity.hpp"
#include "balance/convex_hull3.hpp"

#ifdef BALANCE_HAVE_QHULL
extern "C" {
#include "libqhull_r/qhull_ra.h"
}
#endif

namespace balance {
namespace {

using Vec3 = Eigen::Vector3d;
using Points = std::vector<Vec3>;

// A hull with its own memory (tests may allocate).
struct Hull {
  explicit Hull(int max_points, int max_faces = -1) {
    const HullCapacity cap{max_points, max_faces < 0 ? 2 * max_points : max_faces};
    bytes = hull_memsize(cap);
    memory = std::make_unique<std::byte[]>(bytes);
    status = hull_create(cap, memory.get(), bytes, &h);
  }
  std::size_t bytes = 0;
  std::unique_ptr<std::byte[]> memory;
  ConvexHull3 h;
  HullStatus status = HullStatus::kInvalidInput;
};

std::set<int> hull_vertices(const ConvexHull3& h) {
  std::set<int> v;
  for (int f = 0; f < h.face_slots_used; ++f) {
    if (!h.faces[f].alive) continue;
    for (int i = 0; i < 3; ++i) v.insert(h.faces[f].v[i]);
  }
  return v;
}

double max_face_distance(const ConvexHull3& h, const Vec3& p) {
  double d = -std::numeric_limits<double>::infinity();
  for (int f = 0; f < h.face_slots_used; ++f) {
    if (h.faces[f].alive) d = std::max(d, hull_face_distance(h, f, p));
  }
  return d;
}

std::vector<int> alive_faces(const ConvexHull3& h) {
  std::vector<int> f;
  for (int i = 0; i < h.face_slots_used; ++i) {
    if (h.faces[i].alive) f.push_back(i);
  }
  return f;
}

// ----------------------------------------------------------------------------- point sets

Points uniform_cube(int n, unsigned seed, double scale = 1.0, Vec3 center = Vec3::Zero()) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Points p;
  for (int i = 0; i < n; ++i) p.push_back(center + scale * Vec3(u(rng), u(rng), u(rng)));
  return p;
}

Points on_sphere(int n, unsigned seed, double radius = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Points p;
  while (static_cast<int>(p.size()) < n) {
    const Vec3 v(g(rng), g(rng), g(rng));
    if (v.norm() > 1e-3) p.push_back(radius * v.normalized());
  }
  return p;
}

// Points on the surface of [-1, 1]^3: half on a coarse lattice (many coplanar, collinear and
// duplicate points, corners and edges included), half continuous, plus near-duplicates.
Points cube_surface(int n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> face(0, 5), lattice(0, 4), coin(0, 3);
  Points p;
  for (int i = 0; i < n; ++i) {
    const int f = face(rng);
    Vec3 v;
    const bool coarse = coin(rng) < 2;
    for (int k = 0; k < 3; ++k) v[k] = coarse ? -1.0 + 0.5 * lattice(rng) : u(rng);
    v[f / 2] = f % 2 == 0 ? -1.0 : 1.0;
    p.push_back(scale * v);
    if (coin(rng) == 0) p.push_back(scale * v);                                 // duplicate
    if (coin(rng) == 0) p.push_back(scale * (v + Vec3(1e-14, -2e-14, 1e-14)));  // near one
  }
  return p;
}

// All points of a k^3 grid with spacing `step`, shuffled (fixed seed): highly degenerate.
Points grid(int k, double step, unsigned seed) {
  Points p;
  for (int x = 0; x < k; ++x) {
    for (int y = 0; y < k; ++y) {
      for (int z = 0; z < k; ++z) p.push_back(step * Vec3(x, y, z));
    }
  }
  std::mt19937 rng(seed);
  std::shuffle(p.begin(), p.end(), rng);
  return p;
}

// Random subset of a grid (diagonal, nearly coplanar facets after rounding).
Points grid_subset(int k, double step, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> c(0, k - 1);
  Points p;
  for (int i = 0; i < n; ++i) p.push_back(step * Vec3(c(rng), c(rng), c(rng)));
  return p;
}

// ----------------------------------------------------------------------------- qhull oracle

struct Oracle {
  bool ok = false;
  std::set<int> vertices;
  double volume = 0.0;
  std::vector<std::array<double, 4>> planes;  // n.x + offset <= 0 inside
};

#ifdef BALANCE_HAVE_QHULL
Oracle run_qhull(const Points& pts) {
  Oracle o;
  std::vector<coordT> coords;
  for (const Vec3& p : pts) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  qhT qh_qh;
  qhT* qh = &qh_qh;
  FILE* devnull = std::fopen("/dev/null", "w");
  qh_zero(qh, devnull);
  char flags[] = "qhull";
  const int exitcode = qh_new_qhull(qh, 3, static_cast<int>(pts.size()), coords.data(), False,
                                    flags, nullptr, devnull);
  if (exitcode == 0) {
    o.ok = true;
    vertexT* vertex;
    FORALLvertices { o.vertices.insert(qh_pointid(qh, vertex->point)); }
    facetT* facet;
    FORALLfacets {
      o.planes.push_back({facet->normal[0], facet->normal[1], facet->normal[2], facet->offset});
    }
    qh_getarea(qh, qh->facet_list);
    o.volume = qh->totvol;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(devnull);
  return o;
}
#endif

// Our "corner" vertices: points on the loops of at least 3 facets (collinear points kept).
[[maybe_unused]] std::set<int> corner_vertices(ConvexHull3& h) {
  std::set<int> corners;
  if (hull_facets(h, 1e-6, false) != HullStatus::kOk) return corners;
  std::vector<int> count(static_cast<std::size_t>(h.point_count), 0);
  for (int k = 0; k < h.facet_count; ++k) {
    for (int i = h.facet_loop_start[k]; i < h.facet_loop_start[k + 1]; ++i) {
      count[static_cast<std::size_t>(h.facet_loop[i])]++;
    }
  }
  for (int v = 0; v < h.point_count; ++v) {
    if (count[static_cast<std::size_t>(v)] >= 3) corners.insert(v);
  }
  return corners;
}

[[maybe_unused]] double distance_to_set(const Points& pts, const std::set<int>& set, const Vec3& q) {
  double d = std::numeric_limits<double>::infinity();
  for (int i : set) d = std::min(d, (pts[static_cast<std::size_t>(i)] - q).norm());
  return d;
}

// Compares a built hull of `pts` (indices = positions in pts) with qhull.
void expect_matches_qhull(ConvexHull3& h, const Points& pts, bool exact_vertex_set) {
#ifdef BALANCE_HAVE_QHULL
  const Oracle o = run_qhull(pts);
  ASSERT_TRUE(o.ok);
  const double vol = hull_volume(h);
  EXPECT_NEAR(vol, o.volume, 1e-9 * std::abs(o.volume) + 1e-300);
  const std::set<int> ours = hull_vertices(h);
  if (exact_vertex_set) {
    EXPECT_EQ(ours, o.vertices);
    return;
  }
  // Degenerate input: qhull may keep collinear / coplanar points as vertices of its merged
  // facets and which of several near-coincident points is kept differs. Each qhull vertex must
  // be on our boundary, each of our corners (points of >= 3 facets) a qhull vertex, and the
  // volumes equal.
  const double tol = 10.0 * h.eps + 1e-14 * h.extent;
  for (int q : o.vertices) {
    const Vec3& x = pts[static_cast<std::size_t>(q)];
    EXPECT_LE(std::abs(max_face_distance(h, x)), tol) << "qhull vertex off our boundary";
  }
  const std::set<int> corners = corner_vertices(h);
  EXPECT_FALSE(corners.empty());
  for (int v : corners) {
    const Vec3& x = pts[static_cast<std::size_t>(v)];
    double d = -std::numeric_limits<double>::infinity();
    for (const auto& pl : o.planes)
      d = std::max(d, pl[0] * x[0] + pl[1] * x[1] + pl[2] * x[2] + pl[3]);
    EXPECT_LE(std::abs(d), tol) << "our corner off qhull's boundary";
    EXPECT_LE(distance_to_set(pts, o.vertices, x), tol) << "our corner " << v << " not qhull's";
  }
#else
  (void)h;
  (void)pts;
  (void)exact_vertex_set;
#endif
}

// Builds the hull incrementally: hull_init on the first `init` points, then hull_add_point for
// each other point (hint mode: 0 = -1, 1 = random alive face, 2 = a new face of the last
// insertion, 3 = garbage). Checks invariants after every insertion (points inside every face
// only if full_check_each; always at the end). Returns the stored points (a point rejected by
// hull_add_point is not stored, so indices shift).
Points build_incremental(Hull& hull, const Points& pts, int init, int hint_mode, unsigned seed,
                         bool full_check_each) {
  ConvexHull3& h = hull.h;
  EXPECT_EQ(hull_init(h, pts.data(), init), HullStatus::kOk);
  EXPECT_EQ(hull_check(h), HullStatus::kOk);
  Points stored(pts.begin(), pts.begin() + init);
  std::mt19937 rng(seed);
  for (std::size_t i = static_cast<std::size_t>(init); i < pts.size(); ++i) {
    int hint = -1;
    if (hint_mode == 1) {
      const std::vector<int> faces = alive_faces(h);
      hint = faces[std::uniform_int_distribution<std::size_t>(0, faces.size() - 1)(rng)];
    } else if (hint_mode == 2 && h.new_count > 0) {
      hint = h.new_faces[0];
    } else if (hint_mode == 3) {
      hint = std::uniform_int_distribution<int>(-10, 3 * h.max_faces)(rng);
    }
    const double outside = max_face_distance(h, pts[i]);
    const std::uint32_t gen0 = h.faces[0].generation;
    (void)gen0;
    int index = -1;
    const HullStatus s = hull_add_point(h, pts[i], hint, &index);
    EXPECT_TRUE(s == HullStatus::kOk || s == HullStatus::kInside) << to_string(s);
    if (s == HullStatus::kOk) {
      EXPECT_GT(outside, h.eps);
      EXPECT_EQ(index, static_cast<int>(stored.size()));
      stored.push_back(pts[i]);
      // Removed faces saw the point; new faces use it.
      for (int r = 0; r < h.removed_count; ++r) {
        EXPECT_GT(h.removed_face_data[r].normal.dot(pts[i]) - h.removed_face_data[r].offset,
                  -1e-12 * h.extent);
      }
      for (int k = 0; k < h.new_count; ++k) {
        const HullFace& f = h.faces[h.new_faces[k]];
        EXPECT_TRUE(f.alive);
        EXPECT_EQ(f.v[2], index);
      }
    } else {
      EXPECT_LE(outside, h.eps + 1e-12 * h.extent);
    }
    EXPECT_EQ(hull_check(h, full_check_each), HullStatus::kOk) << "after point " << i;
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_EQ(hull_check(h), HullStatus::kOk);
  return stored;
}

// ----------------------------------------------------------------------------- basic tests

TEST(ConvexHull3, StatusStrings) {
  EXPECT_STREQ(to_string(HullStatus::kOk), "ok");
  EXPECT_STREQ(to_string(HullStatus::kDegenerate), "degenerate");
  EXPECT_STREQ(to_string(HullStatus::kNumericalFailure), "numerical failure");
}

TEST(ConvexHull3, CreateAnyAlignment) {
  const HullCapacity cap{100, 200};
  const std::size_t bytes = hull_memsize(cap);
  ASSERT_GT(bytes, 0u);
  std::vector<std::byte> memory(bytes + 8);
  for (std::size_t shift : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{8}}) {
    ConvexHull3 h;
    ASSERT_EQ(hull_create(cap, memory.data() + shift, bytes, &h), HullStatus::kOk);
    const Points p = uniform_cube(100, 1);
    ASSERT_EQ(hull_init(h, p.data(), 100), HullStatus::kOk);
    EXPECT_EQ(hull_check(h), HullStatus::kOk);
  }
  ConvexHull3 h;
  EXPECT_EQ(hull_create(cap, memory.data(), bytes - 1, &h), HullStatus::kInvalidInput);
  EXPECT_EQ(hull_create(cap, nullptr, bytes, &h), HullStatus::kInvalidInput);
  EXPECT_EQ(hull_create(HullCapacity{3, 200}, memory.data(), bytes, &h), HullStatus::kInvalidInput);
  EXPECT_EQ(hull_memsize(HullCapacity{0, 0}), 0u);
}

TEST(ConvexHull3, Tetrahedron) {
  Hull hull(16);
  ASSERT_EQ(hull.status, HullStatus::kOk);
  const Points p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  ASSERT_EQ(hull_init(hull.h, p.data(), 4), HullStatus::kOk);
  EXPECT_EQ(hull.h.alive_face_count, 4);
  EXPECT_EQ(hull.h.vertex_count, 4);
  EXPECT_NEAR(hull_volume(hull.h), 1.0 / 6.0, 1e-15);
  EXPECT_EQ(hull_check(hull.h), HullStatus::kOk);
  double area = 0.0;
  for (int f : alive_faces(hull.h)) area += face_area(hull.h, f);
  EXPECT_NEAR(area, 1.5 + std::sqrt(3.0) / 2.0, 1e-14);
  // Outward normals: the centroid is inside every face.
  const Vec3 c(0.25, 0.25, 0.25);
  for (int f : alive_faces(hull.h)) EXPECT_LT(hull_face_distance(hull.h, f, c), 0.0);
}

TEST(ConvexHull3, CubeCornersAndCenter) {
  Hull hull(64);
  Points p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  p.emplace_back(0.5, 0.5, 0.5);
  p.emplace_back(0.5, 0.5, 1.0);  // on a face: coplanar, not a vertex
  p.emplace_back(1.0, 0.5, 1.0);  // on an edge
  ASSERT_EQ(hull_init(hull.h, p.data(), static_cast<int>(p.size())), HullStatus::kOk);
  EXPECT_EQ(hull_check(hull.h), HullStatus::kOk);
  EXPECT_EQ(hull.h.vertex_count, 8);
  EXPECT_EQ(hull.h.alive_face_count, 12);
  EXPECT_NEAR(hull_volume(hull.h), 1.0, 1e-15);
  ASSERT_EQ(hull_facets(hull.h), HullStatus::kOk);
  EXPECT_EQ(hull.h.facet_count, 6);
}

TEST(ConvexHull3, InsideCoplanarNearVertex) {
  Hull hull(64);
  Points p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  ASSERT_EQ(hull_init(hull.h, p.data(), 8), HullStatus::kOk);
  ConvexHull3& h = hull.h;
  const double eps = h.eps;
  EXPECT_NEAR(eps, 1e-10 * std::sqrt(3.0), 1e-20);
  const double volume = hull_volume(h);
  const int faces = h.alive_face_count;
  EXPECT_EQ(hull_add_point(h, Vec3(0.5, 0.5, 0.5), -1), HullStatus::kInside);
  EXPECT_EQ(hull_add_point(h, Vec3(0.3, 0.6, 1.0), -1), HullStatus::kInside);  // on a face
  EXPECT_EQ(hull_add_point(h, Vec3(0.3, 0.6, 1.0 + 0.5 * eps), -1), HullStatus::kInside);
  EXPECT_EQ(hull_add_point(h, Vec3(1.0, 1.0, 1.0), -1), HullStatus::kInside);  // duplicate
  EXPECT_EQ(hull_add_point(h, Vec3(1.0, 1.0, 1.0 + 0.9 * eps), -1), HullStatus::kInside);
  EXPECT_EQ(hull.h.point_count, 8);
  EXPECT_EQ(hull.h.alive_face_count, faces);
  EXPECT_EQ(hull_volume(h), volume);
  int index = -1;
  EXPECT_EQ(hull_add_point(h, Vec3(0.3, 0.6, 1.0 + 3.0 * eps), -1, &index), HullStatus::kOk);
  EXPECT_EQ(index, 8);
  EXPECT_EQ(hull_check(h), HullStatus::kOk);
  // A point in the plane of the top face but beyond an edge extends the (flat) top.
  EXPECT_EQ(hull_add_point(h, Vec3(0.5, 1.5, 1.0), -1), HullStatus::kOk);
  EXPECT_EQ(hull_check(h), HullStatus::kOk);
  EXPECT_NEAR(hull_volume(h), 1.0 + 1.0 / 6.0, 1e-9);  // plus a pyramid on the y = 1 face
}

TEST(ConvexHull3, Degenerate) {
  Hull hull(256);
  ConvexHull3& h = hull.h;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Points plane, line, same;
  for (int i = 0; i < 100; ++i) {
    const double x = u(rng), y = u(rng);
    plane.emplace_back(x, y, 0.3 * x - 0.2 * y + 1.0);  // coplanar up to rounding
    const double t = u(rng);
    line.emplace_back(1.0 + t, 2.0 - 3.0 * t, 0.5 * t);
    same.emplace_back(0.25, -0.5, 3.0);
  }
  EXPECT_EQ(hull_init(h, plane.data(), 100), HullStatus::kDegenerate);
  EXPECT_FALSE(h.built);
  EXPECT_EQ(hull_init(h, line.data(), 100), HullStatus::kDegenerate);
  EXPECT_EQ(hull_init(h, same.data(), 100), HullStatus::kDegenerate);
  EXPECT_EQ(hull_init(h, plane.data(), 3), HullStatus::kDegenerate);
  EXPECT_EQ(hull_add_point(h, Vec3(0, 0, 0), -1), HullStatus::kInvalidInput);  // no hull
  // Out of the plane by 1e-12 of the extent: flat at 1e-10, a hull at 1e-14.
  Points bump = plane;
  bump[37].z() += 1e-12;
  EXPECT_EQ(hull_init(h, bump.data(), 100), HullStatus::kDegenerate);
  EXPECT_EQ(hull_init(h, bump.data(), 100, 1e-14), HullStatus::kOk);
  EXPECT_EQ(hull_check(h), HullStatus::kOk);
  EXPECT_EQ(hull_check(h), HullStatus::kOk);
}

TEST(ConvexHull3, InvalidInput) {
  Hull hull(64);
  ConvexHull3& h = hull.h;
  Points p = uniform_cube(20, 3);
  p[7].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(hull_init(h, p.data(), 20), HullStatus::kInvalidInput);
  p[7].y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(hull_init(h, p.data(), 20), HullStatus::kInvalidInput);
  p[7].y() = 0.0;
  EXPECT_EQ(hull_init(h, p.data(), 20, -1.0), HullStatus::kInvalidInput);
  ASSERT_EQ(hull_init(h, p.data(), 20), HullStatus::kOk);
  const int faces = h.alive_face_count;
  EXPECT_EQ(hull_add_point(h, Vec3(std::nan(""), 5, 5), -1), HullStatus::kInvalidInput);
  EXPECT_EQ(hull_add_point(h, Vec3(5, -std::numeric_limits<double>::infinity(), 5), -1),
            HullStatus::kInvalidInput);
  EXPECT_EQ(h.alive_face_count, faces);
  EXPECT_EQ(h.point_count, 20);
  EXPECT_EQ(hull_check(h), HullStatus::kOk);
}

TEST(ConvexHull3, CapacityExceeded) {
  const Points sphere = on_sphere(40, 11);
  {
    Hull hull(10);
    EXPECT_EQ(hull_init(hull.h, sphere.data(), 11), HullStatus::kCapacityExceeded);
    ASSERT_EQ(hull_init(hull.h, sphere.data(), 10), HullStatus::kOk);
    EXPECT_EQ(hull_add_point(hull.h, Vec3::Zero(), -1), HullStatus::kInside);  // inside: fine
    const double volume = hull_volume(hull.h);
    EXPECT_EQ(hull_add_point(hull.h, Vec3(3, 0, 0), -1), HullStatus::kCapacityExceeded);
    EXPECT_EQ(hull_volume(hull.h), volume);
    EXPECT_EQ(hull_check(hull.h), HullStatus::kOk);
  }
  {
    // Face capacity: 8 points on a sphere need 12 faces.
    Hull hull(64, 11);
    EXPECT_EQ(hull_init(hull.h, sphere.data(), 8), HullStatus::kCapacityExceeded);
    EXPECT_FALSE(hull.h.built);
    Hull hull12(64, 12);
    ASSERT_EQ(hull_init(hull12.h, sphere.data(), 8), HullStatus::kOk);
    ASSERT_EQ(hull12.h.alive_face_count, 12);
    const double volume = hull_volume(hull12.h);
    EXPECT_EQ(hull_add_point(hull12.h, sphere[8], -1), HullStatus::kCapacityExceeded);
    EXPECT_EQ(hull_volume(hull12.h), volume);
    EXPECT_EQ(hull12.h.point_count, 8);
    EXPECT_EQ(hull_check(hull12.h), HullStatus::kOk);
    // The workspace stays usable.
    EXPECT_EQ(hull_add_point(hull12.h, Vec3::Zero(), -1), HullStatus::kInside);
  }
}

TEST(ConvexHull3, GenerationsAndFaceLists) {
  Hull hull(256);
  ConvexHull3& h = hull.h;
  const Points p = on_sphere(100, 21);
  ASSERT_EQ(hull_init(h, p.data(), 4), HullStatus::kOk);
  std::vector<std::uint32_t> generation(static_cast<std::size_t>(h.max_faces), 0);
  for (int f = 0; f < h.face_slots_used; ++f)
    generation[static_cast<std::size_t>(f)] = h.faces[f].generation;
  for (int i = 4; i < 100; ++i) {
    ASSERT_EQ(hull_add_point(h, p[static_cast<std::size_t>(i)], -1), HullStatus::kOk);
    // Every new face is a fresh (slot, generation).
    for (int k = 0; k < h.new_count; ++k) {
      const int f = h.new_faces[k];
      EXPECT_GT(h.faces[f].generation, generation[static_cast<std::size_t>(f)]);
      generation[static_cast<std::size_t>(f)] = h.faces[f].generation;
    }
    // On a sphere nothing becomes interior: new = removed + 2.
    EXPECT_EQ(h.new_count, h.removed_count + 2);
    for (int r = 0; r < h.removed_count; ++r)
      EXPECT_FALSE(h.faces[h.removed_faces[r]].alive &&
                   h.faces[h.removed_faces[r]].generation == h.removed_face_data[r].generation);
    // New faces are linked in horizon order.
    for (int k = 0; k < h.new_count; ++k) {
      const HullFace& f = h.faces[h.new_faces[k]];
      EXPECT_EQ(f.neighbor[1], h.new_faces[(k + 1) % h.new_count]);
    }
  }
  EXPECT_EQ(h.vertex_count, 100);
  EXPECT_EQ(h.alive_face_count, 196);
  EXPECT_EQ(hull_check(h), HullStatus::kOk);
}

// ----------------------------------------------------------------------------- oracle tests

struct Case {
  const char* name;
  Points points;
  bool exact_vertex_set;  // generic input: the vertex sets must be equal
};

std::vector<Case> oracle_cases() {
  std::vector<Case> c;
  for (unsigned seed : {1u, 2u, 3u}) {
    c.push_back({"cube10", uniform_cube(10, seed), true});
    c.push_back({"cube200", uniform_cube(200, 100 + seed), true});
    c.push_back({"cube2000", uniform_cube(2000, 200 + seed), true});
    c.push_back({"sphere300", on_sphere(300, 300 + seed), true});
    c.push_back({"tiny", uniform_cube(300, 400 + seed, 1e-9, Vec3(1e-9, 0, 0)), true});
    c.push_back({"huge", uniform_cube(300, 500 + seed, 1e9, Vec3(0, 3e9, 0)), true});
    c.push_back({"offset", uniform_cube(300, 600 + seed, 1.0, Vec3(1e4, -2e4, 5e3)), true});
    c.push_back({"cube_surface", cube_surface(300, 700 + seed), false});
    c.push_back({"cube_surface_tiny", cube_surface(200, 800 + seed, 1e-7), false});
    c.push_back({"cube_surface_huge", cube_surface(200, 900 + seed, 1e8), false});
    c.push_back({"grid_subset", grid_subset(7, 0.1, 300, 1000 + seed), false});
    c.push_back({"sphere_quantized",
                 [&] {
                   Points p = on_sphere(400, 1100 + seed);
                   for (Vec3& v : p) v = (v * 8.0).array().round().matrix() / 8.0;
                   return p;
                 }(),
                 false});
  }
  c.push_back({"grid5", grid(5, 1.0, 7), false});
  c.push_back({"grid6_scaled", grid(6, 0.1, 8), false});
  c.push_back({"grid4_huge", grid(4, 3e7, 9), false});
  return c;
}

TEST(ConvexHull3Oracle, InitMatchesQhull) {
  for (const Case& c : oracle_cases()) {
    SCOPED_TRACE(c.name);
    Hull hull(static_cast<int>(c.points.size()));
    ASSERT_EQ(hull_init(hull.h, c.points.data(), static_cast<int>(c.points.size())),
              HullStatus::kOk);
    ASSERT_EQ(hull_check(hull.h), HullStatus::kOk);
    expect_matches_qhull(hull.h, c.points, c.exact_vertex_set);
  }
}

TEST(ConvexHull3Oracle, IncrementalWithHintsMatchesQhull) {
  int mode = 0;
  for (const Case& c : oracle_cases()) {
    if (c.points.size() > 600) continue;
    SCOPED_TRACE(c.name);
    std::set<std::array<double, 3>> first_mode_vertices;
    for (int hint_mode = 0; hint_mode < 4; ++hint_mode) {
      SCOPED_TRACE(hint_mode);
      Hull hull(static_cast<int>(c.points.size()));
      const Points stored =
          build_incremental(hull, c.points, std::min<int>(12, static_cast<int>(c.points.size())),
                            hint_mode, 77u + static_cast<unsigned>(mode++), c.points.size() <= 200);
      if (HasFailure()) return;
      expect_matches_qhull(hull.h, stored, c.exact_vertex_set);
      // Same hull (volume) as from the points at once.
      Hull once(static_cast<int>(c.points.size()));
      ASSERT_EQ(hull_init(once.h, c.points.data(), static_cast<int>(c.points.size())),
                HullStatus::kOk);
      EXPECT_NEAR(hull_volume(hull.h), hull_volume(once.h), 1e-9 * hull_volume(once.h));
      // The acceptance rule does not depend on the hints: the same points end up as vertices.
      std::set<std::array<double, 3>> coords;
      for (int v : hull_vertices(hull.h)) {
        const Vec3& x = stored[static_cast<std::size_t>(v)];
        coords.insert({x.x(), x.y(), x.z()});
      }
      if (hint_mode == 0) {
        first_mode_vertices = coords;
      } else {
        EXPECT_EQ(coords, first_mode_vertices);
      }
    }
  }
}

TEST(ConvexHull3Oracle, LargeIncremental) {
  // kMaxHullPoints-sized workspace, light checks per insertion, full check at the end.
  const Points p = uniform_cube(3000, 31);
  Hull hull(kMaxHullPoints);
  const Points stored = build_incremental(hull, p, 8, 2, 5, false);
  EXPECT_EQ(hull_check(hull.h), HullStatus::kOk);
  expect_matches_qhull(hull.h, stored, true);
  const Points s = on_sphere(2000, 32);
  Hull sphere(kMaxHullPoints);
  const Points stored_s = build_incremental(sphere, s, 8, 2, 6, false);
  EXPECT_EQ(sphere.h.vertex_count, 2000);
  expect_matches_qhull(sphere.h, stored_s, true);
}

// ----------------------------------------------------------------------------- facets

void expect_valid_facets(ConvexHull3& h, bool drop_collinear) {
  ASSERT_EQ(hull_facets(h, 1e-6, drop_collinear), HullStatus::kOk);
  const double tol = h.eps + 1e-13 * h.extent;
  double total_area = 0.0, faces_area = 0.0;
  for (int f : alive_faces(h)) {
    faces_area += face_area(h, f);
    EXPECT_GE(h.facet_of_face[f], 0);
    EXPECT_LT(h.facet_of_face[f], h.facet_count);
  }
  int faces_in_facets = 0;
  for (int k = 0; k < h.facet_count; ++k) {
    const Vec3 n = h.facet_normal[k];
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    const int begin = h.facet_loop_start[k], end = h.facet_loop_start[k + 1];
    const int m = end - begin;
    ASSERT_GE(m, 3);
    faces_in_facets += h.facet_face_start[k + 1] - h.facet_face_start[k];
    for (int x = h.facet_face_start[k]; x < h.facet_face_start[k + 1]; ++x) {
      EXPECT_EQ(h.facet_of_face[h.facet_faces[x]], k);
    }
    Vec3 area = Vec3::Zero();
    const Vec3 origin = h.points[h.facet_loop[begin]];  // relative: far-from-origin data
    std::set<int> distinct;
    for (int i = 0; i < m; ++i) {
      const Vec3& a = h.points[h.facet_loop[begin + i]];
      const Vec3& b = h.points[h.facet_loop[begin + (i + 1) % m]];
      const Vec3& c = h.points[h.facet_loop[begin + (i + 2) % m]];
      distinct.insert(h.facet_loop[begin + i]);
      // Planar and supporting: on the plane within eps, never above it.
      EXPECT_LE(n.dot(a) - h.facet_offset[k], 1e-13 * h.extent);
      EXPECT_GE(n.dot(a) - h.facet_offset[k], -2.0 * tol);
      // Convex, counter-clockwise from outside: every turn is to the left.
      const double turn = (b - a).cross(c - b).dot(n);
      EXPECT_GE(turn, -tol * ((b - a).norm() + (c - b).norm()));
      area += (a - origin).cross(b - origin);
    }
    EXPECT_EQ(static_cast<int>(distinct.size()), m) << "loop not simple";
    EXPECT_GT(0.5 * area.dot(n), 0.0);
    total_area += 0.5 * area.dot(n);
  }
  EXPECT_EQ(faces_in_facets, h.alive_face_count);
  EXPECT_NEAR(total_area, faces_area, 1e-9 * faces_area);
}

TEST(ConvexHull3Facets, CubeFromLatticeSurface) {
  Points p;
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 5; ++y) {
      for (int z = 0; z < 5; ++z) {
        if (x == 0 || x == 4 || y == 0 || y == 4 || z == 0 || z == 4) p.emplace_back(x, y, z);
      }
    }
  }
  Hull hull(static_cast<int>(p.size()));
  ASSERT_EQ(hull_init(hull.h, p.data(), static_cast<int>(p.size())), HullStatus::kOk);
  ASSERT_EQ(hull_check(hull.h), HullStatus::kOk);
  expect_valid_facets(hull.h, true);
  EXPECT_EQ(hull.h.facet_count, 6);
  for (int k = 0; k < hull.h.facet_count; ++k) {
    EXPECT_EQ(hull.h.facet_loop_start[k + 1] - hull.h.facet_loop_start[k], 4);
    EXPECT_NEAR(hull.h.facet_normal[k].cwiseAbs().maxCoeff(), 1.0, 1e-15);
  }
  expect_valid_facets(hull.h, false);
  EXPECT_EQ(hull.h.facet_count, 6);
}

TEST(ConvexHull3Facets, OctahedronAndPrisms) {
  // Octahedron with points on its faces and edges: 8 triangular facets.
  Points p = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
              Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    Vec3 w(u(rng), u(rng), u(rng));
    w /= w.sum();
    const Vec3 s(u(rng) < 0.5 ? -1 : 1, u(rng) < 0.5 ? -1 : 1, u(rng) < 0.5 ? -1 : 1);
    p.push_back(w.cwiseProduct(s));  // on the face plane up to rounding
  }
  Hull hull(static_cast<int>(p.size()));
  ASSERT_EQ(hull_init(hull.h, p.data(), static_cast<int>(p.size())), HullStatus::kOk);
  ASSERT_EQ(hull_check(hull.h), HullStatus::kOk);
  expect_valid_facets(hull.h, true);
  EXPECT_EQ(hull.h.facet_count, 8);
  for (int k = 0; k < hull.h.facet_count; ++k) {
    EXPECT_EQ(hull.h.facet_loop_start[k + 1] - hull.h.facet_loop_start[k], 3);
  }
  EXPECT_NEAR(hull_volume(hull.h), 4.0 / 3.0, 1e-12);
}

TEST(ConvexHull3Facets, AllOracleCases) {
  for (const Case& c : oracle_cases()) {
    SCOPED_TRACE(c.name);
    Hull hull(static_cast<int>(c.points.size()));
    ASSERT_EQ(hull_init(hull.h, c.points.data(), static_cast<int>(c.points.size())),
              HullStatus::kOk);
    expect_valid_facets(hull.h, true);
    expect_valid_facets(hull.h, false);
  }
}

TEST(ConvexHull3Oracle, ZeroToleranceExactPredicates) {
  // eps = 0: every point outside in exact arithmetic is inserted, so the exact predicates alone
  // keep the hull valid. Grid points moved by a few ulps make nearly coplanar / collinear
  // configurations (slivers) on purpose.
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> ulps(-3, 3);
    Points p = grid(5, seed == 4 ? 0.1 : 1.0, seed);
    for (Vec3& v : p) {
      v += Vec3(1.0, 2.0, 3.0);  // no zero coordinates: their ulps would be subnormal
      for (int k = 0; k < 3; ++k) {
        const int n = ulps(rng);
        for (int i = 0; i < std::abs(n); ++i) v[k] = std::nextafter(v[k], n > 0 ? 1e300 : -1e300);
      }
    }
    Hull hull(static_cast<int>(p.size()));
    ConvexHull3& h = hull.h;
    ASSERT_EQ(hull_init(h, p.data(), 8, 0.0), HullStatus::kOk);
    Points stored(p.begin(), p.begin() + 8);
    for (std::size_t i = 8; i < p.size(); ++i) {
      const HullStatus s = hull_add_point(h, p[i], -1);
      ASSERT_TRUE(s == HullStatus::kOk || s == HullStatus::kInside) << to_string(s);
      if (s == HullStatus::kOk) stored.push_back(p[i]);
      ASSERT_EQ(hull_check(h), HullStatus::kOk) << "after point " << i;
    }
    // Compare at a tolerance (facets group the ulp-level bumps, as qhull's merging does).
    hull_set_eps(h, 1e-10 * h.extent);
    expect_matches_qhull(h, stored, false);
    expect_valid_facets(h, true);
    Hull once(static_cast<int>(p.size()));
    ASSERT_EQ(hull_init(once.h, p.data(), static_cast<int>(p.size()), 0.0), HullStatus::kOk);
    EXPECT_EQ(hull_check(once.h), HullStatus::kOk);
    EXPECT_NEAR(hull_volume(once.h), hull_volume(h), 1e-12 * hull_volume(h));
  }
}

// ----------------------------------------------------------------------------- dual use

struct Plane {
  Vec3 n;
  double h;
};

std::vector<Plane> random_planes(int count, unsigned seed) {
  const Points normals = on_sphere(count, seed);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  std::vector<Plane> planes;
  for (const Vec3& n : normals) planes.push_back({n, u(rng)});
  return planes;
}

// Brute force: every triple of planes, feasible intersection points, deduplicated.
Points brute_force_vertices(const std::vector<Plane>& planes) {
  Points out;
  const std::size_t m = planes.size();
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      for (std::size_t k = j + 1; k < m; ++k) {
        Eigen::Matrix3d a;
        a.row(0) = planes[i].n.transpose();
        a.row(1) = planes[j].n.transpose();
        a.row(2) = planes[k].n.transpose();
        if (std::abs(a.determinant()) < 1e-9) continue;
        const Vec3 x = a.partialPivLu().solve(Vec3(planes[i].h, planes[j].h, planes[k].h));
        bool feasible = true;
        for (const Plane& p : planes) feasible = feasible && p.n.dot(x) <= p.h + 1e-9;
        if (!feasible) continue;
        bool seen = false;
        for (const Vec3& y : out) seen = seen || (y - x).norm() < 1e-7;
        if (!seen) out.push_back(x);
      }
    }
  }
  return out;
}

// Primal vertices from the dual hull: one per planar facet (coplanar dual faces = one vertex).
Points dual_vertices(ConvexHull3& h) {
  Points out;
  EXPECT_EQ(hull_facets(h), HullStatus::kOk);
  for (int k = 0; k < h.facet_count; ++k) {
    EXPECT_GT(h.facet_offset[k], 0.0);
    out.push_back(h.facet_normal[k] / h.facet_offset[k]);
  }
  return out;
}

void expect_same_point_sets(const Points& a, const Points& b, double tol) {
  EXPECT_EQ(a.size(), b.size());
  for (const Vec3& x : a) {
    double d = std::numeric_limits<double>::infinity();
    for (const Vec3& y : b) d = std::min(d, (x - y).norm());
    EXPECT_LE(d, tol);
  }
  for (const Vec3& y : b) {
    double d = std::numeric_limits<double>::infinity();
    for (const Vec3& x : a) d = std::min(d, (x - y).norm());
    EXPECT_LE(d, tol);
  }
}

TEST(ConvexHull3Dual, HalfspaceIntersectionMatchesBruteForce) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE(seed);
    std::vector<Plane> planes = random_planes(60, 40 + seed);
    // Redundant planes (far) and a duplicate plane.
    planes.push_back({Vec3(0, 0, 1), 50.0});
    planes.push_back({Vec3(1, 1, 1).normalized(), 30.0});
    planes.push_back(planes[3]);
    Points dual;
    for (const Plane& p : planes) dual.push_back(p.n / p.h);
    Hull hull(static_cast<int>(dual.size()));
    ASSERT_EQ(hull_init(hull.h, dual.data(), static_cast<int>(dual.size())), HullStatus::kOk);
    ASSERT_EQ(hull_check(hull.h), HullStatus::kOk);
    const Points brute = brute_force_vertices(planes);
    expect_same_point_sets(dual_vertices(hull.h), brute, 1e-7);
    // Redundant planes are the dual points that are not hull vertices.
    const int m = static_cast<int>(planes.size());
    EXPECT_FALSE(hull_is_vertex(hull.h, m - 3));
    EXPECT_FALSE(hull_is_vertex(hull.h, m - 2));
    for (int i = 0; i < m - 1; ++i) {
      bool tight = false;
      for (const Vec3& x : brute) {
        tight = tight || std::abs(planes[static_cast<std::size_t>(i)].n.dot(x) -
                                  planes[static_cast<std::size_t>(i)].h) < 1e-9;
      }
      if (i != 3) {
        EXPECT_EQ(hull_is_vertex(hull.h, i), tight) << i;
      } else {  // the duplicate: at most one copy is a vertex
        EXPECT_EQ(hull_is_vertex(hull.h, 3) || hull_is_vertex(hull.h, m - 1), tight);
        EXPECT_FALSE(hull_is_vertex(hull.h, 3) && hull_is_vertex(hull.h, m - 1));
      }
    }
  }
}

TEST(ConvexHull3Dual, CuttingPlanesOneByOne) {
  // Outer-polytope style: start from a box, add cutting planes one at a time with the hint of
  // the dual face (= primal vertex) the plane cuts off.
  std::vector<Plane> planes;
  for (int a = 0; a < 3; ++a) {
    for (double s : {-1.0, 1.0}) {
      Vec3 n = Vec3::Zero();
      n[a] = s;
      planes.push_back({n, 2.0});
    }
  }
  Points dual;
  for (const Plane& p : planes) dual.push_back(p.n / p.h);
  // A box is a degenerate octahedron in the dual? No: 6 dual points of an octahedron, fine.
  Hull hull(512);
  ConvexHull3& h = hull.h;
  ASSERT_EQ(hull_init(h, dual.data(), 6), HullStatus::kOk);
  const Points sphere = on_sphere(150, 55);
  for (std::size_t i = 0; i < sphere.size(); ++i) {
    // Cut the vertex farthest out along this direction: the plane through its sphere point.
    const Plane cut{sphere[i], 1.0};
    int hint = -1;
    double best = -1.0;
    for (int f : alive_faces(h)) {
      const Vec3 x = h.faces[f].normal / h.faces[f].offset;
      if (cut.n.dot(x) - cut.h > best) {
        best = cut.n.dot(x) - cut.h;
        hint = f;
      }
    }
    const HullStatus s = hull_add_point(h, cut.n / cut.h, hint);
    ASSERT_TRUE(s == HullStatus::kOk || s == HullStatus::kInside);
    if (s == HullStatus::kOk) planes.push_back(cut);
    ASSERT_EQ(hull_check(h), HullStatus::kOk);
    if (i % 50 == 49) expect_same_point_sets(dual_vertices(h), brute_force_vertices(planes), 1e-7);
  }
}

// ----------------------------------------------------------------------------- timing

TEST(ConvexHull3Timing, DualPointsAndIncrementalInsert) {
  // Not a pass/fail benchmark: prints the costs the region algorithms care about.
  const std::vector<Plane> planes = random_planes(700, 99);
  Points dual;
  for (const Plane& p : planes) dual.push_back(p.n / p.h);
  Hull hull(kMaxHullPoints);
  constexpr int kRepeats = 20;
  auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < kRepeats; ++r)
    ASSERT_EQ(hull_init(hull.h, dual.data(), 700), HullStatus::kOk);
  auto t1 = std::chrono::steady_clock::now();
  const double init_us = std::chrono::duration<double, std::micro>(t1 - t0).count() / kRepeats;
  const int dual_vertices_700 = hull.h.vertex_count;
  // One by one with hull_add_point, hint -1.
  t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < kRepeats; ++r) {
    ASSERT_EQ(hull_init(hull.h, dual.data(), 4), HullStatus::kOk);
    for (int i = 4; i < 700; ++i)
      (void)hull_add_point(hull.h, dual[static_cast<std::size_t>(i)], -1);
  }
  t1 = std::chrono::steady_clock::now();
  const double add_us = std::chrono::duration<double, std::micro>(t1 - t0).count() / kRepeats;

  // Per-point insertion at 200 points (sphere: every point a vertex), with a visible hint
  // (inner-polytope style) and without.
  const Points s = on_sphere(400, 98);
  double hinted = 0.0, unhinted = 0.0;
  for (int r = 0; r < kRepeats; ++r) {
    for (int mode = 0; mode < 2; ++mode) {
      ASSERT_EQ(hull_init(hull.h, s.data(), 200), HullStatus::kOk);
      int hint_faces[200];
      for (int i = 0; i < 200; ++i) {
        const Vec3& p = s[static_cast<std::size_t>(200 + i)];
        int best = -1;
        double bd = -1e300;
        for (int f = 0; f < hull.h.face_slots_used; ++f) {
          if (hull.h.faces[f].alive && hull_face_distance(hull.h, f, p) > bd) {
            bd = hull_face_distance(hull.h, f, p);
            best = f;
          }
        }
        hint_faces[i] = mode == 0 ? best : -1;
        const auto a = std::chrono::steady_clock::now();
        (void)hull_add_point(hull.h, p, hint_faces[i]);
        const auto b = std::chrono::steady_clock::now();
        (mode == 0 ? hinted : unhinted) += std::chrono::duration<double, std::micro>(b - a).count();
      }
    }
  }
  // Worst case for the dual use: every plane non-redundant (700 points on a sphere), and the
  // largest workspace.
  const Points s700 = on_sphere(700, 97);
  t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < kRepeats; ++r)
    ASSERT_EQ(hull_init(hull.h, s700.data(), 700), HullStatus::kOk);
  t1 = std::chrono::steady_clock::now();
  const double sphere_us = std::chrono::duration<double, std::micro>(t1 - t0).count() / kRepeats;
  const Points s4608 = on_sphere(kMaxHullPoints, 96);
  t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(hull_init(hull.h, s4608.data(), kMaxHullPoints), HullStatus::kOk);
  t1 = std::chrono::steady_clock::now();
  const double big_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  std::printf(
      "[timing] hull_init 700 dual points (%d non-redundant): %.1f us; via hull_add_point(-1): "
      "%.1f us\n",
      dual_vertices_700, init_us, add_us);
  std::printf("[timing] hull_init 700 sphere points: %.1f us; %d sphere points: %.1f us\n",
              sphere_us, kMaxHullPoints, big_us);
  std::printf("[timing] insert at 200..400 sphere points: %.3f us/point with hint, %.3f without\n",
              hinted / (kRepeats * 200), unhinted / (kRepeats * 200));
  RecordProperty("init700_us", std::to_string(init_us));
}

}  // namespace
}  // namespace balance
