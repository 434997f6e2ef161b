#pragma once
// A hal::RobotHal that serves a recorded stream of readings (recording_hal.hpp: "hal.readings",
// "hal.commands", "hal.wrote"), one recorded tick per read(), with no physics behind it, and
// checks that the controller writes, after each reading, the command recorded there, bit for
// bit (test-only). prepare() decodes the next tick before the controller's step, so that a
// counted step pays for its read() and write() only what a backend's handover costs (a copy of
// hal::Readings, a copy of hal::Commands); read() prepares by itself when it was not done. The
// written command is compared with the recording at the next prepare() or at finish().
#include <cmath>
#include <cstring>
#include <vector>

#include "hal/robot_hal.hpp"
#include "hal_codec.hpp"
#include "recording.hpp"

namespace timing {

struct ReplayCheck {
  int ticks = 0;            // recorded ticks served
  int writes = 0;           // commands written
  int mismatches = 0;       // ticks whose written command is not the recorded one, bit for bit
  int first_mismatch = -1;  // the first of them (recorded tick index)
  double max_position_deviation_rad = 0.0;
};

class ReplayHal final : public hal::RobotHal {
 public:
  // False when the recording lacks the channels or their layout is not this build's.
  [[nodiscard]] bool open(RecordingReader& rec) {
    rec_ = &rec;
    readings_ = rec.channel("hal.readings");
    commands_ = rec.channel("hal.commands");
    wrote_ = rec.channel("hal.wrote");
    hal::Readings r;
    hal::Commands c;
    if (readings_ < 0 || commands_ < 0 || wrote_ < 0 ||
        rec.values(readings_).size() != flat_length(r, kReadings) ||
        rec.values(commands_).size() != flat_length(c, kCommands))
      return false;
    scratch_.assign(rec.values(commands_).size(), 0.0);
    return true;
  }

  hal::HalStatus configure(const hal::HalConfig& config) override {
    if (state_ != hal::LifecycleState::kUnconfigured) return hal::HalStatus::kWrongState;
    joint_count_ = config.joint_count;
    state_ = hal::LifecycleState::kInactive;
    return hal::HalStatus::kOk;
  }
  hal::HalStatus activate() override {
    if (state_ != hal::LifecycleState::kInactive) return hal::HalStatus::kWrongState;
    state_ = hal::LifecycleState::kActive;
    return hal::HalStatus::kOk;
  }
  hal::HalStatus read(hal::Readings& readings) override {
    if (state_ != hal::LifecycleState::kInactive && state_ != hal::LifecycleState::kActive)
      return hal::HalStatus::kWrongState;
    if (!prepared_ && !prepare()) {
      state_ = hal::LifecycleState::kFault;  // the stream is over
      fault_ = {hal::Device::kBackend, -1, hal::FaultReason::kFeedbackLost, now_ns_, 0};
      return hal::HalStatus::kFault;
    }
    readings = next_;
    now_ns_ = next_.time_ns;
    prepared_ = false;
    served_ = true;
    return hal::HalStatus::kOk;
  }
  hal::HalStatus write(const hal::Commands& commands) override {
    if (state_ != hal::LifecycleState::kActive) return hal::HalStatus::kWrongState;
    if (commands.count != joint_count_) return hal::HalStatus::kBadCommand;
    written_ = commands;
    ++writes_this_tick_;
    return hal::HalStatus::kOk;
  }
  hal::HalStatus wait_for_tick(int64_t) override {  // no physics: time is the recording's
    return state_ == hal::LifecycleState::kFault ? hal::HalStatus::kFault : hal::HalStatus::kOk;
  }
  hal::HalStatus deactivate() override {
    if (state_ == hal::LifecycleState::kActive || state_ == hal::LifecycleState::kFault)
      state_ = hal::LifecycleState::kInactive;
    return hal::HalStatus::kOk;
  }
  hal::HalStatus clear_fault() override { return hal::HalStatus::kOk; }
  void finalize() override { state_ = hal::LifecycleState::kFinalized; }
  [[nodiscard]] hal::LifecycleState state() const override { return state_; }
  [[nodiscard]] hal::Fault fault() const override { return fault_; }
  [[nodiscard]] int64_t now_ns() const override { return now_ns_; }

  // Checks the tick served last, then decodes the next one (false: the recording is over).
  [[nodiscard]] bool prepare() {
    if (prepared_) return true;
    check_served_tick();
    if (ticks_left() == 0 || !rec_->next_tick()) return false;
    from_flat(next_, kReadings, rec_->values(readings_));
    ++check_.ticks;
    prepared_ = true;
    return true;
  }
  [[nodiscard]] uint32_t ticks_left() const {
    return rec_->ticks() - static_cast<uint32_t>(check_.ticks);
  }
  // Checks the last tick served; the check is then complete.
  const ReplayCheck& finish() {
    check_served_tick();
    return check_;
  }
  [[nodiscard]] const ReplayCheck& check() const { return check_; }

 private:
  void check_served_tick() {
    if (!served_) return;
    served_ = false;
    const int tick = check_.ticks - 1;
    const bool recorded_write = rec_->values(wrote_)[0] != 0.0;
    bool same = recorded_write == (writes_this_tick_ > 0) && writes_this_tick_ <= 1;
    if (writes_this_tick_ > 0) {
      ++check_.writes;
      to_flat(written_, kCommands, scratch_);
      const std::vector<double>& recorded = rec_->values(commands_);
      same = same &&
             std::memcmp(scratch_.data(), recorded.data(), scratch_.size() * sizeof(double)) == 0;
      hal::Commands r;
      from_flat(r, kCommands, recorded);
      for (int j = 0; j < written_.count && j < hal::kMaxJoints; ++j) {
        const auto i = static_cast<std::size_t>(j);
        check_.max_position_deviation_rad =
            std::max(check_.max_position_deviation_rad,
                     std::abs(written_.position_rad[i] - r.position_rad[i]));
      }
    }
    if (!same) {
      if (check_.mismatches == 0) check_.first_mismatch = tick;
      ++check_.mismatches;
    }
    writes_this_tick_ = 0;
  }

  RecordingReader* rec_ = nullptr;
  int readings_ = -1, commands_ = -1, wrote_ = -1;
  hal::LifecycleState state_ = hal::LifecycleState::kUnconfigured;
  hal::Fault fault_;
  int joint_count_ = 0;
  int64_t now_ns_ = 0;
  hal::Readings next_;
  hal::Commands written_;
  bool prepared_ = false, served_ = false;
  int writes_this_tick_ = 0;
  std::vector<double> scratch_;
  ReplayCheck check_;
};

}  // namespace timing
