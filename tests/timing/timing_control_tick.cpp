// Instruction counts of one whole control tick, firmware::ControlStep::run (read, estimator,
// scenario, contact forces and monitor, region, QP build and solve, write), over the HAL
// stream of a recorded push-box run (data/push_box_hal.rec, recorded by record_control_tick
// from the firmware loop on the simulation) served by ReplayHal: no physics behind it. The step
// runs as the loop runs it (same configuration, region inline: it is computed in the tick that
// needs it, no thread, so the counts are exact; lock-step), and every command it writes must be
// the recorded run's, bit for bit (the replay is faithful, or the recording is stale).
// Every tick is replayed. Counted are windows of kWindow consecutive ticks from every change of
// the contact set or of the force tasks (their first tick computes the new contact set's
// region) and a window every <period> ticks (argv[2]); the ticks between run uninstrumented
// (callgrind_count.hpp). The region is recomputed every 20 ticks while a force ramps, so the
// periodic windows of a ramp start with a recomputation too; the info lines say how many
// counted ticks computed a region.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "callgrind_count.hpp"
#include "firmware/control_step.hpp"
#include "firmware/robot_model.hpp"
#include "firmware/scenario_file.hpp"
#include "recording.hpp"
#include "replay_hal.hpp"

namespace {

constexpr int kSettleTicks = 20;  // the loop's (control_loop.cpp): inactive ticks before the run
constexpr int kWindow = 10;
constexpr const char* kRecording = TIMING_SOURCE_DIR "/data/push_box_hal.rec";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "control_tick") != 0) {
    std::fprintf(stderr, "usage: %s control_tick [period] [trace|-] [qp_changes_per_tick]\n",
                 argv[0]);
    return 2;
  }
  const char* label = argv[1];
  const int period = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
  const bool trace = argc > 3 && std::strcmp(argv[3], "trace") == 0;  // counted ticks on stderr
  // The per-tick QP budget: the recorder's (LoopConfig's default) unless given. Another budget
  // holds other ticks than the recorded run did, so its command check is reported, not enforced.
  const int recorded_budget = firmware::LoopConfig{}.qp_changes_per_tick;
  const int qp_changes_per_tick = argc > 4 ? std::max(0, std::atoi(argv[4])) : recorded_budget;
  timing::RecordingReader rec;
  timing::ReplayHal hal;
  if (!rec.open(kRecording) || !hal.open(rec)) {
    std::fprintf(stderr, "cannot read %s, or its layout is not this build's hal::Readings\n",
                 kRecording);
    return 1;
  }
  const int ce = rec.channel("step.events");
  if (ce < 0) return 1;
  // The recorder's configuration (record_control_tick.cpp).
  firmware::LoopConfig config;
  if (const firmware::ScenarioFileResult r = firmware::load_scenario("push-box", config.scenario);
      r.status != firmware::ScenarioFileStatus::kOk) {
    std::fprintf(stderr, "%s\n", r.message.c_str());
    return 2;
  }
  config.region_mode = firmware::RegionMode::kInline;
  config.qp_changes_per_tick = qp_changes_per_tick;
  auto robot = std::make_unique<firmware::RobotModel>();
  auto step = std::make_unique<firmware::ControlStep>();
  if (firmware::load_robot_model(*robot) != firmware::LoopStatus::kOk ||
      hal.configure(step->hal_config(robot->model, firmware::kPeriodNs)) != hal::HalStatus::kOk ||
      step->configure(robot->model, robot->surfaces, config) != firmware::LoopStatus::kOk ||
      step->settle(hal, kSettleTicks, firmware::kPeriodNs) != firmware::LoopStatus::kOk ||
      hal.activate() != hal::HalStatus::kOk || step->start() != firmware::LoopStatus::kOk) {
    std::fprintf(stderr, "the step did not start on the replayed stream\n");
    return 1;
  }
  int counted = 0, counted_regions = 0, hal_faults = 0, qp_failures = 0, qp_held = 0,
      max_iterations = 0;
  int contacts = -1, force_tasks = -1, window_left = 0;
  auto region_sequence = static_cast<double>(step->region().sequence());
  uint64_t tick = 0;
  for (; hal.prepare(); ++tick) {
    // What the recorded tick did (the state after it): where to count.
    const std::vector<double>& ev = rec.values(ce);
    const bool contact_event =
        static_cast<int>(ev[0]) != contacts || static_cast<int>(ev[1]) != force_tasks;
    const bool region_event = ev[2] != region_sequence;
    contacts = static_cast<int>(ev[0]);
    force_tasks = static_cast<int>(ev[1]);
    region_sequence = ev[2];
    if (contact_event || tick % static_cast<uint64_t>(period) == 0)
      window_left = period == 1 ? 1 : kWindow;
    const bool count_it = window_left > 0;
    timing::set_instrumented(count_it);
    const double time_s = static_cast<double>(tick) * firmware::kPeriodS;
    firmware::StepResult r;
    if (count_it) {
      --window_left;
      timing::count(label, [&] { r = step->run(hal, tick, time_s, true); });
      ++counted;
      if (region_event) ++counted_regions;
      if (trace)
        std::fprintf(stderr,
                     "counted tick %llu contacts %d force_tasks %d region %d qp_iterations %d "
                     "qp %d x %d eq %d in %d active status %d\n",
                     static_cast<unsigned long long>(tick), contacts, force_tasks,
                     region_event ? 1 : 0, step->output().qp_iterations,
                     step->output().qp_variables, step->output().qp_equalities,
                     step->output().qp_inequalities, step->output().qp_active_set,
                     static_cast<int>(r.controller));
    } else {
      r = step->run(hal, tick, time_s, true);
    }
    if (r.hal_fault) ++hal_faults;
    if (r.controller == wbc::ControllerStatus::kQpContinued)
      ++qp_held;
    else if (r.controller != wbc::ControllerStatus::kOk)
      ++qp_failures;
    max_iterations = std::max(max_iterations, step->output().qp_iterations);
    if (static_cast<double>(step->region().sequence()) != region_sequence) {
      std::fprintf(stderr, "tick %llu: region sequence %u, recorded %g\n",
                   static_cast<unsigned long long>(tick), step->region().sequence(),
                   region_sequence);
      return 1;
    }
  }
  timing::set_instrumented(false);
  const timing::ReplayCheck& check = hal.finish();
  timing::info(label, "ticks_recorded", rec.ticks());
  timing::info(label, "ticks_run", static_cast<double>(tick));
  timing::info(label, "ticks_counted", counted);
  timing::info(label, "ticks_counted_region_computed", counted_regions);
  timing::info(label, "regions_computed", step->region().stats().computations);
  timing::info(label, "qp_failures", qp_failures);
  timing::info(label, "qp_held_ticks", qp_held);
  timing::info(label, "qp_iterations_max", max_iterations);
  timing::info(label, "command_mismatches", check.mismatches);
  timing::info(label, "command_deviation_max_rad", check.max_position_deviation_rad);
  // Faithful replay: every tick's command is the recorded run's, bit for bit.
  if (hal_faults != 0 || (check.mismatches != 0 && qp_changes_per_tick == recorded_budget) ||
      check.writes + kSettleTicks != check.ticks) {
    std::fprintf(stderr,
                 "the replay left the recorded run: %d of %d commands differ (first at recorded "
                 "tick %d, largest difference %g rad), %d HAL faults; regenerate the recording "
                 "with record_control_tick (README.md)\n",
                 check.mismatches, check.writes, check.first_mismatch,
                 check.max_position_deviation_rad, hal_faults);
    return 1;
  }
  return 0;
}
