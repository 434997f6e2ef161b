// The region snapshot's outline (convex_hull_2d at kSnapshotHullTurnTolerance_m2) of a vertical
// prism's vertices: every corner appears twice (top and bottom) with x, y a few ulps apart, as
// the exact region computes them. Oracle: the polygon the corners were drawn from - exactly its
// corner count, each corner once, counter-clockwise - whatever the ulp jitter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "balance/convex_hull2.hpp"
#include "firmware/tick_record.hpp"

namespace {

double jitter_ulps(double x, int ulps) {
  const double toward = ulps > 0 ? INFINITY : -INFINITY;
  for (int i = 0; i < std::abs(ulps); ++i) x = std::nextafter(x, toward);
  return x;
}

TEST(SnapshotOutline, PrismTwinsAFewUlpsApartGiveEachCornerOnce) {
  std::mt19937 rng(14);
  std::uniform_int_distribution<int> corner_count(3, 11), ulps(-4, 4);
  std::uniform_real_distribution<double> radius(0.05, 0.3), phase(0.0, 1.0);
  int outlines_checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // Corners on an ellipse at angles at least 0.1 rad apart (no near-collinear real corner).
    const int k = corner_count(rng);
    const double rx = radius(rng), ry = radius(rng), cx = radius(rng) - 0.15;
    std::vector<double> angles;
    const double gap = 2.0 * std::numbers::pi / k;
    for (int c = 0; c < k; ++c) angles.push_back(gap * (c + 0.5 * phase(rng)));
    std::vector<Eigen::Vector2d> corners, points;
    for (double a : angles) corners.emplace_back(cx + rx * std::cos(a), ry * std::sin(a));
    for (const Eigen::Vector2d& c : corners)
      for (int twin = 0; twin < 2; ++twin)
        points.emplace_back(jitter_ulps(c.x(), ulps(rng)), jitter_ulps(c.y(), ulps(rng)));
    std::shuffle(points.begin(), points.end(), rng);
    std::vector<Eigen::Vector2d> out(points.size() + 1);
    const int n = balance::convex_hull_2d(points.data(), static_cast<int>(points.size()),
                                          out.data(), firmware::kSnapshotHullTurnTolerance_m2);
    ASSERT_EQ(n, k) << "trial " << trial;
    std::vector<bool> seen(corners.size(), false);
    double twice_area = 0.0;
    for (int i = 0; i < n; ++i) {
      int nearest = 0;
      for (int c = 1; c < k; ++c)
        if ((out[i] - corners[c]).norm() < (out[i] - corners[nearest]).norm()) nearest = c;
      EXPECT_LT((out[i] - corners[nearest]).norm(), 1e-15) << "trial " << trial;
      EXPECT_FALSE(seen[nearest]) << "trial " << trial << ": corner " << nearest << " twice";
      seen[nearest] = true;
      const Eigen::Vector2d& q = out[(i + 1) % n];
      twice_area += out[i].x() * q.y() - out[i].y() * q.x();
    }
    EXPECT_GT(twice_area, 0.0) << "trial " << trial << ": not counter-clockwise";
    ++outlines_checked;
  }
  EXPECT_EQ(outlines_checked, 2000);
}

}  // namespace
