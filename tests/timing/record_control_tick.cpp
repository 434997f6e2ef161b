// Records the HAL stream of one push-box run of the firmware loop (sim backend, lock-step, the
// defaults of `hrp4-controller --scenario push-box` except the region, computed inline in the
// tick) for timing_control_tick: every reading the controller got, every command it wrote
// (recording_hal.hpp), and per tick "step.events" (contacts, force tasks, region sequence
// after the tick: where the replay counts). Run once; the output is kept in the repository:
//   record_control_tick tests/timing/data/push_box_hal.rec
#include <cstdio>
#include <memory>

#include "firmware/backend_factory.hpp"
#include "firmware/control_loop.hpp"
#include "firmware/scenario_file.hpp"
#include "recording_hal.hpp"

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
  config.region_mode = firmware::RegionMode::kInline;  // deterministic, no thread
  auto robot = std::make_unique<firmware::RobotModel>();
  firmware::BackendInstance backend;
  if (firmware::load_robot_model(*robot) != firmware::LoopStatus::kOk ||
      firmware::make_backend(config, *robot, backend) != firmware::LoopStatus::kOk) {
    std::fprintf(stderr, "no model or no simulation\n");
    return 1;
  }
  timing::RecordingHal recording(backend.sim->hal());
  const int ce = recording.writer().add_channel("step.events", 3);
  firmware::BackendPorts ports = backend.ports();
  ports.hal = &recording;
  auto loop = std::make_unique<firmware::ControlLoop>();
  if (loop->configure(config, *robot, ports) != firmware::LoopStatus::kOk ||
      loop->activate() != firmware::LoopStatus::kOk) {
    std::fprintf(stderr, "the loop did not start\n");
    return 1;
  }
  firmware::LoopStatus st = firmware::LoopStatus::kOk;
  int ticks = 0;
  while (st == firmware::LoopStatus::kOk) {
    st = loop->tick();
    if (st == firmware::LoopStatus::kHalFault) break;
    std::vector<double>& ev = recording.writer().values(ce);
    ev[0] = loop->input().contacts.size();
    ev[1] = loop->input().force_tasks.size();
    ev[2] = loop->step().region().sequence();
    ++ticks;
  }
  recording.finish();
  const firmware::LoopSummary& s = loop->finish();
  std::printf(
      "%d ticks (%s), %d QP failures, %d regions, %d refused reads, %d unpaired writes, "
      "%zu bytes\n",
      ticks, firmware::to_string(s.outcome), s.qp_failures,
      loop->step().region().stats().computations, recording.refused_reads(),
      recording.unpaired_writes(), recording.writer().body_bytes());
  if (s.outcome != firmware::LoopStatus::kDone || recording.unpaired_writes() != 0) return 1;
  return recording.writer().save(argv[1]) ? 0 : 1;
}
