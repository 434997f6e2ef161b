#pragma once
// Incremental 3D convex hull (HPIPM-style: the caller owns the memory; hull_memsize() tells how
// much, hull_create() lays the workspace over it). Nothing here allocates or throws after
// hull_create().
//
// Uses in the balance-region algorithms:
//  * inner polytope: hull of support points, one point added per iteration;
//  * outer polytope by duality: a half-space n.x <= h (h > 0, interior point at the origin) is
//    the dual point n / h; a dual face with plane a.y = d (d > 0) is the primal vertex a / d;
//    a cutting plane is a new dual point; a redundant plane is a dual point returning kInside.
//
// Robustness model:
//  * Acceptance is decided with the tolerance eps (absolute, = relative_eps * extent of the
//    hull_init points, settable): a point is inserted only if it is farther than eps outside
//    some face plane and farther than eps from every vertex of the region it sees; otherwise
//    kInside and nothing changes.
//  * Once a point is accepted, WHICH faces it replaces is decided with exact (adaptive,
//    Shewchuk-style) orientation predicates on the stored coordinates. The hull is therefore
//    always the exact convex hull of the accepted points: exactly convex, the visible region a
//    disk, the horizon a simple loop, every face non-degenerate in exact arithmetic. Exactly
//    coplanar points make coplanar triangles (never visible from each other); hull_facets()
//    groups coplanar triangles (within eps) into planar facets.
//  * Face planes are computed from the two shortest edges, and in exact (expansion) arithmetic
//    for thin triangles, so even slivers carry an accurate supporting plane.
//  * The result does not depend on the hints. Exactness assumes coordinate products do not
//    underflow (coordinates 0 or larger than ~1e-90 in magnitude, i.e. never subnormal-tiny).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>

namespace balance {

enum class HullStatus : std::uint8_t {
  kOk,
  kInside,            // point not outside by more than eps (or within eps of a vertex): unchanged
  kDegenerate,        // input has no 3D extent (fewer than 4 points, or coplanar within eps)
  kCapacityExceeded,  // more points or faces than the workspace was created for: unchanged
  kInvalidInput,      // NaN / infinite coordinates, bad memory, bad arguments, hull not built
  kNumericalFailure,  // an invariant broke (should not happen; reported by hull_check too)
};
[[nodiscard]] const char* to_string(HullStatus status);

struct HullCapacity {
  int max_points = 0;  // points stored (all hull_init points + every accepted hull_add_point)
  int max_faces = 0;   // alive triangles; a hull of n vertices has 2n - 4, so 2 * max_points
};

struct HullFace {
  int v[3] = {-1, -1, -1};         // point indices, counter-clockwise seen from outside
  int neighbor[3] = {-1, -1, -1};  // face across edge (v[i], v[(i + 1) % 3])
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, outward
  double offset = 0.0;                               // normal.x = offset on the face
  bool alive = false;
  // Incremented each time a face is created in this slot, so (slot, generation) names one face
  // for the lifetime of the workspace (also across hull_reset / hull_init).
  std::uint32_t generation = 0;
};

struct ConvexHull3 {
  // Capacity.
  int max_points = 0;
  int max_faces = 0;

  // Tolerance: eps = relative_eps * extent, fixed by hull_init (hull_set_eps overrides it).
  double relative_eps = 1e-10;
  double extent = 0.0;  // bounding-box diagonal of the hull_init points
  double eps = 0.0;
  bool built = false;  // a 3D hull exists (hull_init succeeded)

  // Points: indices 0..count-1 are the hull_init input (same order, vertices or not), then
  // each point accepted by hull_add_point.
  Eigen::Vector3d* points = nullptr;  // max_points
  int point_count = 0;
  int* vertex_face = nullptr;  // max_points: an alive face using the point, -1 if not a vertex
  int vertex_count = 0;

  // Faces: slots [0, face_slots_used) have been used; dead slots are on the free list.
  HullFace* faces = nullptr;  // max_faces
  int face_slots_used = 0;
  int alive_face_count = 0;
  int* free_faces = nullptr;  // max_faces, a stack of dead slots
  int free_count = 0;

  // Result of the last successful insertion (hull_add_point kOk; also the last insertion of
  // hull_init). removed_face_data[i] is a copy of face removed_faces[i] as it was before the
  // insertion: new faces reuse the removed slots (their generation is incremented).
  int last_point = -1;
  int* removed_faces = nullptr;           // max_faces
  HullFace* removed_face_data = nullptr;  // max_faces
  int removed_count = 0;
  int* new_faces = nullptr;  // max_faces + 2, in horizon order (new_faces[k] is next to k +- 1)
  int new_count = 0;

  // Planar facets, written by hull_facets() and valid until the hull changes. Facet k is made
  // of the triangles facet_faces[facet_face_start[k] .. facet_face_start[k + 1]) and bounded by
  // the loop of point indices facet_loop[facet_loop_start[k] .. facet_loop_start[k + 1]),
  // counter-clockwise seen from outside. Its plane facet_normal[k].x = facet_offset[k] is the
  // area-weighted mean normal with the largest offset over the facet's vertices (a supporting
  // plane of the hull).
  int* facet_of_face = nullptr;  // max_faces: facet of each slot, -1 for dead slots
  int facet_count = 0;
  int* facet_face_start = nullptr;          // max_faces + 1
  int* facet_faces = nullptr;               // max_faces
  int* facet_loop_start = nullptr;          // max_faces + 1
  int* facet_loop = nullptr;                // 3 * max_faces
  Eigen::Vector3d* facet_normal = nullptr;  // max_faces
  double* facet_offset = nullptr;           // max_faces

