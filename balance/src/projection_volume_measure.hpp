#pragma once
// The volume measure of the projection method (Audren et al., the method the paper compares
// against in its Table I): for each inner face H_i, the volume of the outer polytope that H_i
// cuts off, V_i = vol(Y_outer n {d_i . c >= b_i}); the next direction is the face with the largest
// V_i and the stopping measure is V(Y_outer) - V(Y_inner).
//
// The outer polytope is held as the dual hull of its support planes about an interior point
// x_in (projection_region.cpp): dual face g is the primal vertex x_in + N_g / o_g, dual vertex p
// is the primal facet a . c = h with a = p / |p| and h - a . x_in = 1 / |p|, and its ring of
// dual faces is the facet's polygon. A cut-off volume is found from the support vertex of H_i
// by a walk over the outer vertices beyond H_i (connected: the beyond set of a convex
// polytope's vertices is), summing over the outer facets they touch (1/3) x clipped area x
// height above H_i (the cap on H_i has height 0). No allocation: the scratch is created once.
#include <Eigen/Core>
#include <cstdint>

#include "balance/convex_hull3.hpp"

namespace balance::detail {

struct VolumeMeasureScratch {
  // Arrays in the BalanceData block (balance_data_create lays them out).
  double* cut_volume = nullptr;            // per inner face slot
  std::uint32_t* cut_inner_gen = nullptr;  // inner face generation of that value, 0: none
  std::uint32_t* face_mark = nullptr;      // per outer face slot
  std::uint32_t* point_mark = nullptr;     // per outer point
  std::uint32_t stamp = 0;
  int* queue = nullptr;                // outer face slots
  Eigen::Vector3d* polygon = nullptr;  // one facet's ring (max_faces)
  Eigen::Vector3d* clipped = nullptr;  // that ring clipped by a plane (max_faces + 1)
  int max_faces = 0;
  int max_points = 0;
};

// Volume of the outer polytope.
[[nodiscard]] double outer_polytope_volume(const ConvexHull3& outer, const Eigen::Vector3d& x_in,
                                           VolumeMeasureScratch& scratch);

// Volume of the outer polytope beyond the plane normal . c = offset (normal unit), found from
// start_face, the dual face of an outer vertex beyond the plane (the support vertex); 0 when
// start_face is not beyond it.
[[nodiscard]] double outer_cut_volume(const ConvexHull3& outer, const Eigen::Vector3d& x_in,
                                      const Eigen::Vector3d& normal, double offset, int start_face,
                                      VolumeMeasureScratch& scratch);

// After a successful hull_add_point on the outer dual hull: whether the part of the old outer
// polytope it removed reaches beyond the plane normal . c = offset (only then does that plane's
// cut-off volume change). The removed part's vertices are the removed outer vertices and the
// new ones.
[[nodiscard]] bool outer_change_reaches(const ConvexHull3& outer, const Eigen::Vector3d& x_in,
                                        const Eigen::Vector3d& normal, double offset);

}  // namespace balance::detail
