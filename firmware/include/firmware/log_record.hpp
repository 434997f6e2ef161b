#pragma once
// What the 5 ms control loop logs: one fixed-size record per tick (LogRecord) and, now and then,
// a snapshot of the balance region's horizontal cross-section (RegionSnapshot). Both are POD
// (trivial, standard layout, fixed arrays, no strings) so the control thread can copy them into
// a LogRing without allocating; names of the indices (phases, FSM states, snapshot labels) go
// once into the CSV header (LogHeader in log_writer.hpp). SI units, world frame unless noted.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "firmware/contact_slots.hpp"

namespace firmware {

// Contact slots (contact_slots.hpp), in this order in every record and CSV.
inline constexpr int kLogContactSlots = kContactSlotCount;
// Short names used in the CSV column names ("rh_target_fn_N", ...).
inline constexpr const char* kContactSlotNames[kLogContactSlots] = {"rf", "lf", "rh", "lh"};

struct ContactLog {
  uint8_t active;                  // 1 while the contact is in the contact set
  double target_normal_force_N;    // admittance target along the contact normal
  double measured_normal_force_N;  // measured force projected on the contact normal
  double measured_force_N[3];      // measured contact force, world frame
  double qp_force_N[3];            // contact force chosen by the whole-body QP, world frame
  double position_m[3];            // surface frame origin, measured (encoders + estimate)
};

struct LogRecord {
  uint64_t tick;      // control tick index since activation
  double time_s;      // controller time at the start of the tick
  uint8_t phase;      // scenario phase index (names in the header)
  uint8_t fsm_state;  // FSM state index (names in the header)
  ContactLog contacts[kLogContactSlots];
  double com_m[3];                    // estimated CoM position
  double command_com_m[3];            // CoM of the command state (the one the planes bound)
  double com_velocity_mps[3];         // estimated CoM velocity
  double com_target_velocity_mps[3];  // CoM admittance task's target velocity
  // Balance region in use this tick (from the worker thread, or computed in the tick).
  uint16_t region_faces;
  uint16_t region_vertices;
  uint32_t region_sequence;  // increments each time a new region is adopted
  double region_margin_m;    // signed margin of the command CoM in the region, > 0 inside
  // Whole-body QP and controller outcome (the enums' underlying values).
  uint8_t qp_status;
  uint16_t qp_iterations;
  uint16_t qp_active_set;
  uint8_t controller_status;
  // The state estimator's status this tick (EstimatorStatus; not ok: the estimate was not
  // updated, or only partly, see state_estimator.hpp).
  uint8_t estimator_status;
  // Compute time of this tick's parts, microseconds (region: RegionUpdater::update, i.e.
  // building the contact set's problem and submitting / adopting the worker's region, plus the
  // computation itself when the region is computed in the tick: inline, auto).
  double estimate_us;
  double region_us;
  double qp_us;  // QP build + solve
  double total_us;
  uint8_t overrun;         // 1 when the tick missed its deadline
  uint8_t detected_fault;  // the latched input-monitor fault (MonitorFault), 0: none
  double box_x_m;          // box position x, simulator ground truth; NaN when unknown (hardware)
  double base_position_error_m;  // |estimated - true base position|; NaN when unknown
  double base_height_m;          // true base (BODY) height, simulator; NaN when unknown
  double foot_slip_m;            // largest true horizontal sole displacement so far; NaN unknown
};

// Polygons of more vertices are decimated (see set_polygon).
inline constexpr int kMaxSnapshotVertices = 256;

struct RegionSnapshot {
  uint64_t tick;
  double time_s;
  uint8_t label;  // why it was taken (index into the header's snapshot labels)
  uint32_t region_sequence;
  uint16_t vertex_count;
  double com_m[3];  // CoM at the snapshot (the polygon is the cross-section at com_m[2])
  // Normal-force bounds (min, max) per contact slot used for this region (both 0 if inactive).
  double force_bounds_N[kLogContactSlots][2];
  double vertices_xy_m[kMaxSnapshotVertices][2];  // counter-clockwise, first vertex_count used
};

static_assert(std::is_trivial_v<LogRecord> && std::is_standard_layout_v<LogRecord>);
static_assert(std::is_trivial_v<RegionSnapshot> && std::is_standard_layout_v<RegionSnapshot>);

// Zeroes a record and marks the ground-truth-only fields unknown (NaN).
inline void reset(LogRecord& r) {
  std::memset(&r, 0, sizeof(r));
  r.box_x_m = std::numeric_limits<double>::quiet_NaN();
  r.base_position_error_m = std::numeric_limits<double>::quiet_NaN();
  r.base_height_m = std::numeric_limits<double>::quiet_NaN();
  r.foot_slip_m = std::numeric_limits<double>::quiet_NaN();
}

inline void reset(RegionSnapshot& s) { std::memset(&s, 0, sizeof(s)); }

// Copies a polygon (anything with size() and p[i][0], p[i][1], e.g. FixedVector<Vector3d>)
// into the snapshot. More than kMaxSnapshotVertices vertices are decimated evenly (the plot
// is a picture, not the constraint). Returns the number of vertices stored.
template <class Points>
int set_polygon(RegionSnapshot& s, const Points& points) {
  const long n = static_cast<long>(points.size());
  const long kept = n < kMaxSnapshotVertices ? n : kMaxSnapshotVertices;
  for (long i = 0; i < kept; ++i) {
    const long src = kept == n ? i : (i * n) / kept;
    const auto& p = points[static_cast<int>(src)];
    s.vertices_xy_m[i][0] = static_cast<double>(p[0]);
    s.vertices_xy_m[i][1] = static_cast<double>(p[1]);
  }
  s.vertex_count = static_cast<uint16_t>(kept);
  return static_cast<int>(kept);
}

// When the loop should push a region snapshot: whenever the contact set changes and every
// every_n_ticks ticks while a contact's force bounds are ramping.
struct SnapshotScheduler {
  uint32_t every_n_ticks = 40;  // 0.2 s at 5 ms
  bool has_last = false;
  uint64_t last_tick = 0;

  [[nodiscard]] bool due(uint64_t tick, bool contact_set_changed, bool ramping) {
    const bool now =
        contact_set_changed || (ramping && (!has_last || tick - last_tick >= every_n_ticks));
    if (now) {
      has_last = true;
      last_tick = tick;
    }
    return now;
  }
};

}  // namespace firmware
