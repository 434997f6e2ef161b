// Instruction counts of the whole-body controller's update() over a recorded push-box run
// (data/push_box_update.rec, recorded by record_push_box from the firmware loop). The replay
// feeds back its own command state (q_next, v_next), as the loop does, and takes everything
// else (tasks, contacts, measured forces, region) from the recording; it checks that it follows
// the recorded run (sum of the joint commands) and reports the largest deviation.
// Every tick is replayed. Counted are windows of kWindow consecutive ticks: one starting at
// every change of the contact set or of the force tasks (the ticks after a change are the
// QP's hardest: new rows, a cold active set) and one every <period> ticks (argv[2]) over the
// whole run, so that every phase is sampled; the ticks between run uninstrumented
// (callgrind_count.hpp). period 1 counts every tick (about 3 times the CPU: 32 s against 10 s).
// The replay runs update() as the firmware does: warm-started, with its per-tick budget of
// active-set changes (kFirmwareBudget). wbc_update counts those calls. The two others count,
// on each counted tick, a copy of that tick's update() (same input, a copy of the controller's
// state) whose QP starts from the equality-only working set, while the replay goes on with the
// real update(), uncounted, so that it follows the recorded run:
// - wbc_update_cold: solved to the optimum, without the budget (the most changes a tick of
//   this run can need);
// - wbc_update_capped: with the budget, so that every tick whose cold solve needs more changes
//   stops at it (kQpContinued): the capped tick's worst case.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "callgrind_count.hpp"
#include "controller_input_codec.hpp"
#include "hrp4/hrp4.hpp"
#include "recording.hpp"

