#include "region_assembly.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace balance::detail {

RegionStatus chebyshev_ball(const Halfspace3* planes, int count, LpWorkspace& ws,
                            Eigen::Vector3d* center, double* radius) {
  if (lp_begin(ws, 4, count) != LpStatus::kOk) return RegionStatus::kCapacityExceeded;
  for (int k = 0; k < count; ++k) {
    const int rows[4] = {0, 1, 2, 3};
    const double norm = planes[k].normal.norm();
    const double vals[4] = {planes[k].normal.x(), planes[k].normal.y(), planes[k].normal.z(), norm};
    if (lp_add_column(ws, 0.0, kLpInfinity, planes[k].offset, 4, rows, vals) != LpStatus::kOk)
      return RegionStatus::kCapacityExceeded;
  }
  for (int r = 0; r < 3; ++r) (void)lp_set_row_bounds(ws, r, 0.0, 0.0);
  (void)lp_set_row_bounds(ws, 3, 1.0, 1.0);
  if (lp_end(ws) != LpStatus::kOk) return RegionStatus::kSolverFailure;
  const LpInfo info = lp_solve(ws);
  // The dual is infeasible only if the normals do not positively span R^3 (unbounded region).
  if (info.status != LpStatus::kOptimal) return RegionStatus::kSolverFailure;
  *center = Eigen::Vector3d(lp_row_dual(ws, 0), lp_row_dual(ws, 1), lp_row_dual(ws, 2));
  *radius = lp_row_dual(ws, 3);
  return *radius < 0.0 ? RegionStatus::kEmpty : RegionStatus::kOk;
}

namespace {

// Whether facet f's loop turns right somewhere by more than eps (a vertex farther than eps
// inside the chord of its neighbours, in the facet's plane).
bool facet_dented(const ConvexHull3& hull, int f, double eps) {
  const int a = hull.facet_loop_start[f], n = hull.facet_loop_start[f + 1] - a;
  const Eigen::Vector3d& normal = hull.facet_normal[f];
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d& p0 = hull.points[hull.facet_loop[a + (k + n - 1) % n]];
    const Eigen::Vector3d& p1 = hull.points[hull.facet_loop[a + k]];
    const Eigen::Vector3d& p2 = hull.points[hull.facet_loop[a + (k + 1) % n]];
    const double chord = (p2 - p0).norm();
    const double turn = normal.dot((p1 - p0).cross(p2 - p1));
    if (chord > 0.0 && -turn > eps * chord) return true;
  }
  return false;
}

// The output faces: a planar facet (index >= 0), or one triangle of a dented facet (slot
// -1 - index). A face's boundary loop, its vertices counter-clockwise seen from outside.
struct FaceLoop {
  const int* index;
  int n;
};
inline FaceLoop face_loop(const ConvexHull3& hull, int face) {
  if (face >= 0)
    return {hull.facet_loop + hull.facet_loop_start[face],
            hull.facet_loop_start[face + 1] - hull.facet_loop_start[face]};
  return {hull.faces[-1 - face].v, 3};
}

// A run of dropped points (collinear[p] == occurrences[p]) between two kept corners must stay
// within eps of their chord (locally collinear points can still trace a curve): otherwise keep
// the whole run (collinear -1), and repeat until no loop changes (the kept set only grows).
void keep_curved_runs(const ConvexHull3& hull, const int* faces, int face_count,
                      const int* occurrences, int* collinear, double eps) {
  for (bool changed = true; changed;) {
    changed = false;
    for (int e = 0; e < face_count; ++e) {
      const FaceLoop loop = face_loop(hull, faces[e]);
      const int n = loop.n;
      auto dropped = [&](int k) {
        const int p = loop.index[k % n];
        return collinear[p] == occurrences[p];
      };
      int first_kept = -1;
      for (int k = 0; k < n && first_kept < 0; ++k)
        if (!dropped(k)) first_kept = k;
      if (first_kept < 0) continue;
      for (int k = first_kept; k < first_kept + n;) {
        int next = k + 1;
        while (next < first_kept + n && dropped(next)) ++next;
        if (next > k + 1) {
          const Eigen::Vector3d& pa = hull.points[loop.index[k % n]];
          const Eigen::Vector3d& pb = hull.points[loop.index[next % n]];
          const Eigen::Vector3d d = pb - pa;
          bool straight = true;
          for (int t = k + 1; t < next && straight; ++t) {
            const Eigen::Vector3d& pt = hull.points[loop.index[t % n]];
            const double len2 = d.squaredNorm();
            const double u = len2 > 0.0 ? std::clamp((pt - pa).dot(d) / len2, 0.0, 1.0) : 0.0;
            straight = (pa + u * d - pt).norm() <= eps;
          }
          if (!straight) {
            for (int t = k + 1; t < next; ++t) collinear[loop.index[t % n]] = -1;
            changed = true;
          }
        }
        k = next;
      }
    }
  }
}

}  // namespace

