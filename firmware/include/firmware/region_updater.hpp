#pragma once
// The balance region the controller uses, kept up to date from the contact set: computed in the
// tick (RegionMode::kInline), on a balance::RegionWorker thread (kWorker), or in the tick when
// the declared worst case of its contact set fits LoopConfig::region_inline_budget_instructions
// and on the worker otherwise (kAuto; region_inline_bound.hpp). Auto: a worker region submitted
// before a newer one was computed in the tick is discarded when it arrives.
//
// Due: when the contact set changes, and every `every_ticks` ticks while a force bound ramps or
// a contact moves. Worker: at most one submission in flight, adopted exactly `latency_ticks`
// after it was submitted, so that a run does not depend on the thread's timing; a request while
// one is pending is submitted when that one is adopted. When the adopted one is not ready the
// updater waits for it (up to 2 s) if it may block, otherwise it keeps the previous region and
// counts a late one. A hand whose bound ramps out enters the problem with the bound of
// ScenarioState::hand_region_bound_N (ahead of the ramp); at 0 it leaves the problem.
// configure() allocates; start() and update() do not.
#include <cstdint>
#include <memory>

#include "balance/balance_region.hpp"
#include "balance/region_worker.hpp"
#include "firmware/loop_config.hpp"
#include "firmware/scenario.hpp"
#include "wbc/balance_problem.hpp"
#include "wbc/controller.hpp"

namespace firmware {

struct RegionStats {
  int computations = 0;         // regions computed (inline) or adopted (worker)
  int inline_computations = 0;  // of them computed in the tick
  int superseded = 0;           // auto: worker regions discarded (a newer one computed inline)
  int late = 0;                 // worker, never blocking: ticks a due region was not ready
  double compute_max_us = 0.0;  // inline: the longest computation in the tick
};

class RegionUpdater {
 public:
  RegionUpdater();
  ~RegionUpdater();
  RegionUpdater(const RegionUpdater&) = delete;
  RegionUpdater& operator=(const RegionUpdater&) = delete;

  [[nodiscard]] bool configure(const LoopConfig& config);
  // Activation: the first region into input.region (worker: submitted and waited for).
  [[nodiscard]] bool start(const wbc::Model& model, const ScenarioState& scenario,
                           wbc::Data& kinematics, wbc::ControllerInput& input);
  // One tick at `tick`: counts the ticks since the last recomputation, recomputes or submits
  // when due, adopts a finished worker region, and sets input.region (nullptr: none valid).
  // False when the problem could not be built or the inline computation failed.
  [[nodiscard]] bool update(const wbc::Model& model, const ScenarioState& scenario,
                            const ScenarioEvents& events, uint64_t tick, bool may_block,
                            wbc::Data& kinematics, wbc::ControllerInput& input);
  void stop();

  [[nodiscard]] uint32_t sequence() const { return sequence_; }  // +1 per region adopted
  // Age of the region in use after the last update(), in ticks: 0 when it was built from the
  // contact set of the newest due tick (a contact added or removed, or a ramp step due),
  // otherwise the ticks the QP has used an older one since that due tick, counting it (worker:
  // 1 .. latency_ticks while a region is in flight).
  [[nodiscard]] uint64_t age_ticks() const { return age_ticks_; }
  [[nodiscard]] const RegionStats& stats() const { return stats_; }
  // The newest problem built for the region (submitted to the worker or computed inline) and
  // how many were built so far: a recorder reads the contact sets the loop submits from these.
  [[nodiscard]] const balance::BalanceProblem& last_problem() const { return *problem_; }
  [[nodiscard]] uint64_t problems_built() const { return problems_built_; }

 private:
  [[nodiscard]] bool update_now(const wbc::Model& model, const ScenarioState& scenario, bool due,
                                uint64_t tick, bool may_block, wbc::Data& kinematics,
                                wbc::ControllerInput& input);
  // update_now() without the age bookkeeping.
  [[nodiscard]] bool update_region(const wbc::Model& model, const ScenarioState& scenario, bool due,
                                   uint64_t tick, bool may_block, wbc::Data& kinematics,
                                   wbc::ControllerInput& input);
  [[nodiscard]] bool compute_inline(const wbc::Model& model, const ScenarioState& scenario,
                                    uint64_t tick, wbc::Data& kinematics,
                                    wbc::ControllerInput& input);
  // Inline computation of the problem just built (no build).
  [[nodiscard]] bool compute_built(uint64_t tick, wbc::ControllerInput& input);
  // Auto: the declared worst case of the problem just built fits the inline budget.
  [[nodiscard]] bool fits_inline() const;
  void submit_built(uint64_t due_tick);
  [[nodiscard]] bool build_problem(const wbc::Model& model, const ScenarioState& scenario,
                                   wbc::Data& kinematics, const wbc::ControllerInput& input);
  [[nodiscard]] bool submit(const wbc::Model& model, const ScenarioState& scenario,
                            uint64_t due_tick, wbc::Data& kinematics,
                            const wbc::ControllerInput& input);
  // Worker: adopts the pending submission when its tick has come (false: build failure).
  [[nodiscard]] bool adopt_pending(const wbc::Model& model, const ScenarioState& scenario,
                                   uint64_t tick, bool may_block, wbc::Data& kinematics,
                                   const wbc::ControllerInput& input);

  double tolerance_m_ = 1e-3;
  int every_ticks_ = 20;
  int latency_ticks_ = 4;
  bool auto_ = false;
  int64_t inline_budget_ = 0;
  std::unique_ptr<balance::BalanceProblem> problem_;
  std::unique_ptr<balance::Region> region_;  // inline mode
  balance::BalanceDataPtr data_;
  std::unique_ptr<balance::RegionWorker> worker_;  // worker mode
  wbc::BalanceProblemSettings problem_settings_;
  int ticks_since_ = 0;
  uint32_t sequence_ = 0;
  bool pending_ = false, deferred_ = false;  // worker: a submission in flight / one asked for
  uint64_t pending_sequence_ = 0, pending_due_tick_ = 0, submissions_ = 0;
  uint64_t problems_built_ = 0;
  // Region age: the tick of the newest due request, the tick whose contact set the pending
  // submission and the region in use were built from.
  uint64_t last_due_tick_ = 0, pending_built_tick_ = 0, in_use_built_tick_ = 0, age_ticks_ = 0;
  const balance::Region* worker_region_ = nullptr;  // in use (worker and auto modes)
  RegionStats stats_;
};

}  // namespace firmware