namespace {

constexpr auto kInput = [](wbc::ControllerInput& o, auto&& f) { timing::visit_input(o, f); };
constexpr auto kRegion = [](balance::Region& o, auto&& f) { timing::visit_region(o, f); };
// firmware::LoopConfig::qp_changes_per_tick's default: the recorded run's.
constexpr int kFirmwareBudget = 4;

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 ||
      (std::strcmp(argv[1], "wbc_update") != 0 && std::strcmp(argv[1], "wbc_update_cold") != 0 &&
       std::strcmp(argv[1], "wbc_update_capped") != 0)) {
    std::fprintf(stderr, "usage: %s wbc_update|wbc_update_cold|wbc_update_capped [period]\n",
                 argv[0]);
    return 2;
  }
  const char* label = argv[1];
  const bool capped = std::strcmp(label, "wbc_update_capped") == 0;
  const bool on_copy = capped || std::strcmp(label, "wbc_update_cold") == 0;
  const int period = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
  const bool trace = argc > 3 && std::strcmp(argv[3], "trace") == 0;  // counted ticks on stderr
  constexpr int kWindow = 10;
  timing::RecordingReader rec;
  if (!rec.open(TIMING_SOURCE_DIR "/data/push_box_update.rec")) {
    std::fprintf(stderr, "cannot read %s\n", TIMING_SOURCE_DIR "/data/push_box_update.rec");
    return 1;
  }
  const int ci = rec.channel("wbc.input"), cr = rec.channel("wbc.region");
  const int ca = rec.channel("wbc.restart_admittance"), cc = rec.channel("wbc.check");
  auto model = std::make_unique<wbc::Model>();
  wbc::SurfaceSet surfaces;
  auto data = wbc::make_controller_data();
  auto input = std::make_unique<wbc::ControllerInput>();
  auto output = std::make_unique<wbc::ControllerOutput>();
  auto region = std::make_unique<balance::Region>();
  wbc::ControllerSettings settings;
  settings.dt_s = 0.005;  // the firmware's tick
  settings.max_active_set_changes_per_tick = kFirmwareBudget;
  wbc::ControllerSettings copy_settings = settings;  // the counted copy's
  copy_settings.qp.warm_start = false;
  copy_settings.max_active_set_changes_per_tick = capped ? kFirmwareBudget : 0;
  auto copy_data = wbc::make_controller_data();
  auto copy_output = std::make_unique<wbc::ControllerOutput>();
  if (!copy_data) return 1;
  if (ci < 0 || cr < 0 || ca < 0 || cc < 0 ||
      hrp4::load_hrp4(*model, surfaces) != hrp4::LoadStatus::kOk ||
      wbc::init_controller(*model, settings, *data) != wbc::ControllerStatus::kOk)
    return 1;
  if (static_cast<std::size_t>(timing::flat_length(*input, kInput)) != rec.values(ci).size() ||
      static_cast<std::size_t>(timing::flat_length(*region, kRegion)) != rec.values(cr).size()) {
    std::fprintf(stderr, "the recording's layout is not this build's ControllerInput\n");
    return 1;
  }
  wbc::init_input(*model, *input);
  std::vector<std::vector<int>> changed(rec.channel_count());
  double max_deviation = 0.0;
  int failures = 0, held = 0, counted = 0, counted_at_budget = 0, max_iterations = 0,
      max_active = 0, max_rows = 0;
  int contacts = -1, force_tasks = -1, window_left = 0;
  for (uint32_t t = 0; t < rec.ticks(); ++t) {
    if (!rec.next_tick(changed.data())) return 1;
    timing::from_flat(*input, kInput, rec.values(ci));
    timing::from_flat(*region, kRegion, rec.values(cr));
    input->region = region->status == balance::RegionStatus::kOk ? region.get() : nullptr;
    if (rec.values(ca)[0] != 0.0)
      for (int i = 0; i < input->force_tasks.size(); ++i)
        data->admittance_contact_frame[static_cast<std::size_t>(i)] = -1;
    if (t == 0) {
      // The loop's start solve (wbc::prime_working_set, as ControlStep::start does): the first tick
      // warm-starts from the working set of an uncapped solve, as in the recorded run.
      wbc::prime_working_set(*model, settings, *data, *input, *output);
    }
    const bool event =
        input->contacts.size() != contacts || input->force_tasks.size() != force_tasks;
    contacts = input->contacts.size();
    force_tasks = input->force_tasks.size();
    if (event || t % static_cast<uint32_t>(period) == 0) window_left = period == 1 ? 1 : kWindow;
    timing::set_instrumented(window_left > 0);
    wbc::ControllerStatus st = wbc::ControllerStatus::kOk;
    if (window_left > 0 && on_copy) {
      --window_left;
      *copy_data = *data;  // this tick's state, uncounted
      wbc::ControllerStatus copy_status = wbc::ControllerStatus::kOk;
      timing::count(label, [&] {
        copy_status = wbc::update(*model, copy_settings, *copy_data, *input, *copy_output);
      });
      ++counted;
      if (copy_status == wbc::ControllerStatus::kQpContinued) ++counted_at_budget;
      if (trace)
        std::fprintf(stderr, "counted tick %u contacts %d force_tasks %d qp_iterations %d %s\n", t,
                     input->contacts.size(), input->force_tasks.size(), copy_output->qp_iterations,
                     wbc::to_string(copy_status));
      max_iterations = std::max(max_iterations, copy_output->qp_iterations);
      max_active = std::max(max_active, copy_output->qp_active_set);
      max_rows = std::max(max_rows, copy_output->qp_equalities + copy_output->qp_inequalities);
      st = wbc::update(*model, settings, *data, *input, *output);
    } else if (window_left > 0) {
      --window_left;
      timing::count(label, [&] { st = wbc::update(*model, settings, *data, *input, *output); });
      ++counted;
      if (trace)
        std::fprintf(stderr,
                     "counted tick %u contacts %d force_tasks %d qp_iterations %d rows %d\n", t,
                     input->contacts.size(), input->force_tasks.size(), output->qp_iterations,
                     output->qp_equalities + output->qp_inequalities);
      max_iterations = std::max(max_iterations, output->qp_iterations);
      max_active = std::max(max_active, output->qp_active_set);
      max_rows = std::max(max_rows, output->qp_equalities + output->qp_inequalities);
    } else {
      st = wbc::update(*model, settings, *data, *input, *output);
    }
    if (st == wbc::ControllerStatus::kQpContinued) {
      ++held;
      // The loop's command on a held tick (wbc::continue_command, as ControlStep::solve does): on
      // at the last command's velocity.
      wbc::continue_command(*model, settings.dt_s, *input, *output);
    } else if (st != wbc::ControllerStatus::kOk) {
      ++failures;
    }
    max_deviation =
        std::max(max_deviation, std::abs(output->q_next.joint_positions.sum() - rec.values(cc)[0]));
    // The command state moves on (as the loop does): the recording stores the difference.
    if (st == wbc::ControllerStatus::kOk || st == wbc::ControllerStatus::kQpContinued) {
      input->q = output->q_next;
      input->v = output->v_next;
    } else {
      input->v.setZero();
    }
    timing::to_flat(*input, kInput, rec.values(ci));
  }
  timing::info(label, "ticks", rec.ticks());
  timing::info(label, "ticks_counted", counted);
  timing::info(label, "qp_failures", failures);
  timing::info(label, "qp_held_ticks", held);
  if (capped) timing::info(label, "ticks_counted_at_budget", counted_at_budget);
  timing::info(label, "qp_iterations_max", max_iterations);
  timing::info(label, "qp_active_set_max", max_active);
  timing::info(label, "qp_rows_max", max_rows);
  timing::info(label, "replay_deviation_rad", max_deviation);
  // The replay must follow the recorded run: a larger deviation means the recording no longer
  // describes what update() is fed (regenerate it with record_push_box).
  if (max_deviation > 1e-3) {
    std::fprintf(stderr, "the replay left the recorded run (sum of joint commands off by %g rad)\n",
                 max_deviation);
    return 1;
  }
  return 0;
}
