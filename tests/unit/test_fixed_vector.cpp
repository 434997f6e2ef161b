#include "balance/fixed_vector.hpp"

#include <gtest/gtest.h>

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

}  // namespace
