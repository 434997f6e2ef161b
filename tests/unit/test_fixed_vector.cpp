#include <gtest/gtest.h>

#include <vector>

#include "balance/fixed_vector.hpp"

namespace {

TEST(FixedVector, PushBackUntilFullThenRefuses) {
  balance::FixedVector<int, 3> v;
  EXPECT_TRUE(v.empty());
  EXPECT_TRUE(v.push_back(1));
  EXPECT_TRUE(v.push_back(2));
  EXPECT_TRUE(v.push_back(3));
  EXPECT_TRUE(v.full());
  EXPECT_FALSE(v.push_back(4));  // overflow is a value, not a crash
  ASSERT_EQ(v.size(), 3);
  EXPECT_EQ(v[0] + v[1] + v[2], 6);
  int sum = 0;
  for (int x : v) sum += x;
  EXPECT_EQ(sum, 6);
}

TEST(FixedVector, ResizeRejectsBeyondCapacity) {
  balance::FixedVector<double, 4> v;
  EXPECT_TRUE(v.resize(4));
  EXPECT_FALSE(v.resize(5));
  EXPECT_FALSE(v.resize(-1));
  EXPECT_EQ(v.size(), 4);
  v.pop_back();
  EXPECT_EQ(v.size(), 3);
  v.clear();
  v.pop_back();  // harmless on empty
  EXPECT_EQ(v.size(), 0);
}

// Oracle: std::vector::erase on the same sequence, for every index of every size up to the
// capacity, plus the out-of-range indices that must change nothing.
TEST(FixedVector, EraseKeepsOrderLikeStdVector) {
  constexpr int kCap = 5;
  for (int n = 0; n <= kCap; ++n) {
    for (int i = -1; i <= n; ++i) {
      balance::FixedVector<int, kCap> v;
      std::vector<int> oracle;
      for (int k = 0; k < n; ++k) {
        ASSERT_TRUE(v.push_back(10 * k + 1));
        oracle.push_back(10 * k + 1);
      }
      const bool in_range = i >= 0 && i < n;
      EXPECT_EQ(v.erase(i), in_range) << "n=" << n << " i=" << i;
      if (in_range) oracle.erase(oracle.begin() + i);
      ASSERT_EQ(v.size(), static_cast<int>(oracle.size()));
      for (int k = 0; k < v.size(); ++k) EXPECT_EQ(v[k], oracle[static_cast<std::size_t>(k)]);
    }
  }
}

}  // namespace
