#pragma once
// Shared by paper_table1 and paper_linearization: the acceleration set of the paper's Fig. 2,
// the volume of a region, medians and a wall-clock timer.
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

#include "balance/problem.hpp"
#include "balance/region.hpp"

namespace bench {

// The vertices of +-0.4 (x), +-0.3 (y), +-0.3 (z) m/s^2 (the paper's robust region, Fig. 2).
inline void set_paper_accelerations(balance::BalanceProblem& p) {
  p.com_accelerations_mps2.clear();
  for (int k = 0; k < 8; ++k)
    (void)p.com_accelerations_mps2.push_back(
        Eigen::Vector3d((k & 1) ? -0.4 : 0.4, (k & 2) ? -0.3 : 0.3, (k & 4) ? -0.3 : 0.3));
}

// Volume of a 3D region from its face loops (divergence theorem, fan triangulation), m^3.
inline double region_volume(const balance::Region& r) {
  if (r.dimension != 3 || r.face_start.size() < 2 || r.vertices.size() == 0) return 0.0;
  const Eigen::Vector3d o = r.vertices[0];
  double six_v = 0.0;
  for (int f = 0; f + 1 < r.face_start.size(); ++f) {
    const int b = r.face_start[f], e = r.face_start[f + 1];
    if (e - b < 3) continue;
    const Eigen::Vector3d a = r.vertices[r.face_indices[b]] - o;
    for (int k = b + 1; k + 1 < e; ++k)
      six_v +=
          a.dot((r.vertices[r.face_indices[k]] - o).cross(r.vertices[r.face_indices[k + 1]] - o));
  }
  return six_v / 6.0;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// CPU time of the calling thread (us): what a computation costs, whatever the machine's load
// (a preempted thread's clock stops).
inline double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

inline double now_us() {
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace bench
