// The balance region of a robot standing on two rectangular feet on flat ground, computed
// with the installed hrp4_balance library, checked against what it must be: on flat ground
// with enough friction and no force limits the static CoM region is the convex hull of the
// contacts (a rectangle here), and its largest inscribed disc is centred between the feet
// with the rectangle's half-width as radius. Exit 0 when every check holds.
#include <cmath>
#include <cstdio>
#include <memory>

#include "balance/balance_region.hpp"
#include "balance/region_queries.hpp"

namespace {

int g_failures = 0;

void check(bool ok, const char* what, double got, double want) {
  std::printf("%-44s %12.6f (expected %.6f) %s\n", what, got, want, ok ? "ok" : "FAILED");
  if (!ok) ++g_failures;
}

bool near(double a, double b) { return std::abs(a - b) <= 1e-6; }

}  // namespace

int main() {
  constexpr double kHalfLength_m = 0.1125;  // sole 0.225 m x 0.125 m
  constexpr double kHalfWidth_m = 0.0625;
  constexpr double kFootY_m = 0.095;  // feet centres at y = +-0.095 m

  balance::BalanceProblem problem;
  problem.mass_kg = 39.0;
  for (const double y : {kFootY_m, -kFootY_m}) {
    const Eigen::Vector3d sole[4] = {{kHalfLength_m, y - kHalfWidth_m, 0.0},
                                     {kHalfLength_m, y + kHalfWidth_m, 0.0},
                                     {-kHalfLength_m, y + kHalfWidth_m, 0.0},
                                     {-kHalfLength_m, y - kHalfWidth_m, 0.0}};
    if (!balance::add_surface_contact(problem, sole, 4, Eigen::Vector3d::UnitZ(), 0.7, 0.0,
                                      balance::kInfinity)) {
      std::fprintf(stderr, "cannot add the sole\n");
      return 1;
    }
  }
  balance::set_com_box(problem, {-1.0, -1.0, 0.0}, {1.0, 1.0, 2.0});
  (void)problem.com_accelerations_mps2.push_back(Eigen::Vector3d::Zero());

  auto data = balance::make_balance_data();
  auto region = std::make_unique<balance::Region>();
  const balance::RegionStatus st = balance::compute_region(
      problem, balance::RegionMethod::kStaticPolygon, balance::RegionSettings{}, *data, *region);
  if (st != balance::RegionStatus::kOk) {
    std::fprintf(stderr, "compute_region: %s\n", balance::to_string(st));
    return 1;
  }

  double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9, area2 = 0.0;
  const int n = region->vertices.size();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& v = region->vertices[i];
    const Eigen::Vector3d& w = region->vertices[(i + 1) % n];
    x_lo = std::min(x_lo, v.x());
    x_hi = std::max(x_hi, v.x());
    y_lo = std::min(y_lo, v.y());
    y_hi = std::max(y_hi, v.y());
    area2 += v.x() * w.y() - w.x() * v.y();
  }
  const double y_out = kFootY_m + kHalfWidth_m;
  check(n == 4, "vertices", n, 4);
  check(near(x_lo, -kHalfLength_m) && near(x_hi, kHalfLength_m), "x extent (m)", x_hi - x_lo,
        2 * kHalfLength_m);
  check(near(y_lo, -y_out) && near(y_hi, y_out), "y extent (m)", y_hi - y_lo, 2 * y_out);
  check(near(std::abs(area2) / 2, 2 * kHalfLength_m * 2 * y_out), "area (m^2)", std::abs(area2) / 2,
        2 * kHalfLength_m * 2 * y_out);
  const double margin = balance::signed_margin_m(*region, Eigen::Vector3d::Zero());
  check(near(margin, kHalfLength_m), "margin between the feet (m)", margin, kHalfLength_m);
  balance::Ball ball;
  const bool centred =
      balance::chebyshev_center(*region, *data, &ball) == balance::RegionStatus::kOk &&
      near(ball.center_m.x(), 0.0);
  check(centred && near(ball.radius_m, kHalfLength_m), "Chebyshev radius (m)", ball.radius_m,
        kHalfLength_m);
  std::printf("%s\n", g_failures == 0 ? "all checks passed" : "checks FAILED");
  return g_failures == 0 ? 0 : 1;
}
