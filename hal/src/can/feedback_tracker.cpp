#include "hal/can/feedback_tracker.hpp"

#include <algorithm>

namespace hal::can {

namespace {
bool valid(int slot, int count) { return slot >= 0 && slot < count; }
std::size_t idx(int i) { return static_cast<std::size_t>(i); }
}  // namespace

const char* to_string(SlotResult result) {
  switch (result) {
    case SlotResult::kMissing:
      return "missing";
    case SlotResult::kFresh:
      return "fresh";
    case SlotResult::kLate:
      return "late";
    case SlotResult::kDuplicate:
      return "duplicate";
    case SlotResult::kOutOfRange:
      return "out of range";
    case SlotResult::kCorrupt:
      return "corrupt";
  }
  return "?";
}

SlotResult slot_result_for_decode_failure(ProtocolStatus status) {
  return status == ProtocolStatus::kOutOfRange ? SlotResult::kOutOfRange : SlotResult::kCorrupt;
}

void FeedbackTracker::reset(int slot_count) {
  slot_count_ = std::clamp(slot_count, 0, kMaxTrackedNodes);
  counters_ = FeedbackCounters{};
  begin_cycle(0);
}

void FeedbackTracker::begin_cycle(uint8_t counter) {
  counter_ = counter;
  answered_ = 0;
  results_.fill(SlotResult::kMissing);
  fresh_seen_.fill(false);
}

void FeedbackTracker::raise_to(int slot, SlotResult r) {
  SlotResult& cur = results_[idx(slot)];
  if (cur == SlotResult::kMissing) ++answered_;
  if (static_cast<uint8_t>(r) > static_cast<uint8_t>(cur)) cur = r;
}

bool FeedbackTracker::on_decoded(int slot, uint8_t counter) {
  if (!valid(slot, slot_count_)) return false;
  if (counter != counter_) {
    raise_to(slot, SlotResult::kLate);
    return false;
  }
  if (fresh_seen_[idx(slot)]) {
    raise_to(slot, SlotResult::kDuplicate);
    return false;
  }
  fresh_seen_[idx(slot)] = true;
  const bool first = results_[idx(slot)] == SlotResult::kMissing;
  raise_to(slot, SlotResult::kFresh);  // keeps an earlier problem
  return first;
}

void FeedbackTracker::on_decode_failure(int slot, ProtocolStatus status) {
  if (!valid(slot, slot_count_)) return;
  raise_to(slot, slot_result_for_decode_failure(status));
}

void FeedbackTracker::end_cycle() {
  ++counters_.cycles;
  for (int s = 0; s < slot_count_; ++s) {
    switch (results_[idx(s)]) {
      case SlotResult::kMissing:
        ++counters_.lost;
        break;
      case SlotResult::kFresh:
        ++counters_.fresh;
        break;
      case SlotResult::kLate:
        ++counters_.late;
        break;
      case SlotResult::kDuplicate:
        ++counters_.duplicate;
        break;
      case SlotResult::kOutOfRange:
        ++counters_.out_of_range;
        break;
      case SlotResult::kCorrupt:
        ++counters_.corrupt;
        break;
    }
  }
}

SlotResult FeedbackTracker::result(int slot) const {
  return valid(slot, slot_count_) ? results_[idx(slot)] : SlotResult::kMissing;
}

bool FeedbackTracker::all_fresh() const { return first_problem() < 0; }

int FeedbackTracker::first_problem() const {
  for (int s = 0; s < slot_count_; ++s) {
    if (results_[idx(s)] != SlotResult::kFresh) return s;
  }
  return -1;
}

}  // namespace hal::can
