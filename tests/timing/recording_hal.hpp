#pragma once
// A hal::RobotHal decorator that records what the controller and its backend exchange (test-
// only, allocates): every read() the backend answers (channel "hal.readings", hal_codec.hpp)
// and the command written after it ("hal.commands", "hal.wrote": 1 when the controller wrote
// after that read). One recorded tick per read(): it ends at the next read() or at finish().
// Everything else goes to the wrapped backend unchanged. The recorder may add channels of its
// own to writer() and fill them before the next read (e.g. per-tick facts for the replay).
#include <cstdio>

#include "hal/robot_hal.hpp"
#include "hal_codec.hpp"
#include "recording.hpp"

namespace timing {

class RecordingHal final : public hal::RobotHal {
 public:
  explicit RecordingHal(hal::RobotHal& inner) : inner_(inner) {
    hal::Readings r;
    hal::Commands c;
    readings_ = writer_.add_channel("hal.readings", flat_length(r, kReadings));
    commands_ = writer_.add_channel("hal.commands", flat_length(c, kCommands));
    wrote_ = writer_.add_channel("hal.wrote", 1);
  }

  hal::HalStatus configure(const hal::HalConfig& config) override {
    return inner_.configure(config);
  }
  hal::HalStatus activate() override { return inner_.activate(); }
  hal::HalStatus read(hal::Readings& readings) override {
    const hal::HalStatus s = inner_.read(readings);
    if (s != hal::HalStatus::kOk) {
      ++refused_reads_;  // not recorded: the replay serves successful reads only
      return s;
    }
    end_tick();
    to_flat(readings, kReadings, writer_.values(readings_));
    writer_.values(wrote_)[0] = 0.0;
    pending_ = true;
    return s;
  }
  hal::HalStatus write(const hal::Commands& commands) override {
    hal::Commands c = commands;
    to_flat(c, kCommands, writer_.values(commands_));
    writer_.values(wrote_)[0] = 1.0;
    if (!pending_ || ++writes_since_read_ > 1) ++unpaired_writes_;
    return inner_.write(commands);
  }
  hal::HalStatus wait_for_tick(int64_t deadline_ns) override {
    return inner_.wait_for_tick(deadline_ns);
  }
  hal::HalStatus deactivate() override { return inner_.deactivate(); }
  hal::HalStatus clear_fault() override { return inner_.clear_fault(); }
  void finalize() override { inner_.finalize(); }
  [[nodiscard]] hal::LifecycleState state() const override { return inner_.state(); }
  [[nodiscard]] hal::Fault fault() const override { return inner_.fault(); }
  [[nodiscard]] int64_t now_ns() const override { return inner_.now_ns(); }

  [[nodiscard]] RecordingWriter& writer() { return writer_; }
  // Ends the last recorded tick; the recording is then complete.
  void finish() { end_tick(); }
  [[nodiscard]] int refused_reads() const { return refused_reads_; }
  // Writes without a read before them, or a second one after the same read (the replay
  // pairs one command with one reading).
  [[nodiscard]] int unpaired_writes() const { return unpaired_writes_; }

 private:
  void end_tick() {
    if (!pending_) return;
    writer_.end_tick();
    pending_ = false;
    writes_since_read_ = 0;
  }

  hal::RobotHal& inner_;
  RecordingWriter writer_;
  int readings_ = -1, commands_ = -1, wrote_ = -1;
  bool pending_ = false;
  int writes_since_read_ = 0, refused_reads_ = 0, unpaired_writes_ = 0;
};

}  // namespace timing
