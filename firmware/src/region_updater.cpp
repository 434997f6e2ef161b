#include "firmware/region_updater.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "firmware/contact_slots.hpp"
#include "firmware/region_inline_bound.hpp"
#include "firmware/stopwatch.hpp"

namespace firmware {

const char* to_string(RegionMode mode) {
  switch (mode) {
    case RegionMode::kWorker:
      return "worker";
    case RegionMode::kInline:
      return "inline";
    case RegionMode::kAuto:
      return "auto";
  }
  return "unknown";
}

RegionUpdater::RegionUpdater() = default;
RegionUpdater::~RegionUpdater() { stop(); }

bool RegionUpdater::configure(const LoopConfig& config) {
  tolerance_m_ = config.region_tolerance_m;
  every_ticks_ = config.region_every_ticks;
  latency_ticks_ = config.region_latency_ticks;
  auto_ = config.region_mode == RegionMode::kAuto;
  inline_budget_ = config.region_inline_budget_instructions;
  problem_ = std::make_unique<balance::BalanceProblem>();
  region_ = std::make_unique<balance::Region>();
  data_ = balance::make_balance_data();
  if (!data_) return false;
  if (config.region_mode != RegionMode::kInline) {
    worker_ = std::make_unique<balance::RegionWorker>();
    balance::RegionSettings rs;
    rs.tolerance_m = tolerance_m_;
    if (!worker_->start(balance::RegionMethod::kExact, rs)) return false;
  }
  return true;
}

void RegionUpdater::stop() {
  if (worker_) worker_->stop();
}

bool RegionUpdater::start(const wbc::Model& model, const ScenarioState& scenario,
                          wbc::Data& kinematics, wbc::ControllerInput& input) {
  if (!worker_) return update_now(model, scenario, true, 0, true, kinematics, input);
  pending_ = deferred_ = false;
  if (auto_) {
    if (!build_problem(model, scenario, kinematics, input)) return false;
    if (fits_inline()) {
      if (!compute_built(0, input)) return false;
      worker_region_ = input.region;
      return update_now(model, scenario, false, 0, true, kinematics, input);
    }
  }
  return submit(model, scenario, 0, kinematics, input) &&
         update_now(model, scenario, false, 0, true, kinematics, input) &&
         worker_region_ != nullptr;
}

bool RegionUpdater::update(const wbc::Model& model, const ScenarioState& scenario,
                           const ScenarioEvents& events, uint64_t tick, bool may_block,
                           wbc::Data& kinematics, wbc::ControllerInput& input) {
  ++ticks_since_;
  const bool due = events.contact_set_changed || (events.ramping && ticks_since_ >= every_ticks_);
  return update_now(model, scenario, due, tick, may_block, kinematics, input);
}

bool RegionUpdater::build_problem(const wbc::Model& model, const ScenarioState& scenario,
                                  wbc::Data& kinematics, const wbc::ControllerInput& input) {
  if (wbc::forward_kinematics(model, kinematics, input.q, input.v) != wbc::DynamicsStatus::kOk)
    return false;
  problem_->com_accelerations_mps2.clear();
  // A contact ramping out counts with its bound a little ahead of the ramp (the region is
  // used until the next one arrives, while the bound keeps falling).
  balance::FixedVector<wbc::ContactConstraint, wbc::kMaxContacts> kept;
  for (int c = 0; c < input.contacts.size(); ++c) {
    (void)kept.push_back(input.contacts[c]);
    const int slot = slot_of_frame(scenario.surface_frames, input.contacts[c].frame);
    if (slot < 0 || !is_hand_slot(static_cast<std::size_t>(slot))) continue;
    const std::size_t hand = hand_of_slot(static_cast<std::size_t>(slot));
    wbc::ContactConstraint& k = kept[kept.size() - 1];
    k.max_normal_force_N = std::min(k.max_normal_force_N, scenario.hand_region_bound_N[hand]);
    if (k.max_normal_force_N <= k.min_normal_force_N + 1e-9) kept.pop_back();
  }
  const bool built = wbc::make_balance_problem(model, kinematics, kept.data(), kept.size(),
                                               problem_settings_, *problem_);
  if (built) ++problems_built_;
  return built;
}

bool RegionUpdater::fits_inline() const {
  const int64_t bound = region_inline_bound(problem_->contacts.size(),
                                            problem_->com_accelerations_mps2.size(), tolerance_m_);
  return bound > 0 && bound <= inline_budget_;
}

bool RegionUpdater::submit(const wbc::Model& model, const ScenarioState& scenario,
                           uint64_t due_tick, wbc::Data& kinematics,
                           const wbc::ControllerInput& input) {
  if (!build_problem(model, scenario, kinematics, input)) return false;
  submit_built(due_tick);
  return true;
}

void RegionUpdater::submit_built(uint64_t due_tick) {
  worker_->submit(*problem_);
  pending_ = true;
  pending_sequence_ = ++submissions_;
  pending_due_tick_ = due_tick;
  // Built now: latency_ticks_ before its due tick (activation: due at once, at tick 0).
  const auto latency = static_cast<uint64_t>(latency_ticks_);
  pending_built_tick_ = due_tick >= latency ? due_tick - latency : 0;
}

bool RegionUpdater::compute_inline(const wbc::Model& model, const ScenarioState& scenario,
                                   uint64_t tick, wbc::Data& kinematics,
                                   wbc::ControllerInput& input) {
  ticks_since_ = 0;
  if (!build_problem(model, scenario, kinematics, input)) return false;
  return compute_built(tick, input);
}

bool RegionUpdater::compute_built(uint64_t tick, wbc::ControllerInput& input) {
  in_use_built_tick_ = tick;
  balance::RegionSettings rs;
  rs.tolerance_m = tolerance_m_;
  const auto t0 = SteadyClock::now();
  const balance::RegionStatus st =
      balance::compute_region(*problem_, balance::RegionMethod::kExact, rs, *data_, *region_);
  const double us = us_since(t0);
  ++stats_.computations;
  ++stats_.inline_computations;
  stats_.compute_max_us = std::max(stats_.compute_max_us, us);
  input.region = st == balance::RegionStatus::kOk ? region_.get() : nullptr;
  ++sequence_;
  return st == balance::RegionStatus::kOk;
}

bool RegionUpdater::adopt_pending(const wbc::Model& model, const ScenarioState& scenario,
                                  uint64_t tick, bool may_block, wbc::Data& kinematics,
                                  const wbc::ControllerInput& input) {
  const balance::Region* r = worker_->acquire_latest();
  // Blocking allowed (lock-step): wait for it (up to 2 s). Otherwise (paced to the wall clock)
  // never block the tick: keep the previous region and look again next tick.
  for (int k = 0; may_block && k < 100000 && worker_->latest_sequence() < pending_sequence_; ++k) {
    std::this_thread::sleep_for(std::chrono::microseconds(20));
    r = worker_->acquire_latest();
  }
  if (r == nullptr || worker_->latest_sequence() < pending_sequence_) {
    ++stats_.late;
    return true;
  }
  pending_ = false;
  ++stats_.computations;
  // Auto: a region computed in the tick since this one was submitted is newer: keep it.
  if (pending_built_tick_ < in_use_built_tick_) {
    ++stats_.superseded;
  } else {
    worker_region_ = r->status == balance::RegionStatus::kOk ? r : nullptr;
    in_use_built_tick_ = pending_built_tick_;
    ++sequence_;
  }
  if (!deferred_) return true;
  deferred_ = false;
  return submit(model, scenario, tick + static_cast<uint64_t>(latency_ticks_), kinematics, input);
}

bool RegionUpdater::update_now(const wbc::Model& model, const ScenarioState& scenario, bool due,
                               uint64_t tick, bool may_block, wbc::Data& kinematics,
                               wbc::ControllerInput& input) {
  if (due) last_due_tick_ = tick;
  const bool ok = update_region(model, scenario, due, tick, may_block, kinematics, input);
  // Stale at the due tick itself already: that tick's QP uses the older region.
  age_ticks_ = in_use_built_tick_ >= last_due_tick_ ? 0 : tick - last_due_tick_ + 1;
  return ok;
}

bool RegionUpdater::update_region(const wbc::Model& model, const ScenarioState& scenario, bool due,
                                  uint64_t tick, bool may_block, wbc::Data& kinematics,
                                  wbc::ControllerInput& input) {
  if (!worker_) return !due || compute_inline(model, scenario, tick, kinematics, input);
  if (due && auto_) {
    ticks_since_ = 0;
    if (!build_problem(model, scenario, kinematics, input)) return false;
    if (fits_inline()) {
      const bool ok = compute_built(tick, input);
      worker_region_ = input.region;
      deferred_ = false;  // this contact set is newer than the one asked for
      if (!ok) return false;
    } else if (pending_) {
      deferred_ = true;
    } else {
      submit_built(tick + static_cast<uint64_t>(latency_ticks_));
    }
  } else if (due) {
    ticks_since_ = 0;
    if (pending_) {
      deferred_ = true;
    } else if (!submit(model, scenario, tick + static_cast<uint64_t>(latency_ticks_), kinematics,
                       input)) {
      return false;
    }
  }
  if (pending_ && tick >= pending_due_tick_ &&
      !adopt_pending(model, scenario, tick, may_block, kinematics, input))
    return false;
  input.region = worker_region_;
  return true;
}

}  // namespace firmware
