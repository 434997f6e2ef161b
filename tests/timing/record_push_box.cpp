// Records the whole-body controller's inputs over one push-box run of the firmware loop (sim
// backend, lock-step, the default configuration of `hrp4-controller --scenario push-box`) into
// a recording (recording.hpp) for timing_wbc. Run once; the output is kept in the repository:
//   record_push_box tests/timing/data/push_box_update.rec
#include <cstdio>
#include <memory>
#include <vector>

#include "controller_input_codec.hpp"
#include "firmware/backend_factory.hpp"
#include "firmware/control_loop.hpp"
#include "firmware/scenario_file.hpp"
#include "recording.hpp"

namespace {

constexpr auto kInput = [](wbc::ControllerInput& o, auto&& f) { timing::visit_input(o, f); };
constexpr auto kRegion = [](balance::Region& o, auto&& f) { timing::visit_region(o, f); };

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output.rec>\n", argv[0]);
    return 2;
  }
  firmware::LoopConfig config;
  if (const firmware::ScenarioFileResult r = firmware::load_scenario("push-box", config.scenario);
      r.status != firmware::ScenarioFileStatus::kOk) {
    std::fprintf(stderr, "%s\n", r.message.c_str());
    return 2;
  }
  auto robot = std::make_unique<firmware::RobotModel>();
  firmware::BackendInstance backend;
  firmware::ControlLoop loop;
  if (firmware::load_robot_model(*robot) != firmware::LoopStatus::kOk ||
      firmware::make_backend(config, *robot, backend) != firmware::LoopStatus::kOk ||
      loop.configure(config, *robot, backend.ports()) != firmware::LoopStatus::kOk ||
      loop.activate() != firmware::LoopStatus::kOk) {
    std::fprintf(stderr, "the loop did not start\n");
    return 1;
  }
  auto input = std::make_unique<wbc::ControllerInput>();
  auto region = std::make_unique<balance::Region>();
  timing::RecordingWriter w;
  const int ci = w.add_channel("wbc.input", timing::flat_length(*input, kInput));
  const int cr = w.add_channel("wbc.region", timing::flat_length(*region, kRegion));
  const int ca = w.add_channel("wbc.restart_admittance", 1);
  const int cc = w.add_channel("wbc.check", 1);
  wbc::Configuration q = loop.input().q;  // the command state the next update() starts from
  wbc::VectorV v = loop.input().v;
  std::vector<int> force_frames;  // contact frames that had a force task
  int force_tasks = 0, ticks = 0, max_halfspaces = 0;
  firmware::LoopStatus st = firmware::LoopStatus::kOk;
  while (st == firmware::LoopStatus::kOk) {
    st = loop.tick();
    if (st == firmware::LoopStatus::kHalFault) break;
    // After the tick only the command state moved on: the input update() saw is today's tasks
    // with the previous command state.
    *input = loop.input();
    input->q = q;
    input->v = v;
    timing::to_flat(*input, kInput, w.values(ci));
    const balance::Region* r = loop.region_in_use();
    if (r != nullptr && r->halfspaces.size() > timing::kRecordedHalfspaces) {
      std::fprintf(stderr, "region of %d half-spaces: raise kRecordedHalfspaces\n",
                   r->halfspaces.size());
      return 1;
    }
    if (r != nullptr) {
      *region = *r;
      max_halfspaces = std::max(max_halfspaces, r->halfspaces.size());
    } else {
      region->status = balance::RegionStatus::kEmpty;
      region->halfspaces.clear();
    }
    timing::to_flat(*region, kRegion, w.values(cr));
    bool restart = false;
    if (input->force_tasks.size() > force_tasks)
      for (int i = force_tasks; i < input->force_tasks.size(); ++i) {
        const int frame = input->contacts[input->force_tasks[i].contact].frame;
        for (const int f : force_frames) restart = restart || f == frame;
        force_frames.push_back(frame);
      }
    force_tasks = input->force_tasks.size();
    w.values(ca)[0] = restart ? 1.0 : 0.0;
    const wbc::ControllerOutput& out = loop.output();
    w.values(cc)[0] = out.q_next.joint_positions.sum();
    w.end_tick();
    ++ticks;
    q = loop.input().q;
    v = loop.input().v;
    // The replay feeds back q_next / v_next: record the difference from that.
    input->q = out.q_next;
    input->v = out.v_next;
    timing::to_flat(*input, kInput, w.baseline(ci));
  }
  const firmware::LoopSummary& s = loop.finish();
  std::printf("%d ticks (%s), %d QP failures, regions up to %d half-spaces, %zu bytes\n", ticks,
              firmware::to_string(s.outcome), s.qp_failures, max_halfspaces, w.body_bytes());
  if (s.outcome != firmware::LoopStatus::kDone) return 1;
  return w.save(argv[1]) ? 0 : 1;
}