  // Scratch.
  std::uint32_t* face_mark = nullptr;   // max_faces
  std::uint32_t* point_mark = nullptr;  // max_points
  std::uint32_t stamp = 0;
  int* queue = nullptr;          // 3 * max_faces + 3 (BFS, facet growth)
  int* horizon_face = nullptr;   // max_faces + 2: visible face owning horizon edge k
  int* horizon_edge = nullptr;   // max_faces + 2: edge index in that face
  int* horizon_order = nullptr;  // max_faces + 2: horizon edges in loop order
  int horizon_count = 0;
  int* point_link = nullptr;    // max_points: horizon / boundary edge starting at a point
  int* point_degree = nullptr;  // max_points: boundary edges at a point (facets), face counts
  double* face_key = nullptr;   // max_faces: sort key (facet seeds by area)
  // hull_init conflict lists: each pending point is linked to one face it sees exactly.
  int* conflict_face = nullptr;    // max_points: that face, -1 if inside the current hull
  int* conflict_next = nullptr;    // max_points: next pending point of the same face
  int* conflict_head = nullptr;    // max_faces: first pending point of each face, -1 if none
  int* conflict_gather = nullptr;  // max_points: pending points of the removed faces
};

// Bytes of caller memory needed for a hull of this capacity (alignment included).
[[nodiscard]] std::size_t hull_memsize(const HullCapacity& capacity);
// Lays a hull over memory (at least hull_memsize() bytes, any alignment). The hull is empty.
[[nodiscard]] HullStatus hull_create(const HullCapacity& capacity, void* memory, std::size_t bytes,
                                     ConvexHull3* hull);
// Forgets all points and faces (keeps the memory and relative_eps).
void hull_reset(ConvexHull3& hull);

// Stores points[0..count) (indices kept), builds the initial tetrahedron from 4 well-spread
// points (min along the widest bounding-box axis, farthest from it, farthest from that line,
// farthest from that plane; ties to the lowest index) and inserts the other points in order,
// with the same acceptance rule as hull_add_point (conflict lists find the visible faces, so the
// cost is about O(n log n) instead of a scan of all faces per point).
// eps = relative_eps * bounding-box diagonal. kDegenerate if count < 4 or all points lie within
// eps of a line or plane. On any error the hull is left empty.
[[nodiscard]] HullStatus hull_init(ConvexHull3& hull, const Eigen::Vector3d* points, int count,
                                   double relative_eps = 1e-10);

// Adds one point. hint_face: a face slot likely visible from p, or -1; when it is not visible
// (signed distance <= eps) the face of largest signed distance is found by a scan of all faces.
// Cost: O(visible faces + horizon) with a visible hint, plus O(faces) for the scan (so a point
// that turns out kInside always costs a scan). kInside (nothing changes) if no face plane has p
// farther than eps outside, or p is within eps of a vertex of the region it sees.
// kCapacityExceeded (nothing changes) if p would be inserted but points or faces are full.
// kOk: p is stored at index point_count - 1 (also written to *index if given), removed_faces /
// new_faces describe the change.
[[nodiscard]] HullStatus hull_add_point(ConvexHull3& hull, const Eigen::Vector3d& p, int hint_face,
                                        int* index = nullptr);

// Sets the absolute tolerance (e.g. when later points have a different scale than the first).
void hull_set_eps(ConvexHull3& hull, double eps);

// Signed distance of p to a face plane (positive outside).
[[nodiscard]] double hull_face_distance(const ConvexHull3& hull, int face,
                                        const Eigen::Vector3d& p);
[[nodiscard]] bool hull_is_vertex(const ConvexHull3& hull, int point);

// Groups adjacent triangles into planar facets (results in the hull's facet_* arrays, see
// above). A triangle joins a facet grown from the largest remaining triangle (the seed) if its
// three vertices are within eps of the seed's plane and its normal is within angle_tolerance
// (radians) of the seed's normal; triangles thinner than eps join on the distance test alone
// (their normal means nothing at that resolution). Facets are kept simply connected (their
// boundary is one simple loop). drop_collinear: boundary points within eps of the segment
// between their kept neighbours are removed from the loop (they stay vertices of the hull).
[[nodiscard]] HullStatus hull_facets(ConvexHull3& hull, double angle_tolerance = 1e-6,
                                     bool drop_collinear = true);

[[nodiscard]] double hull_volume(const ConvexHull3& hull);
[[nodiscard]] double face_area(const ConvexHull3& hull, int face);

// Debug validation (tests): face/neighbor links reciprocal, every vertex star a single cycle,
// connected, Euler V - E + F = 2, vertex_face consistent, unit normals, exact local convexity
// at every edge (hence convex), and if check_points every stored point inside or on every face
// within 2 eps (accepted points within rounding). kOk or kNumericalFailure. O(faces) without
// check_points, O(points * faces) with. Uses the hull's scratch arrays (restored on return).
[[nodiscard]] HullStatus hull_check(const ConvexHull3& hull, bool check_points = true);

}  // namespace balance
