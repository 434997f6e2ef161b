// Records every distinct contact set (balance problem) the firmware loop submits to the region
// computation over one push-box run (scenario 2: sim backend, lock-step, the defaults of
// `hrp4-controller --scenario push-box`) into a contact-set file (contact_set_file.hpp) for
// paper_table1 and paper_linearization. The output is kept in the repository:
//   ninja -C build record_contact_sets &&
//   build/tests/bench/record_contact_sets tests/bench/data/push_box_contact_sets.bin
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "contact_set_file.hpp"
#include "firmware/backend_factory.hpp"
#include "firmware/control_loop.hpp"

namespace {

bool same_problem(const balance::BalanceProblem& a, const balance::BalanceProblem& b) {
  if (!bench::detail::same_header(a, b) || a.contacts.size() != b.contacts.size()) return false;
  for (int c = 0; c < a.contacts.size(); ++c)
    if (!bench::detail::same_contact(a.contacts[c], b.contacts[c])) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output.bin>\n", argv[0]);
    return 2;
  }
  firmware::LoopConfig config;
  auto robot = std::make_unique<firmware::RobotModel>();
  firmware::BackendInstance backend;
  firmware::ControlLoop loop;
  if (firmware::load_scenario("push-box", config.scenario).status !=
          firmware::ScenarioFileStatus::kOk ||
      firmware::load_robot_model(*robot) != firmware::LoopStatus::kOk ||
      firmware::make_backend(config, *robot, backend) != firmware::LoopStatus::kOk ||
      loop.configure(config, *robot, backend.ports()) != firmware::LoopStatus::kOk ||
      loop.activate() != firmware::LoopStatus::kOk) {
    std::fprintf(stderr, "the loop did not start\n");
    return 1;
  }
  std::vector<bench::RecordedSet> sets;
  uint64_t built_seen = 0, submitted = 0;
  int ticks = 0;
  auto capture = [&](uint32_t tick) {
    const firmware::RegionUpdater& updater = loop.step().region();
    if (updater.problems_built() == built_seen) return;
    submitted += updater.problems_built() - built_seen;
    built_seen = updater.problems_built();
    const balance::BalanceProblem& p = updater.last_problem();
    for (const bench::RecordedSet& s : sets)
      if (same_problem(s.problem, p)) return;
    sets.push_back(bench::RecordedSet{tick, p});
  };
  capture(0);
  firmware::LoopStatus st = firmware::LoopStatus::kOk;
  while (st == firmware::LoopStatus::kOk) {
    st = loop.tick();
    if (st == firmware::LoopStatus::kHalFault) break;
    ++ticks;
    capture(static_cast<uint32_t>(ticks));
  }
  const firmware::LoopSummary& s = loop.finish();
  std::map<int, int> by_points;
  for (const bench::RecordedSet& r : sets) by_points[r.problem.contacts.size()]++;
  std::printf("%d ticks (%s), %llu problems built, %zu distinct contact sets:", ticks,
              firmware::to_string(s.outcome), static_cast<unsigned long long>(submitted),
              sets.size());
  for (const auto& [points, n] : by_points) std::printf(" %d x %d points", n, points);
  std::printf("\n");
  if (s.outcome != firmware::LoopStatus::kDone) return 1;
  std::string message;
  if (!bench::write_contact_sets(argv[1], sets, &message)) {
    std::fprintf(stderr, "%s\n", message.c_str());
    return 1;
  }
  return 0;
}
