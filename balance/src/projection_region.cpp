// Method 3: the paper's iterative projection (Algorithm 1 with the four improvements of
// section III): LPs over linearised friction cones; the next direction is the normal of the
// inner face with the largest support function s_i (distance from the face to the farthest
// outer vertex); the stopping measure is sum_i s_i A_i / 3 (or max s_i); the inner polytope
// (hull of support points) grows by an incremental hull insertion started from the search
// face; the outer polytope (intersection of support half-spaces) is cut by plane insertion in
// the dual hull, started from the support point's dual face. ProjectionMeasure::kVolume swaps
// the measure for the outer volume each inner face cuts off (projection_volume_measure.hpp).
#include <Eigen/Geometry>
#include <cmath>

#include "cross_section.hpp"
#include "projection_support_lp.hpp"
#include "region_assembly.hpp"
#include "region_methods.hpp"

namespace balance::detail {
namespace {

struct SupportSolver {
  LpWorkspace& ws;
  int com_col;
  RegionStats& stats;
  LpSettings settings;
  // Maximises d . c over the equilibrium set with the joint LP; returns the support point
  // (relative coordinates).
  RegionStatus solve(const Eigen::Vector3d& d, Eigen::Vector3d* c) {
    for (int a = 0; a < 3; ++a) (void)lp_set_cost(ws, com_col + a, -d[a]);
    const LpInfo info = lp_solve(ws, settings);
    stats.lp_solves++;
    stats.pivots += info.iterations;
    if (info.status == LpStatus::kInfeasible) return RegionStatus::kEmpty;
    if (info.status != LpStatus::kOptimal) return RegionStatus::kSolverFailure;
    *c = Eigen::Vector3d(lp_column_value(ws, com_col), lp_column_value(ws, com_col + 1),
                         lp_column_value(ws, com_col + 2));
    return RegionStatus::kOk;
  }
  // The same by acceleration blocks (projection_support_lp.hpp), with the joint LP as the
  // fallback if a block LP ever fails; *h >= max d . c (the plane for the outer polytope).
  bool decomposed = false;
  bool started = false;     // begin_decomposed_support was called
  bool warm_start = false;  // RegionSettings::warm_start
  RegionStatus support(BalanceData& data, const Eigen::Vector3d& d, Eigen::Vector3d* c, double* h) {
    if (decomposed && decomposed_support(data, d, settings, stats, c, h) == RegionStatus::kOk)
      return RegionStatus::kOk;
    decomposed = false;
    const RegionStatus st = solve(d, c);
    *h = d.dot(*c);
    return st;
  }
};

// Outer polytope vertex of a dual face: x_in + N / o.
inline Eigen::Vector3d outer_vertex(const ConvexHull3& outer, int f, const Eigen::Vector3d& x_in) {
  return x_in + outer.faces[f].normal / outer.faces[f].offset;
}

// Support function of inner face f over the outer vertices, by a scan of the dual faces.
void scan_support(const ConvexHull3& inner, const ConvexHull3& outer, int f,
                  const Eigen::Vector3d& x_in, BalanceData& data) {
  const HullFace& face = inner.faces[f];
  double best = -kInfinity;
  int best_face = -1;
  for (int g = 0; g < outer.face_slots_used; ++g) {
    if (!outer.faces[g].alive) continue;
    const double s = face.normal.dot(outer_vertex(outer, g, x_in)) - face.offset;
    if (s > best) {
      best = s;
      best_face = g;
    }
  }
  data.support_value[f] = best;
  data.support_face[f] = best_face;
  data.support_gen[f] = best_face >= 0 ? outer.faces[best_face].generation : 0;
  data.support_inner_gen[f] = face.generation;
}

// Accumulates the phases of the iterations into RegionStats when the caller gave a clock.
struct PhaseClock {
  double (*clock_us)() = nullptr;
  double t0 = 0.0;
  void start() {
    if (clock_us != nullptr) t0 = clock_us();
  }
  void stop(double* us) const {
    if (clock_us != nullptr) *us += clock_us() - t0;
  }
};

bool cache_valid(const ConvexHull3& inner, const ConvexHull3& outer, int f,
                 const BalanceData& data) {
  if (data.support_inner_gen[f] != inner.faces[f].generation) return false;
  const int g = data.support_face[f];
  return g >= 0 && outer.faces[g].alive && outer.faces[g].generation == data.support_gen[f];
}

// A support half-space n . x <= h as a point of the dual hull around the interior point x_in.
inline Eigen::Vector3d dual_point(const Eigen::Vector3d& n, double h, const Eigen::Vector3d& x_in) {
  return n / (h - n.dot(x_in));
}

// The initial inner hull (support points of the 6 axis directions, then of the 8 cube diagonals
// if still flat), the interior point x_in (centroid of its vertices) and the initial outer
// polytope (CoM bounds and the support planes, as dual points). The first two directions go to
// the joint LP, the others already by blocks around the midpoint of the first two points.
RegionStatus initial_polytopes(SupportSolver& lp, BalanceData& data, PhaseClock& clock,
                               RegionStats& stats, Eigen::Vector3d* x_in) {
  Eigen::Vector3d* pts = data.vec_scratch;
  Halfspace3* planes = data.planes;
  int n0 = 0;
  ConvexHull3& inner = data.inner;
  ConvexHull3& outer = data.outer;
  hull_reset(inner);
  hull_reset(outer);
  HullStatus hs = HullStatus::kDegenerate;
  for (int round = 0; round < 2 && hs == HullStatus::kDegenerate; ++round) {
    const int count = round == 0 ? 6 : 8;
    for (int k = 0; k < count; ++k) {
      Eigen::Vector3d d;
      if (round == 0) {
        d = Eigen::Vector3d::Zero();
        d[k / 2] = (k % 2 == 0) ? 1.0 : -1.0;
      } else {
        d = Eigen::Vector3d((k & 1) ? -1.0 : 1.0, (k & 2) ? -1.0 : 1.0, (k & 4) ? -1.0 : 1.0)
                .normalized();
      }
      clock.start();
      double h = 0.0;
      const RegionStatus st = lp.support(data, d, &pts[n0], &h);
      clock.stop(&stats.solve_us);
      if (st != RegionStatus::kOk) return st;
      planes[n0].normal = d;
      planes[n0].offset = h;
      ++n0;
      if (n0 == 2 && !lp.started) {
        // The midpoint of the two x extremes is inside Y (inside every P_j unless both lie on
        // one facet of it: then a ray LP fails and the joint LP takes over): the ray origin.
        clock.start();
        lp.started = true;
        lp.decomposed = begin_decomposed_support(data.scaled, 0.5 * (pts[0] + pts[1]),
                                                 lp.warm_start, data) == LpStatus::kOk;
        for (int i = 0; i < n0 && lp.decomposed; ++i) {
          add_support_plane(data, planes[i].normal, planes[i].offset);
          add_known_point(data, pts[i]);
        }
        clock.stop(&stats.solve_us);
      }
    }
    clock.start();
    hull_reset(inner);
    hs = hull_init(inner, pts, n0, 1e-8);
    clock.stop(&stats.update_us);
  }
  if (hs == HullStatus::kDegenerate) return RegionStatus::kNoInterior;
  if (hs != HullStatus::kOk) return RegionStatus::kSolverFailure;

  *x_in = Eigen::Vector3d::Zero();
  int nv = 0;
  for (int p = 0; p < inner.point_count; ++p) {
    if (inner.vertex_face[p] < 0) continue;
    *x_in += inner.points[p];
    ++nv;
  }
  *x_in /= nv;

  Eigen::Vector3d* dual = data.dual_points;
  int nd = 0;
  for (const Halfspace3& b : data.scaled.bounds) dual[nd++] = dual_point(b.normal, b.offset, *x_in);
  for (int k = 0; k < n0; ++k) dual[nd++] = dual_point(planes[k].normal, planes[k].offset, *x_in);
  clock.start();
  hs = hull_init(outer, dual, nd, 1e-12);
  clock.stop(&stats.update_us);
  if (hs != HullStatus::kOk) return RegionStatus::kSolverFailure;
  return RegionStatus::kOk;
}

// The inner face with the largest support function (-1 if none is positive) and the measure:
// the paper's sum s_i A_i / 3, or with by_volume V(outer) - V(inner) and in *volume_face the
// face cutting off the largest outer volume (-1 if none). Refreshes stale cache entries. False
// if a support value is negative beyond rounding (the inner polytope outside the outer one: a
// bug).
bool largest_gap_face(const ConvexHull3& inner, const ConvexHull3& outer,
                      const Eigen::Vector3d& x_in, bool by_volume, BalanceData& data, int* face,
                      int* volume_face, double* gap, double* measure_m3) {
  VolumeMeasureScratch& vol = data.volume;
  int best = -1, best_by_volume = -1;
  double best_s = 0.0, measure = 0.0, best_v = 0.0;
  for (int f = 0; f < inner.face_slots_used; ++f) {
    if (!inner.faces[f].alive) continue;
    if (!cache_valid(inner, outer, f, data)) scan_support(inner, outer, f, x_in, data);
    double s = data.support_value[f];
    if (s < -1e-7) return false;
    if (s < 0.0) s = 0.0;
    if (by_volume) {
      // The cut-off volume, recomputed when the face is new or the outer change reached it.
      const HullFace& hf = inner.faces[f];
      if (vol.cut_inner_gen[f] != hf.generation) {
        vol.cut_volume[f] =
            s > 0.0 ? outer_cut_volume(outer, x_in, hf.normal, hf.offset, data.support_face[f], vol)
                    : 0.0;
        vol.cut_inner_gen[f] = hf.generation;
      }
      if (vol.cut_volume[f] > best_v) {
        best_v = vol.cut_volume[f];
        best_by_volume = f;
      }
    } else {
      measure += s * face_area(inner, f) / 3.0;
    }
    if (s > best_s) {
      best_s = s;
      best = f;
    }
  }
  if (by_volume) measure = outer_polytope_volume(outer, x_in, vol) - hull_volume(inner);
  *face = best;
  *volume_face = best_by_volume;
  *gap = best_s;
  *measure_m3 = measure;
  return true;
}

// After an outer insertion, only the inner faces the removed part of the outer polytope reaches
// beyond change their cut-off volume: forget those.
void invalidate_cut_volumes(const ConvexHull3& inner, const ConvexHull3& outer,
                            const Eigen::Vector3d& x_in, VolumeMeasureScratch& vol) {
  for (int f = 0; f < inner.face_slots_used; ++f) {
    if (!inner.faces[f].alive || vol.cut_inner_gen[f] != inner.faces[f].generation) continue;
    if (outer_change_reaches(outer, x_in, inner.faces[f].normal, inner.faces[f].offset))
      vol.cut_inner_gen[f] = 0;
  }
}

// Among the faces the last insertion created (data.int_scratch[0, local_count)), the one with
// the largest support function above tol, or -1.
int newest_gap_face(const ConvexHull3& inner, const ConvexHull3& outer, const BalanceData& data,
                    int local_count, double tol) {
  int local = -1;
  double local_s = tol;
  for (int k = 0; k < local_count; ++k) {
    const int f = data.int_scratch[k];
    if (!inner.faces[f].alive || !cache_valid(inner, outer, f, data)) continue;
    if (data.support_value[f] > local_s) {
      local_s = data.support_value[f];
      local = f;
    }
  }
  return local;
}

// The returned faces merge coplanar triangles (their plane is a facet's mean), so the gap is
// measured for the returned faces themselves against the outer polytope: a bound for every face.
void report_face_gap(const ConvexHull3& outer, const Eigen::Vector3d& x_in,
                     const Eigen::Vector3d& origin_m, Region& out) {
  for (const Halfspace3& h : out.halfspaces) {
    double worst = -kInfinity;
    for (int g = 0; g < outer.face_slots_used; ++g) {
      if (!outer.faces[g].alive) continue;
      worst = std::fmax(worst, h.normal.dot(outer_vertex(outer, g, x_in) + origin_m) - h.offset);
    }
    out.stats.max_support_gap_m = std::fmax(out.stats.max_support_gap_m, worst);
  }
}

}  // namespace

RegionStatus compute_projection_region(const RegionSettings& settings, BalanceData& data,
                                       Region& out) {
  const ScaledProblem& sp = data.scaled;
  const int bound_count = com_bound_vertices(data);
  if (bound_count == 0) return RegionStatus::kEmpty;
  if (bound_count < 0) return RegionStatus::kInvalidProblem;
  LpWorkspace& ws = data.joint_lp;
  int com_col = 0;
  const LpStatus built = build_joint_lp(sp, ws, &com_col, settings.warm_start);
  if (built != LpStatus::kOk)
    return built == LpStatus::kCapacityExceeded ? RegionStatus::kCapacityExceeded
                                                : RegionStatus::kSolverFailure;
  // The scaled joint LP is O(1) everywhere, so a primal tolerance of 1e-10 is safe, and it must
  // stay below the multiplier floors (3e-10..6e-10) for those to break the degeneracy.
  LpSettings lp_settings;
  lp_settings.primal_tolerance = 1e-10;
  SupportSolver lp{ws, com_col, out.stats, lp_settings};
  lp.warm_start = settings.warm_start;
  PhaseClock clock{settings.phase_clock_us, 0.0};
  const bool by_volume = settings.measure == ProjectionMeasure::kVolume;
  VolumeMeasureScratch& vol = data.volume;

  ConvexHull3& inner = data.inner;
  ConvexHull3& outer = data.outer;
  Eigen::Vector3d x_in;
  const RegionStatus initial = initial_polytopes(lp, data, clock, out.stats, &x_in);
  if (initial != RegionStatus::kOk) return initial;
  // The cache is keyed by face slot and generation, which restart with every hull: forget
  // whatever an earlier call left in it.
  clock.start();
  for (int f = 0; f < inner.max_faces; ++f) data.support_face[f] = -1;
  if (by_volume)
    for (int f = 0; f < inner.max_faces; ++f) vol.cut_inner_gen[f] = 0;
  for (int f = 0; f < inner.face_slots_used; ++f)
    if (inner.faces[f].alive) scan_support(inner, outer, f, x_in, data);
  clock.stop(&out.stats.measure_us);

  const double tol = settings.tolerance_m;
  int iterations = 0;
  int local_count = 0;  // faces created by the last insertion (in data.int_scratch)
  RegionStatus result = RegionStatus::kOk;
  for (;;) {
    // Pick the face with the largest support function; accumulate the measure.
    clock.start();
    int best = -1, best_by_volume = -1;
    double best_s = 0.0, measure = 0.0;
    if (!largest_gap_face(inner, outer, x_in, by_volume, data, &best, &best_by_volume, &best_s,
                          &measure)) {
      return RegionStatus::kSolverFailure;
    }
    clock.stop(&out.stats.measure_us);
    out.stats.measure = measure;
    out.stats.max_support_gap_m = best_s;
    const bool done =
        settings.stop_on_measure ? measure <= settings.measure_tolerance_m3 : best_s <= tol;
    if (done || best < 0) break;
    if (by_volume && best_by_volume >= 0) {
      best = best_by_volume;
    } else if (settings.direction_rule == DirectionRule::kNewestFacesFirst && local_count > 0) {
      // Prefer the faces around the newest support point: the LP then starts next to its
      // optimum. The stopping rule is unchanged (the largest gap over all faces).
      const int local = newest_gap_face(inner, outer, data, local_count, tol);
      if (local >= 0) best = local;
    }
    if (iterations >= settings.max_iterations) {
      result = RegionStatus::kIterationLimit;
      break;
    }
    ++iterations;
    const Eigen::Vector3d d = inner.faces[best].normal;
    Eigen::Vector3d c;
    double h = 0.0;
    clock.start();
    const RegionStatus st = lp.support(data, d, &c, &h);
    clock.stop(&out.stats.solve_us);
    if (st != RegionStatus::kOk) return st;
    const int outer_hint = data.support_face[best];
    clock.start();
    const HullStatus hi = hull_add_point(inner, c, best);
    local_count = 0;
    if (hi == HullStatus::kOk) {
      for (int k = 0; k < inner.new_count; ++k)
        data.int_scratch[local_count++] = inner.new_faces[k];
    }
    if (hi != HullStatus::kOk && hi != HullStatus::kInside)
      return hi == HullStatus::kCapacityExceeded ? RegionStatus::kCapacityExceeded
                                                 : RegionStatus::kSolverFailure;
    add_support_plane(data, d, h);
    HullStatus ho = HullStatus::kInside;
    if (h - d.dot(x_in) > 0.0) ho = hull_add_point(outer, dual_point(d, h, x_in), outer_hint);
    clock.stop(&out.stats.update_us);
    if (ho != HullStatus::kOk && ho != HullStatus::kInside)
      return ho == HullStatus::kCapacityExceeded ? RegionStatus::kCapacityExceeded
                                                 : RegionStatus::kSolverFailure;
    if (hi == HullStatus::kInside && ho == HullStatus::kInside) {
      // Neither polytope moved: this face is a face of the region within the hulls' eps.
      data.support_value[best] = 0.0;
      if (by_volume) vol.cut_volume[best] = 0.0;
    }
    if (by_volume && ho == HullStatus::kOk) {
      clock.start();
      invalidate_cut_volumes(inner, outer, x_in, vol);
      clock.stop(&out.stats.measure_us);
    }
  }
  out.stats.iterations = iterations;
  const RegionStatus assembled = region_from_primal_hull(inner, sp.origin_m, data, out);
  if (assembled != RegionStatus::kOk) return assembled;
  report_face_gap(outer, x_in, sp.origin_m, out);
  return result;
}

}  // namespace balance::detail
