#pragma once
// Recorded input streams of the timing tests (test-only, may allocate).
//
// A recording is a set of named channels, each a fixed-length vector of doubles, and one record
// per tick holding, for every channel, only the entries that changed since the previous tick
// (index, value), so that slowly changing inputs (tasks, contacts, regions) cost almost nothing
// and values are exact (IEEE doubles, little-endian). File layout:
//   "TIMREC1\n", u32 channels, per channel {u16 name length, name, u32 length},
//   u32 ticks, per tick and channel {u16 changes, changes x {u16 index, f64 value}}.
// The push-box recording (push_box_update.rec) has the channels of the whole-body update():
// "wbc.input" (ControllerInput, controller_input_codec.hpp, with q and v predicted as the
// previous tick's q_next / v_next, which is what the loop feeds back), "wbc.region" (the region
// in use), "wbc.restart_admittance" (1: the loop reset the admittance filters this tick) and
// "wbc.check" (sum of the recorded q_next joint positions, to check that the replay follows the
// run). The HAL recording of the whole control tick (push_box_hal.rec, recording_hal.hpp) has
// "hal.readings", "hal.commands", "hal.wrote" and "step.events" in the same format.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace timing {

struct Channel {
  std::string name;
  std::vector<double> value;  // the current tick's values
  std::vector<double> last;   // writer: the previous tick's
};

class RecordingWriter {
 public:
  int add_channel(const std::string& name, std::size_t length) {
    channels_.push_back({name, std::vector<double>(length, 0.0), std::vector<double>(length, 0.0)});
    return static_cast<int>(channels_.size()) - 1;
  }
  std::vector<double>& values(int channel) {
    return channels_[static_cast<std::size_t>(channel)].value;
  }
  // What the next tick is compared with (default: this tick's values), for a channel whose
  // reader predicts part of the next tick (the replay feeds back its own command state).
  std::vector<double>& baseline(int channel) {
    return channels_[static_cast<std::size_t>(channel)].last;
  }
  void end_tick() {
    for (Channel& c : channels_) {
      std::vector<std::pair<uint16_t, double>> changes;
      for (std::size_t i = 0; i < c.value.size(); ++i)
        if (std::memcmp(&c.value[i], &c.last[i], sizeof(double)) != 0)
          changes.emplace_back(static_cast<uint16_t>(i), c.value[i]);
      put_u16(static_cast<uint16_t>(changes.size()));
      for (const auto& [i, v] : changes) {
        put_u16(i);
        put(&v, sizeof v);
      }
      c.last = c.value;
    }
    ++ticks_;
  }
  [[nodiscard]] bool save(const char* path) const {
    std::vector<unsigned char> head;
    auto add = [&head](const void* p, std::size_t n) {
      head.insert(head.end(), static_cast<const unsigned char*>(p),
                  static_cast<const unsigned char*>(p) + n);
    };
    add("TIMREC1\n", 8);
    const auto nc = static_cast<uint32_t>(channels_.size());
    add(&nc, 4);
    for (const Channel& c : channels_) {
      const auto n = static_cast<uint16_t>(c.name.size());
      const auto len = static_cast<uint32_t>(c.value.size());
      add(&n, 2);
      add(c.name.data(), n);
      add(&len, 4);
    }
    add(&ticks_, 4);
    std::FILE* f = std::fopen(path, "wb");
    if (f == nullptr) return false;
    const bool ok = std::fwrite(head.data(), 1, head.size(), f) == head.size() &&
                    std::fwrite(body_.data(), 1, body_.size(), f) == body_.size();
    return std::fclose(f) == 0 && ok;
  }
  [[nodiscard]] std::size_t body_bytes() const { return body_.size(); }

 private:
  void put(const void* p, std::size_t n) {
    body_.insert(body_.end(), static_cast<const unsigned char*>(p),
                 static_cast<const unsigned char*>(p) + n);
  }
  void put_u16(uint16_t v) { put(&v, 2); }
  std::vector<Channel> channels_;
  std::vector<unsigned char> body_;
  uint32_t ticks_ = 0;
};

class RecordingReader {
 public:
  [[nodiscard]] bool open(const char* path) {
    std::FILE* f = std::fopen(path, "rb");
    if (f == nullptr) return false;
    unsigned char buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data_.insert(data_.end(), buf, buf + n);
    std::fclose(f);
    char magic[8];
    uint32_t nc = 0;
    if (!get(magic, 8) || std::memcmp(magic, "TIMREC1\n", 8) != 0 || !get(&nc, 4)) return false;
    for (uint32_t c = 0; c < nc; ++c) {
      uint16_t len = 0;
      uint32_t size = 0;
      Channel ch;
      if (!get(&len, 2)) return false;
      ch.name.resize(len);
      if (!get(ch.name.data(), len) || !get(&size, 4)) return false;
      ch.value.assign(size, 0.0);
      channels_.push_back(std::move(ch));
    }
    return get(&ticks_, 4);
  }
  [[nodiscard]] int channel(const char* name) const {
    for (std::size_t i = 0; i < channels_.size(); ++i)
      if (channels_[i].name == name) return static_cast<int>(i);
    return -1;
  }
  // The current tick's values; a reader that predicts part of the next tick writes its
  // prediction here before next_tick() (RecordingWriter::baseline).
  [[nodiscard]] std::vector<double>& values(int channel) {
    return channels_[static_cast<std::size_t>(channel)].value;
  }
  [[nodiscard]] uint32_t ticks() const { return ticks_; }
  // Applies the next tick's changes; returns the indices changed per channel through `changed`.
  [[nodiscard]] bool next_tick(std::vector<int>* changed = nullptr) {
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      uint16_t count = 0;
      if (!get(&count, 2)) return false;
      if (changed != nullptr) changed[c].clear();
      for (uint16_t k = 0; k < count; ++k) {
        uint16_t i = 0;
        double v = 0.0;
        if (!get(&i, 2) || !get(&v, 8) || i >= channels_[c].value.size()) return false;
        channels_[c].value[i] = v;
        if (changed != nullptr) changed[c].push_back(i);
      }
    }
    return true;
  }
  [[nodiscard]] std::size_t channel_count() const { return channels_.size(); }

 private:
  bool get(void* p, std::size_t n) {
    if (pos_ + n > data_.size()) return false;
    std::memcpy(p, data_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  std::vector<unsigned char> data_;
  std::size_t pos_ = 0;
  std::vector<Channel> channels_;
  uint32_t ticks_ = 0;
};

}  // namespace timing
