// LogRing: SPSC order and completeness across two threads, drops counted when full, push never
// waits for the consumer, no allocation in push/pop. Oracle: a std::deque model of a bounded
// FIFO, and payloads that carry redundant copies of their sequence number (torn copies show).
#include <gtest/gtest.h>

#include <alloc_counter.hpp>
#include <atomic>
#include <cstdint>
#include <deque>
#include <random>
#include <thread>
#include <vector>

#include "firmware/log_record.hpp"
#include "firmware/log_ring.hpp"

namespace {

struct Item {
  uint64_t seq;
  uint64_t mixed;     // seq * odd constant
  uint64_t inverted;  // ~seq
  double value;       // seq as a double
  char pad[32];       // a few cache-line-straddling bytes
};

Item make_item(uint64_t seq) {
  Item it{};
  it.seq = seq;
  it.mixed = seq * 0x9E3779B97F4A7C15ull;
  it.inverted = ~seq;
  it.value = static_cast<double>(seq);
  for (int k = 0; k < 32; ++k) it.pad[k] = static_cast<char>(seq + static_cast<uint64_t>(k));
  return it;
}

bool consistent(const Item& it) {
  if (it.mixed != it.seq * 0x9E3779B97F4A7C15ull || it.inverted != ~it.seq ||
      it.value != static_cast<double>(it.seq)) {
    return false;
  }
  for (int k = 0; k < 32; ++k) {
    if (it.pad[k] != static_cast<char>(it.seq + static_cast<uint64_t>(k))) return false;
  }
  return true;
}

TEST(LogRing, FillsToCapacityThenDropsAndCounts) {
  firmware::LogRing<Item, 8> ring;
  for (uint64_t k = 0; k < 8; ++k) EXPECT_TRUE(ring.push(make_item(k)));
  EXPECT_EQ(ring.size(), 8u);
  for (uint64_t k = 0; k < 5; ++k) EXPECT_FALSE(ring.push(make_item(100 + k)));
  EXPECT_EQ(ring.dropped(), 5u);
  EXPECT_EQ(ring.pushed(), 8u);
  Item out{};
  for (uint64_t k = 0; k < 8; ++k) {
    ASSERT_TRUE(ring.pop(out));
    EXPECT_EQ(out.seq, k);  // the dropped ones never overwrote the queued ones
    EXPECT_TRUE(consistent(out));
  }
  EXPECT_FALSE(ring.pop(out));
  EXPECT_TRUE(ring.empty());
  EXPECT_TRUE(ring.push(make_item(8)));  // room again after popping
  EXPECT_EQ(ring.dropped(), 5u);
}

// Random single-threaded push/pop sequences against a bounded deque: same accept/reject
// decisions, same values, same drop count, through many wrap-arounds.
TEST(LogRing, MatchesBoundedFifoModelOnRandomSequences) {
  std::mt19937_64 rng(20240611);
  for (int trial = 0; trial < 50; ++trial) {
    firmware::LogRing<Item, 16> ring;
    std::deque<uint64_t> model;
    uint64_t next = 0, model_drops = 0;
    const double push_bias = 0.3 + 0.4 * static_cast<double>(trial % 5) / 4.0;
    std::bernoulli_distribution do_push(push_bias);
    for (int step = 0; step < 5000; ++step) {
      if (do_push(rng)) {
        const bool accepted = ring.push(make_item(next));
        const bool model_accepts = model.size() < 16;
        ASSERT_EQ(accepted, model_accepts) << "trial " << trial << " step " << step;
        if (model_accepts) {
          model.push_back(next);
        } else {
          ++model_drops;
        }
        ++next;
      } else {
        Item out{};
        const bool got = ring.pop(out);
        ASSERT_EQ(got, !model.empty());
        if (got) {
          ASSERT_EQ(out.seq, model.front());
          ASSERT_TRUE(consistent(out));
          model.pop_front();
        }
      }
      ASSERT_EQ(ring.size(), model.size());
    }
    EXPECT_EQ(ring.dropped(), model_drops);
  }
}

// Producer retries when full (the test's choice), so nothing may be lost: 1e6 items arrive
// complete, in order, untorn; the ring's drop count equals the producer's failed attempts.
TEST(LogRing, TwoThreadsMillionItemsInOrderWithoutLoss) {
  constexpr uint64_t kCount = 1000000;
  static firmware::LogRing<Item, 1024> ring;
  ring.reset();
  uint64_t failed_pushes = 0;
  std::thread producer([&] {
    for (uint64_t k = 0; k < kCount; ++k) {
      while (!ring.push(make_item(k))) {
        ++failed_pushes;
        std::this_thread::yield();
      }
    }
  });
  uint64_t expected = 0, torn = 0, out_of_order = 0;
  Item out{};
  while (expected < kCount) {
    if (!ring.pop(out)) {
      std::this_thread::yield();
      continue;
    }
    if (!consistent(out)) ++torn;
    if (out.seq != expected) ++out_of_order;
    expected = out.seq + 1;
  }
  producer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(expected, kCount);
  EXPECT_FALSE(ring.pop(out));
  EXPECT_EQ(ring.pushed(), kCount);
  EXPECT_EQ(ring.dropped(), failed_pushes);
}

// A consumer that is much slower than the producer: the producer never waits (it finishes its
// 1e6 pushes while the consumer is still sleeping), every push is either queued or counted as
// dropped, and the consumer sees exactly the accepted items, in order.
TEST(LogRing, SlowConsumerNeverBlocksProducerAndDropsAreCounted) {
  constexpr uint64_t kCount = 1000000;
  static firmware::LogRing<Item, 256> ring;
  ring.reset();
  static std::vector<uint8_t> accepted(kCount, 0);
  std::atomic<bool> producer_done{false};
  uint64_t accepted_count = 0;
  std::thread producer([&] {
    for (uint64_t k = 0; k < kCount; ++k) {
      accepted[k] = ring.push(make_item(k)) ? 1 : 0;
      accepted_count += accepted[k];
    }
    producer_done.store(true, std::memory_order_release);
  });
  std::vector<uint64_t> received;
  received.reserve(kCount);
  Item out{};
  bool consumer_saw_done_while_behind = false;
  for (;;) {
    const bool done = producer_done.load(std::memory_order_acquire);
    int popped = 0;
    while (popped < 16 && ring.pop(out)) {  // small bites, then a sleep: slow on purpose
      ASSERT_TRUE(consistent(out));
      received.push_back(out.seq);
      ++popped;
    }
    if (done && popped > 0 && received.size() < kCount / 2) consumer_saw_done_while_behind = true;
    if (done && popped == 0) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  producer.join();
  EXPECT_EQ(received.size(), accepted_count);
  EXPECT_EQ(ring.dropped() + accepted_count, kCount);
  EXPECT_GT(ring.dropped(), 0u);
  // Exactly the accepted ones, in order.
  std::size_t r = 0;
  bool match = true;
  for (uint64_t k = 0; k < kCount && match; ++k) {
    if (accepted[k] == 0) continue;
    match = r < received.size() && received[r] == k;
    ++r;
  }
  EXPECT_TRUE(match);
  // The producer was not paced by the consumer: it finished while the consumer had taken only
  // a small part of the stream.
  EXPECT_TRUE(consumer_saw_done_while_behind);
}

TEST(LogRing, PushAndPopDoNotAllocate) {
  static firmware::LogRing<firmware::LogRecord, 64> ring;
  ring.reset();
  firmware::LogRecord rec;
  firmware::reset(rec);
  firmware::LogRecord out;
  balance::test::AllocationGuard guard;
  for (uint64_t k = 0; k < 10000; ++k) {
    rec.tick = k;
    (void)ring.push(rec);  // most of these find the ring full
    if (k % 3 == 0) (void)ring.pop(out);
  }
  const std::size_t n = guard.count();
  guard.release();
  EXPECT_EQ(n, 0u) << guard.report();
  EXPECT_GT(ring.dropped(), 0u);
}

TEST(LogRing, SnapshotSchedulerFiresOnContactChangeAndEveryNTicksWhileRamping) {
  firmware::SnapshotScheduler s;
  s.every_n_ticks = 10;
  std::vector<uint64_t> fired;
  for (uint64_t tick = 0; tick < 100; ++tick) {
    const bool change = tick == 5 || tick == 70;
    const bool ramping = tick >= 5 && tick < 40;
    if (s.due(tick, change, ramping)) fired.push_back(tick);
  }
  const std::vector<uint64_t> expected = {5, 15, 25, 35, 70};
  EXPECT_EQ(fired, expected);
}

TEST(LogRing, SetPolygonKeepsSmallPolygonsAndDecimatesLargeOnesInOrder) {
  firmware::RegionSnapshot s;
  firmware::reset(s);
  std::vector<std::array<double, 2>> small(7), large(1000);
  for (int k = 0; k < 7; ++k) small[k] = {double(k), -double(k)};
  EXPECT_EQ(firmware::set_polygon(s, small), 7);
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(s.vertices_xy_m[k][0], double(k));
    EXPECT_EQ(s.vertices_xy_m[k][1], -double(k));
  }
  for (int k = 0; k < 1000; ++k) large[k] = {double(k), 0.5 * k};
  EXPECT_EQ(firmware::set_polygon(s, large), firmware::kMaxSnapshotVertices);
  EXPECT_EQ(s.vertex_count, firmware::kMaxSnapshotVertices);
  EXPECT_EQ(s.vertices_xy_m[0][0], 0.0);
  for (int k = 1; k < firmware::kMaxSnapshotVertices; ++k) {
    EXPECT_GT(s.vertices_xy_m[k][0], s.vertices_xy_m[k - 1][0]);    // input order kept
    EXPECT_EQ(s.vertices_xy_m[k][1], 0.5 * s.vertices_xy_m[k][0]);  // input points only
  }
}

}  // namespace
