#include "sim/can_emulator/fault_injection.hpp"

#include <cstdlib>
#include <cstring>

#include "hal/can/canopen.hpp"
#include "hal/can/pdo.hpp"

namespace sim::canemu {

namespace hc = hal::can;

const char* to_string(FrameFault fault) {
  switch (fault) {
    case FrameFault::kDrop:
      return "drop";
    case FrameFault::kDuplicate:
      return "duplicate";
    case FrameFault::kCorrupt:
      return "corrupt";
    case FrameFault::kDelay:
      return "delay";
  }
  return "?";
}

namespace {

// A number (decimal or 0x..) or '*' (-1) up to one of `stops`; advances `p`.
bool parse_int(const char*& p, long long& v, bool star_ok) {
  if (star_ok && *p == '*') {
    v = -1;
    ++p;
    return true;
  }
  char* end = nullptr;
  v = std::strtoll(p, &end, 0);
  if (end == p) return false;
  p = end;
  return true;
}

bool expect(const char*& p, char c) {
  if (*p != c) return false;
  ++p;
  return true;
}

bool parse_bus_node(const char*& p, long long& bus, long long& node, bool star_ok) {
  if (!parse_int(p, bus, star_ok) || !expect(p, ':') || !parse_int(p, node, star_ok)) return false;
  if (bus < -1 || bus > 3 || node < -1 || node > 127) return false;
  if (!star_ok && (bus < 0 || node < 1)) return false;
  return true;
}

bool parse_node_event(const char* text, bool with_code, NodeEvent& e) {
  const char* p = text;
  long long bus = 0, node = 0, cycle = 0;
  if (!parse_bus_node(p, bus, node, false) || !expect(p, '@') || !parse_int(p, cycle, false) ||
      cycle < 1)
    return false;
  e = NodeEvent{static_cast<int>(bus), static_cast<int>(node), cycle, 0x1000};
  if (with_code && *p == ':') {
    ++p;
    char* end = nullptr;
    const unsigned long code = std::strtoul(p, &end, 16);
    if (end == p || code > 0xFFFF) return false;
    e.code = static_cast<uint16_t>(code);
    p = end;
  }
  return *p == '\0';
}

}  // namespace

bool parse_frame_rule(const char* text, FaultPlan& plan) {
  if (plan.frame_rule_count >= kMaxFrameRules) return false;
  FrameFaultRule r;
  const char* colon = std::strchr(text, ':');
  if (colon == nullptr) return false;
  const auto kind_is = [&](const char* k) {
    return static_cast<std::size_t>(colon - text) == std::strlen(k) &&
           std::strncmp(text, k, std::strlen(k)) == 0;
  };
  if (kind_is("drop"))
    r.kind = FrameFault::kDrop;
  else if (kind_is("duplicate"))
    r.kind = FrameFault::kDuplicate;
  else if (kind_is("corrupt"))
    r.kind = FrameFault::kCorrupt;
  else if (kind_is("delay"))
    r.kind = FrameFault::kDelay;
  else
    return false;
  const char* p = colon + 1;
  long long bus = 0, node = 0;
  if (!parse_bus_node(p, bus, node, true)) return false;
  r.bus = static_cast<int>(bus);
  r.node_id = static_cast<int>(node);
  if (*p == '@') {
    ++p;
    long long cycle = 0;
    if (!parse_int(p, cycle, false) || cycle < 1) return false;
    r.at_cycle = cycle;
  } else if (*p == '%') {
    ++p;
    char* end = nullptr;
    r.rate = std::strtod(p, &end);
    if (end == p || !(r.rate >= 0.0 && r.rate <= 1.0)) return false;
    p = end;
  } else {
    return false;
  }
  if (*p != '\0') return false;
  plan.frame_rules[static_cast<std::size_t>(plan.frame_rule_count++)] = r;
  return true;
}

bool parse_kill(const char* text, FaultPlan& plan) {
  if (plan.kill_count >= kMaxNodeEvents) return false;
  NodeEvent e;
  if (!parse_node_event(text, false, e)) return false;
  plan.kills[static_cast<std::size_t>(plan.kill_count++)] = e;
  return true;
}

bool parse_drive_fault(const char* text, FaultPlan& plan) {
  if (plan.drive_fault_count >= kMaxNodeEvents) return false;
  NodeEvent e;
  if (!parse_node_event(text, true, e)) return false;
  plan.drive_faults[static_cast<std::size_t>(plan.drive_fault_count++)] = e;
  return true;
}

bool parse_flood(const char* text, FaultPlan& plan) {
  if (plan.flood_count >= kMaxFloods) return false;
  const char* p = text;
  long long bus = 0, n = 0, from = 0, cycles = 0;
  if (!parse_int(p, bus, false) || bus < 0 || bus > 3 || !expect(p, ':') ||
      !parse_int(p, n, false) || n < 1 || n > 10000 || !expect(p, '@') ||
      !parse_int(p, from, false) || from < 1)
    return false;
  if (*p == '+') {
    ++p;
    if (!parse_int(p, cycles, false) || cycles < 0) return false;
  }
  if (*p != '\0') return false;
  FloodRule f;
  f.bus = static_cast<int>(bus);
  f.frames_per_cycle = static_cast<int>(n);
  f.from_cycle = from;
  f.cycles = cycles;
  plan.floods[static_cast<std::size_t>(plan.flood_count++)] = f;
  return true;
}

void corrupt_tpdo(hc::CanFrame& frame) {
  const hc::CobIdClass c = hc::classify_cob_id(frame.id);
  const bool sensor = c.node_id == hc::kFtSensorNodeId || c.node_id == hc::kImuNodeId;
  const std::size_t byte = sensor ? 2 : 3;
  frame.data[byte] = static_cast<uint8_t>(frame.data[byte] ^ 0xA5u);
}

void FaultInjector::configure(const FaultPlan& plan) {
  plan_ = plan;
  rng_state_ = plan.seed;
  stats_ = FaultStats{};
  for (auto& q : delayed_) q.clear();
}

double FaultInjector::uniform() {
  // splitmix64 (Steele, Lea, Flood 2014): a fixed, portable sequence for a given seed.
  uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

void FaultInjector::emit(int bus, int node_id, int64_t cycle, const hc::CanFrame& frame,
                         hc::FrameQueue& out) {
  bool fired = false;
  FrameFault kind = FrameFault::kDrop;
  for (int i = 0; i < plan_.frame_rule_count; ++i) {
    const FrameFaultRule& r = plan_.frame_rules[static_cast<std::size_t>(i)];
    if ((r.bus != kAnyBus && r.bus != bus) || (r.node_id != kAnyNode && r.node_id != node_id))
      continue;
    bool hit = false;
    if (r.at_cycle > 0) {
      hit = r.at_cycle == cycle;
    } else if (r.rate > 0.0) {
      hit = uniform() < r.rate;  // drawn for every matching frame: the sequence stays fixed
    }
    if (hit && !fired) {
      fired = true;
      kind = r.kind;
    }
  }
  if (!fired) {
    (void)out.push(frame);
    return;
  }
  switch (kind) {
    case FrameFault::kDrop:
      ++stats_.dropped;
      return;
    case FrameFault::kDuplicate:
      ++stats_.duplicated;
      (void)out.push(frame);
      (void)out.push(frame);
      return;
    case FrameFault::kCorrupt: {
      ++stats_.corrupted;
      hc::CanFrame f = frame;
      corrupt_tpdo(f);
      (void)out.push(f);
      return;
    }
    case FrameFault::kDelay:
      ++stats_.delayed;
      if (bus >= 0 && bus < 4) (void)delayed_[static_cast<std::size_t>(bus)].push(frame);
      return;
  }
}

void FaultInjector::release_delayed(int bus, hc::FrameQueue& out) {
  if (bus < 0 || bus >= 4) return;
  hc::FrameQueue& q = delayed_[static_cast<std::size_t>(bus)];
  hc::CanFrame f;
  while (q.pop(f)) (void)out.push(f);
}

void FaultInjector::flood(int bus, int64_t cycle, hc::FrameQueue& out) {
  for (int i = 0; i < plan_.flood_count; ++i) {
    const FloodRule& r = plan_.floods[static_cast<std::size_t>(i)];
    if (r.bus != bus || cycle < r.from_cycle) continue;
    if (r.cycles > 0 && cycle >= r.from_cycle + r.cycles) continue;
    hc::CanFrame f;
    f.id = r.id;
    f.len = 8;
    f.data.fill(0xFF);
    for (int k = 0; k < r.frames_per_cycle; ++k) {
      if (!out.push(f)) break;
      ++stats_.flood_frames;
    }
  }
}

}  // namespace sim::canemu