RegionStatus region_from_primal_hull(ConvexHull3& hull, const Eigen::Vector3d& shift,
                                     BalanceData& data, Region& out) {
  // Faces are the hull's planar facets at the hull's own tolerance: a triangle joins a facet
  // when its three vertices are within eps (1e-8 of the points' extent, above the support
  // points' noise from the multiplier floors) of the seed's plane; a larger merging tolerance
  // was tried and makes non-convex facets. No angle test: a triangle of height H whose vertices
  // are within eps of the plane has a normal known only to eps / H, so an angle test rejects
  // small coplanar triangles (3 nm of noise over a 2 mm high triangle is 1.2e-6 rad) and leaves
  // them as notches in the merged face's outline (stances 1723 and 6941 of the family test).
  const double eps = hull.eps;
  constexpr double kDistanceTestOnly = 3.14159265358979323846;  // angle tolerance: any angle
  if (hull_facets(hull, kDistanceTestOnly, false) != HullStatus::kOk)
    return RegionStatus::kSolverFailure;
  int* region_index = data.int_scratch;                  // point -> region vertex
  int* occurrences = data.int_scratch + kMaxHullPoints;  // loops containing the point
  int* collinear = data.int_scratch + 2 * kMaxHullPoints;
  // Two nearly coplanar facets (a vertex a few eps off the plane) can share their triangles
  // so that one of them is left with a dented outline (stance 986): such a facet is returned
  // as its triangles, each exactly planar and convex.
  int* faces = data.int_scratch + 3 * kMaxHullPoints;  // up to hull.max_faces entries
  int face_count = 0;
  for (int f = 0; f < hull.facet_count; ++f) {
    if (!facet_dented(hull, f, eps)) {
      faces[face_count++] = f;
      continue;
    }
    for (int x = hull.facet_face_start[f]; x < hull.facet_face_start[f + 1]; ++x)
      faces[face_count++] = -1 - hull.facet_faces[x];
  }
  // A boundary point that lies on the segment of its neighbours in EVERY face loop it belongs
  // to is not a vertex (it sits on an edge): drop it from all loops at once, so that adjacent
  // faces keep matching edges.
  for (int p = 0; p < hull.point_count; ++p) region_index[p] = occurrences[p] = collinear[p] = 0;
  for (int e = 0; e < face_count; ++e) {
    const FaceLoop loop = face_loop(hull, faces[e]);
    const int n = loop.n;
    for (int k = 0; k < n; ++k) {
      const int p = loop.index[k];
      const Eigen::Vector3d& prev = hull.points[loop.index[(k + n - 1) % n]];
      const Eigen::Vector3d& next = hull.points[loop.index[(k + 1) % n]];
      const Eigen::Vector3d d = next - prev;
      const double len2 = d.squaredNorm();
      const double t =
          len2 > 0.0 ? std::clamp((hull.points[p] - prev).dot(d) / len2, 0.0, 1.0) : 0.0;
      occurrences[p]++;
      if ((prev + t * d - hull.points[p]).norm() <= eps) collinear[p]++;
    }
  }
  keep_curved_runs(hull, faces, face_count, occurrences, collinear, eps);
  for (int p = 0; p < hull.point_count; ++p) region_index[p] = -1;
  out.face_start.clear();
  out.face_indices.clear();
  (void)out.face_start.push_back(0);
  for (int e = 0; e < face_count; ++e) {
    const FaceLoop loop = face_loop(hull, faces[e]);
    int corners = 0;
    for (int k = 0; k < loop.n; ++k) {
      const int p = loop.index[k];
      corners += (collinear[p] < occurrences[p]) ? 1 : 0;
    }
    if (corners < 3) continue;  // a sliver within the tolerance: not a face
    for (int k = 0; k < loop.n; ++k) {
      const int p = loop.index[k];
      if (collinear[p] == occurrences[p]) continue;
      if (region_index[p] < 0) {
        region_index[p] = out.vertices.size();
        if (!out.vertices.push_back(hull.points[p] + shift)) return RegionStatus::kCapacityExceeded;
      }
      if (!out.face_indices.push_back(region_index[p])) return RegionStatus::kCapacityExceeded;
    }
    Halfspace3 h;
    if (faces[e] >= 0) {
      h.normal = hull.facet_normal[faces[e]];
      h.offset = hull.facet_offset[faces[e]] + h.normal.dot(shift);
    } else {
      // The hull triangle's own plane, the one the hull's convexity holds for (within eps),
      // also for a needle whose normal is poorly determined: its vertices are still
      // counter-clockwise around it (stance 2363: a facet's plane made a needle clockwise).
      const HullFace& t = hull.faces[-1 - faces[e]];
      h.normal = t.normal;
      double offset = -kInfinity;
      for (int k = 0; k < 3; ++k) offset = std::fmax(offset, h.normal.dot(hull.points[t.v[k]]));
      h.offset = offset + h.normal.dot(shift);
    }
    if (!out.halfspaces.push_back(h) || !out.face_start.push_back(out.face_indices.size()))
      return RegionStatus::kCapacityExceeded;
  }
  return RegionStatus::kOk;
}

