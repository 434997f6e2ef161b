#pragma once
// Per-cycle freshness bookkeeping of the CAN master: which expected nodes answered SYNC(k) with
// exactly one TPDO1 carrying counter k. Pure (no socket, no clock), fixed capacity.
//
// Each slot (one expected node) ends a cycle with one result; when several events hit a slot
// the most severe wins (missing < fresh < late < duplicate < out of range < corrupt), so a
// fresh sample followed by a second one is a duplicate, and a late one followed by the right
// one stays late: neither is used.
#include <array>
#include <cstdint>

#include "hal/can/protocol_status.hpp"

namespace hal::can {

inline constexpr int kMaxTrackedNodes = 48;

enum class SlotResult : uint8_t {
  kMissing,     // nothing for this cycle (yet): feedback lost at the cycle's end
  kFresh,       // exactly one TPDO1 with counter k: use it
  kLate,        // a TPDO1 with another counter (an older cycle's): never used
  kDuplicate,   // a second TPDO1 with counter k
  kOutOfRange,  // decoded, but a value outside its range
  kCorrupt,     // does not decode
};
[[nodiscard]] const char* to_string(SlotResult result);

// Decoder status -> slot result (kOutOfRange stays, every other failure is corrupt).
[[nodiscard]] SlotResult slot_result_for_decode_failure(ProtocolStatus status);

struct FeedbackCounters {
  uint64_t cycles = 0;
  uint64_t fresh = 0;
  uint64_t lost = 0;
  uint64_t late = 0;
  uint64_t duplicate = 0;
  uint64_t out_of_range = 0;
  uint64_t corrupt = 0;
};

class FeedbackTracker {
 public:
  // slot_count expected nodes (clamped to 0..kMaxTrackedNodes); clears the counters.
  void reset(int slot_count);
  // Starts cycle `counter` (the SYNC counter): every slot kMissing.
  void begin_cycle(uint8_t counter);
  // A TPDO1 of `slot` decoded with `counter`. True when it is the cycle's fresh sample (the
  // caller keeps its data aside; a later duplicate makes the slot unusable).
  [[nodiscard]] bool on_decoded(int slot, uint8_t counter);
  // A TPDO1 of `slot` that failed to decode with `status`.
  void on_decode_failure(int slot, ProtocolStatus status);
  // Ends the cycle: adds each slot's result to the counters.
  void end_cycle();

  [[nodiscard]] uint8_t counter() const { return counter_; }
  [[nodiscard]] int slot_count() const { return slot_count_; }
  [[nodiscard]] SlotResult result(int slot) const;
  // Every slot answered (fresh or a problem): lock-step need not wait longer.
  [[nodiscard]] bool complete() const { return answered_ == slot_count_; }
  [[nodiscard]] bool all_fresh() const;
  // The first slot (in slot order) whose result is not kFresh; -1 when all are fresh.
  [[nodiscard]] int first_problem() const;
  [[nodiscard]] const FeedbackCounters& counters() const { return counters_; }

 private:
  void raise_to(int slot, SlotResult r);

  int slot_count_ = 0;
  int answered_ = 0;
  uint8_t counter_ = 0;
  std::array<SlotResult, kMaxTrackedNodes> results_{};
  std::array<bool, kMaxTrackedNodes> fresh_seen_{};  // a TPDO1 with counter k arrived
  FeedbackCounters counters_;
};

}  // namespace hal::can
