#pragma once
// Helpers shared by the CAN protocol tests (test-only).
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "hal/can/can_frame.hpp"

namespace can_test {

// Expects the frame to carry exactly these payload bytes (a hand-written layout).
inline void expect_payload(const hal::can::CanFrame& frame, std::initializer_list<int> bytes) {
  ASSERT_EQ(frame.len, bytes.size());
  int i = 0;
  for (const int b : bytes) {
    EXPECT_EQ(frame.data[i], b) << "byte " << i;
    ++i;
  }
  for (int k = frame.len; k < hal::can::kMaxFdPayload; ++k) {
    EXPECT_EQ(frame.data[k], 0) << "unused byte " << k;
  }
}

inline hal::can::CanFrame frame_of(uint32_t id, uint8_t flags, std::initializer_list<int> bytes) {
  hal::can::CanFrame f;
  f.id = id;
  f.flags = flags;
  f.len = static_cast<uint8_t>(bytes.size());
  int i = 0;
  for (const int b : bytes) f.data[i++] = static_cast<uint8_t>(b);
  return f;
}

// Every single-bit corruption of `frame`: each payload bit, each of the 11 id bits, each flag
// bit except BRS, and lengths one step shorter / longer. Calls visit(corrupted) for each.
template <typename Visit>
void for_each_single_corruption(const hal::can::CanFrame& frame, Visit visit) {
  for (int bit = 0; bit < 8 * frame.len; ++bit) {
    hal::can::CanFrame f = frame;
    f.data[bit / 8] = static_cast<uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
    visit(f);
  }
  for (int bit = 0; bit < 11; ++bit) {
    hal::can::CanFrame f = frame;
    f.id ^= 1u << bit;
    visit(f);
  }
  for (int bit = 0; bit < 5; ++bit) {
    // The bit-rate switch changes the bit timing, not the data: decoders accept either.
    if ((1u << bit) == hal::can::CanFrame::kBrs) continue;
    hal::can::CanFrame f = frame;
    f.flags = static_cast<uint8_t>(f.flags ^ (1u << bit));
    visit(f);
  }
  for (const int delta : {-1, 1}) {
    hal::can::CanFrame f = frame;
    const int len = f.len + delta;
    if (len < 0 || len > hal::can::kMaxFdPayload) continue;
    f.len = static_cast<uint8_t>(len);
    visit(f);
  }
}

}  // namespace can_test
