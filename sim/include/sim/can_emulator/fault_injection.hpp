#pragma once
// Fault injection of the joint-driver emulator (for the master's tests): what happens to the
// nodes' cyclic TPDO1 frames (drop / duplicate / corrupt / delay to the next cycle, for one node
// or all, at a seeded random rate or at one cycle), killed nodes (silent from a cycle on),
// drive faults raised at a cycle, and a bus flooded with high-priority frames. Deterministic:
// a seeded splitmix64 generator, one draw per (rate rule, matching frame). No allocation.
#include <array>
#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "hal/can/frame_queue.hpp"

namespace sim::canemu {

enum class FrameFault : uint8_t { kDrop, kDuplicate, kCorrupt, kDelay };
[[nodiscard]] const char* to_string(FrameFault fault);

inline constexpr int kAnyBus = -1;
inline constexpr int kAnyNode = -1;

// Applies to the TPDO1 frames of `node_id` on `bus` (kAny*: every one): at `at_cycle` (>= 1)
// every matching frame of that cycle; with at_cycle == 0 each matching frame with probability
// `rate`.
struct FrameFaultRule {
  FrameFault kind = FrameFault::kDrop;
  int bus = kAnyBus;
  int node_id = kAnyNode;
  double rate = 0.0;
  int64_t at_cycle = 0;
};

// A node event at a cycle (>= 1): kill (the node sends nothing from that cycle on), or a drive
// fault with EMCY `code`.
struct NodeEvent {
  int bus = 0;
  int node_id = 1;
  int64_t at_cycle = 1;
  uint16_t code = 0x1000;
};

// `frames_per_cycle` classic frames of id `id` (high priority: low id) on `bus`, sent after the
// cycle's TPDO1s, from `from_cycle` on for `cycles` cycles (0: forever).
struct FloodRule {
  int bus = 0;
  int frames_per_cycle = 50;
  int64_t from_cycle = 1;
  int64_t cycles = 0;
  uint32_t id = 0x001;
};

inline constexpr int kMaxFrameRules = 16;
inline constexpr int kMaxNodeEvents = 16;
inline constexpr int kMaxFloods = 4;

struct FaultPlan {
  uint64_t seed = 1;
  std::array<FrameFaultRule, kMaxFrameRules> frame_rules{};
  int frame_rule_count = 0;
  std::array<NodeEvent, kMaxNodeEvents> kills{};
  int kill_count = 0;
  std::array<NodeEvent, kMaxNodeEvents> drive_faults{};
  int drive_fault_count = 0;
  std::array<FloodRule, kMaxFloods> floods{};
  int flood_count = 0;
};

// Command-line forms (false on a syntax error or a full plan):
//   frame rule: KIND:BUS:NODE@CYCLE or KIND:BUS:NODE%RATE, KIND drop|duplicate|corrupt|delay,
//               BUS / NODE a number or '*' (node ids decimal or 0x..), e.g. "drop:0:3@100",
//               "corrupt:*:*%0.01"
//   kill:       BUS:NODE@CYCLE
//   drive fault: BUS:NODE@CYCLE[:CODE] (CODE hex, default 0x1000)
//   flood:      BUS:FRAMES_PER_CYCLE@CYCLE[+CYCLES]
[[nodiscard]] bool parse_frame_rule(const char* text, FaultPlan& plan);
[[nodiscard]] bool parse_kill(const char* text, FaultPlan& plan);
[[nodiscard]] bool parse_drive_fault(const char* text, FaultPlan& plan);
[[nodiscard]] bool parse_flood(const char* text, FaultPlan& plan);

struct FaultStats {
  int64_t dropped = 0;
  int64_t duplicated = 0;
  int64_t corrupted = 0;
  int64_t delayed = 0;
  int64_t flood_frames = 0;
};

// Corrupts a TPDO1 so that every conforming decoder refuses it: drives get an undefined mode
// display (byte 3), sensor nodes a non-zero reserved byte (byte 2).
void corrupt_tpdo(hal::can::CanFrame& frame);

class FaultInjector {
 public:
  void configure(const FaultPlan& plan);
  // One TPDO1 of (bus, node_id) at `cycle`: pushed to `out` as is, twice, corrupted, not at
  // all, or held for release_delayed() of the next cycle.
  void emit(int bus, int node_id, int64_t cycle, const hal::can::CanFrame& frame,
            hal::can::FrameQueue& out);
  // The frames held back in the previous cycle, first thing in this cycle's output.
  void release_delayed(int bus, hal::can::FrameQueue& out);
  void flood(int bus, int64_t cycle, hal::can::FrameQueue& out);
  [[nodiscard]] const FaultPlan& plan() const { return plan_; }
  [[nodiscard]] const FaultStats& stats() const { return stats_; }

 private:
  [[nodiscard]] double uniform();
  FaultPlan plan_;
  uint64_t rng_state_ = 1;
  FaultStats stats_;
  std::array<hal::can::StaticFrameQueue<32>, 4> delayed_;
};

}  // namespace sim::canemu