RegionStatus intersect_halfspaces(const Halfspace3* planes, int count, const Eigen::Vector3d& shift,
                                  BalanceData& data, Region& out) {
  Eigen::Vector3d x0;
  double radius = 0.0;
  const RegionStatus cs = chebyshev_ball(planes, count, data.small_lp, &x0, &radius);
  if (cs != RegionStatus::kOk) return cs;
  if (radius <= 1e-7) return RegionStatus::kNoInterior;
  if (count > kMaxHullPoints) return RegionStatus::kCapacityExceeded;
  // The dual points in a spread order: plane k + 1 is usually the next edge of the same
  // cross-section, a neighbour of plane k on the hull, and inserting neighbours one after the
  // other keeps re-assigning the pending points' conflicts (measured, 17-point exact region at
  // 10 um: 1.44 M -> 0.61 M instructions of conflict assignment, 14.83 M -> 13.55 M in all).
  // Steps of about 0.618 count (coprime to count) visit every plane once.
  int* point_of = data.int_scratch;  // plane -> dual point
  int stride = static_cast<int>(0.618 * count) | 1;
  while (std::gcd(stride, count) != 1) stride += 2;
  Eigen::Vector3d* dual = data.dual_points;
  for (int p = 0, k = 0; p < count; ++p, k = (k + stride) % count) {
    point_of[k] = p;
    const double n = planes[k].normal.norm();
    const Eigen::Vector3d u = planes[k].normal / n;
    dual[p] = u / (planes[k].offset / n - u.dot(x0));
  }
  ConvexHull3& hull = data.cut;
  hull_reset(hull);
  const HullStatus hs = hull_init(hull, dual, count, 1e-11);
  if (hs == HullStatus::kDegenerate) return RegionStatus::kNoInterior;
  if (hs == HullStatus::kCapacityExceeded) return RegionStatus::kCapacityExceeded;
  if (hs != HullStatus::kOk) return RegionStatus::kSolverFailure;
  if (hull_facets(hull) != HullStatus::kOk) return RegionStatus::kSolverFailure;
  // Region vertices: one per dual facet.
  for (int f = 0; f < hull.facet_count; ++f) {
    const double o = hull.facet_offset[f];
    if (!(o > 0.0)) return RegionStatus::kSolverFailure;
    if (!out.vertices.push_back(x0 + hull.facet_normal[f] / o + shift))
      return RegionStatus::kCapacityExceeded;
  }
  // Region faces: one per dual hull vertex, its loop = the facets around it.
  out.face_start.clear();
  out.face_indices.clear();
  (void)out.face_start.push_back(0);
  for (int k = 0; k < hull.point_count; ++k) {  // in plane order
    const int p = point_of[k];
    const int f0 = hull.vertex_face[p];
    if (f0 < 0) continue;
    const int loop_begin = out.face_indices.size();
    int f = f0;
    int guard = 0;
    do {
      const HullFace& face = hull.faces[f];
      const int c = face.v[0] == p ? 0 : (face.v[1] == p ? 1 : 2);
      const int facet = hull.facet_of_face[f];
      const int size = out.face_indices.size();
      if (size == loop_begin || out.face_indices[size - 1] != facet) {
        if (!out.face_indices.push_back(facet)) return RegionStatus::kCapacityExceeded;
      }
      f = face.neighbor[(c + 2) % 3];
    } while (f != f0 && ++guard < hull.max_faces);
    int size = out.face_indices.size();
    if (size - loop_begin > 1 && out.face_indices[size - 1] == out.face_indices[loop_begin]) {
      out.face_indices.pop_back();
      --size;
    }
    if (size - loop_begin < 3) {  // the plane only touches the region (degenerate vertex)
      (void)out.face_indices.resize(loop_begin);
      continue;
    }
    Halfspace3 h;
    const double n = planes[k].normal.norm();
    h.normal = planes[k].normal / n;
    h.offset = planes[k].offset / n + h.normal.dot(shift);
    if (!out.halfspaces.push_back(h) || !out.face_start.push_back(out.face_indices.size()))
      return RegionStatus::kCapacityExceeded;
  }
  return RegionStatus::kOk;
}

}  // namespace balance::detail
