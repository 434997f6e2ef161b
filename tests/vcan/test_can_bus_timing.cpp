// Real-time bus run for the capture analysis (issue 5): the CAN master (hal::can::CanRobotHal,
// CycleMode::kRealTime) against `hrp4-joint-emulator --plant kinematic` (the bus-timing bench:
// drives on a test stand, no physics, so the emulator's cycle costs only its frames) on the four
// vcan buses. The master holds the posture it measured at activation for N cycles paced by a
// hal::DeadlineTimer: each tick the timer wakes at the deadline, the SYNC leaves at once
// (wait_for_tick sends the RPDOs then SYNC), and the master drains the feedback shortly before
// the next deadline. Then it NMT-stops every node, so the emulator exits. candump (started by
// the runner, tests/vcan/bus_timing_vm.sh) records the buses; tests/vcan/check_candump.py
// checks the capture.
//
// Plain main: exit 0 = configured, activated, N cycles without a HAL fault, emulator exited 0;
// 1 = a fault / failure (printed); 2 = usage / setup. A HAL fault does not end the run (unless
// --stop-on-fault): the master keeps SYNC running in kFault, so the capture still measures the
// bus; the counts of overruns, faulted cycles and lost / late feedback go to stdout and --json.
// Overruns are reported, not asserted (emulated timings) unless --max-overruns is given.
// Before the measured run: a warm-up run (qemu's TCG translates each code path on first use)
// and up to 5 configure / activate tries; the checker checks the capture from the last boot.
// Joint limits: read from the URDF at run time (wbc::read_urdf_file, the project's one URDF
// reader), the same file and reader as the emulator, so both sides agree on the drives' software
// limits.
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hal/can/bus_layout.hpp"
#include "hal/can/can_robot_hal.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/socketcan_bus.hpp"
#include "hal/deadline_timer.hpp"
#include "vcan_interfaces.hpp"
#include "wbc/urdf_document.hpp"

namespace {

namespace hc = hal::can;

void sleep_ms(int ms) {
  const timespec ts{ms / 1000, static_cast<long>(ms % 1000) * 1'000'000};
  nanosleep(&ts, nullptr);
}

// Waits up to timeout_ms for the child; -1 if it is still running.
int wait_child(pid_t pid, int timeout_ms) {
  for (int t = 0; t < timeout_ms; t += 10) {
    int st = 0;
    const pid_t r = waitpid(pid, &st, WNOHANG);
    if (r == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    if (r < 0) return -2;
    sleep_ms(10);
  }
  return -1;
}

// The NMT stop to every node on every bus (the master's end of the run: the emulator exits).
bool nmt_stop_all(const std::array<std::string, hc::kBusCount>& ifaces) {
  bool ok = true;
  for (const std::string& name : ifaces) {
    hc::SocketCanBus bus;
    hc::BusConfig c;
    c.error_mask = 0;
    if (bus.open(name.c_str(), c) != hc::CanStatus::kOk) {
      ok = false;
      continue;
    }
    hc::CanFrame f;
    ok = hc::encode_nmt(hc::NmtMessage{hc::NmtCommand::kStopRemoteNode, hc::kNmtAllNodes}, f) ==
             hc::ProtocolStatus::kOk &&
         bus.send(f) == hc::CanStatus::kOk && ok;
    bus.close();
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  std::string emulator = HRP4_JOINT_EMULATOR;
  std::string urdf = HRP4_URDF;
  long cycles = 2000;
  long max_overruns = -1;
  long drain_slack_us = 1000;
  long warmup_cycles = 200;
  double period_ms = 5.0;
  bool stop_on_fault = false;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--stop-on-fault") {
      stop_on_fault = true;
      continue;
    }
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: test_can_bus_timing [--cycles N] [--period-ms P] [--warmup-cycles N] "
          "[--max-overruns N]\n"
          "                           [--drain-slack-us US] [--stop-on-fault]\n"
          "                           [--emulator PATH] [--urdf FILE] [--json OUT]\n"
          "Real-time CAN master (default 5 ms) against hrp4-joint-emulator --plant kinematic on\n"
          "$VCAN_IFACES (default vcan0..vcan3); exit 0 = no fault.\n");
      return 0;
    }
    if (v == nullptr) {
      std::fprintf(stderr, "bus-timing: %s needs a value\n", a.c_str());
      return 2;
    }
    ++i;
    if (a == "--cycles") {
      cycles = std::strtol(v, nullptr, 10);
    } else if (a == "--max-overruns") {
      max_overruns = std::strtol(v, nullptr, 10);
    } else if (a == "--period-ms") {
      period_ms = std::strtod(v, nullptr);
    } else if (a == "--warmup-cycles") {
      warmup_cycles = std::strtol(v, nullptr, 10);
    } else if (a == "--drain-slack-us") {
      drain_slack_us = std::strtol(v, nullptr, 10);
    } else if (a == "--emulator") {
      emulator = v;
    } else if (a == "--urdf") {
      urdf = v;
    } else if (a == "--json") {
      json_path = v;
    } else {
      std::fprintf(stderr, "bus-timing: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (cycles < 1 || warmup_cycles < 0 || !(period_ms >= 1.0 && period_ms <= 100.0) ||
      drain_slack_us < 0 || 1e-3 * static_cast<double>(drain_slack_us) > 0.8 * period_ms) {
    std::fprintf(stderr, "bus-timing: bad --cycles / --drain-slack-us\n");
    return 2;
  }
  const auto ifaces = vcan_test::interface_names();
  // The 5 ms; --period-ms measures what a slower host holds.
  const auto kPeriodNs = static_cast<int64_t>(period_ms * 1e6 + 0.5);

  // The drives' limits from the URDF.
  wbc::UrdfDocument d;
  wbc::UrdfError error;
  if (wbc::read_urdf_file(urdf.c_str(), d, &error) != wbc::UrdfStatus::kOk) {
    std::fprintf(stderr, "bus-timing: %s\n", error.message);
    return 2;
  }
  hc::CanMasterConfig mc;
  for (int b = 0; b < hc::kBusCount; ++b)
    mc.interfaces[static_cast<std::size_t>(b)] = ifaces[static_cast<std::size_t>(b)].c_str();
  mc.mode = hc::CycleMode::kRealTime;
  mc.boot_timeout_ns = 5'000'000'000;  // the emulator may still be starting (TCG)
  // The emulated nodes send their heartbeat every 20 cycles (100 ms at 5 ms): the consumer
  // time scales with the period (250 ms at 5 ms, as the default).
  mc.heartbeat_consumer_ns = 50 * kPeriodNs;
  hal::HalConfig hc_config;
  hc_config.period_ns = kPeriodNs;
  std::vector<std::string> names;  // owns the joint names the configs point to
  names.reserve(hc::kLayoutJointCount);
  for (const hc::NodeEntry& e : hc::bus_layout()) {
    if (e.kind != hc::NodeKind::kDrive) continue;
    const wbc::UrdfJoint* j = nullptr;
    for (const wbc::UrdfJoint& u : d.joints)
      if (u.name == e.name) j = &u;
    if (j == nullptr || !j->has_limit) {
      std::fprintf(stderr, "bus-timing: the URDF has no limits for %.*s\n",
                   static_cast<int>(e.name.size()), e.name.data());
      return 2;
    }
    names.emplace_back(e.name);
    hc::CanJointSpec spec;
    spec.name = names.back();
    spec.lower_rad = j->lower;
    spec.upper_rad = j->upper;
    spec.velocity_max_radps = j->velocity;
    spec.effort_max_Nm = j->effort;
    if (!mc.add_joint(spec)) return 2;
  }
  hc_config.joint_count = static_cast<int>(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) hc_config.joint_names[i] = names[i].c_str();
  hc_config.force_sensor_frames = {"R_ANKLE_FT", "L_ANKLE_FT", "R_WRIST_FT", "L_WRIST_FT"};
  hc_config.imu_frame = "IMU";

  // The emulator, as a child process.
  const std::string iface_arg = ifaces[0] + " " + ifaces[1] + " " + ifaces[2] + " " + ifaces[3];
  const pid_t child = fork();
  if (child < 0) return 2;
  if (child == 0) {
    execl(emulator.c_str(), emulator.c_str(), "--plant", "kinematic", "--urdf", urdf.c_str(),
          "--can-ifaces", iface_arg.c_str(), "--verbose", static_cast<char*>(nullptr));
    std::perror("bus-timing: exec hrp4-joint-emulator");
    _exit(127);
  }
  sleep_ms(500);  // its sockets open before the master's NMT reset
  int failures = 0;
  auto fail = [&](const char* what, const hal::Fault& f) {
    std::fprintf(stderr, "bus-timing: FAIL %s: %s %d %s detail 0x%x\n", what,
                 hal::to_string(f.device), f.index, hal::to_string(f.reason),
                 static_cast<unsigned>(f.detail));
    ++failures;
  };

  auto master = std::make_unique<hc::CanRobotHal>(mc);
  hal::Readings r;
  hal::Commands cmd;
  hal::DeadlineTimer timer;
  long done = 0, timer_overruns = 0, deadline_misses = 0, faults = 0;
  int64_t max_lateness_ns = 0;
  int64_t loop_t0 = 0, loop_t1 = 0;
  // Under qemu's TCG the first pass through every code path (the emulator's cycle, the kernel's
  // CAN paths, candump) is translated first and costs tens of ms per cycle: a warm-up run
  // (configure, activate, --warmup-cycles cycles, faults ignored: in kFault the master keeps
  // cycling with quick stop) goes first in the same processes, then the measured run starts
  // with a fresh configure (NMT reset communication; the checker checks from the last one).
  if (warmup_cycles > 0) {
    int64_t w0 = 0, w1 = 0;
    (void)hal::DeadlineTimer::now_ns(&w0);
    int tries = 0;
    bool warm_active = false;
    for (tries = 1; tries <= 10 && !warm_active; ++tries) {
      if (tries > 1) {
        master->finalize();
        master = std::make_unique<hc::CanRobotHal>(mc);
      }
      warm_active = master->configure(hc_config) == hal::HalStatus::kOk &&
                    master->activate() == hal::HalStatus::kOk;
      if (warm_active) break;
    }
    long warm_faults = 0;
    int64_t next = master->now_ns();
    for (long k = 0; k < warmup_cycles && warm_active; ++k) {
      next += kPeriodNs;
      if (master->wait_for_tick(next) == hal::HalStatus::kFault) ++warm_faults;
      if (master->now_ns() > next) next = master->now_ns();
    }
    (void)hal::DeadlineTimer::now_ns(&w1);
    std::fprintf(stderr,
                 "bus-timing: warm-up: %s after %d configure/activate tries, %ld cycles in %.2f s "
                 "(%ld in fault), lost feedback %llu, master cycle max %.1f ms\n",
                 warm_active ? "active" : "NOT active", tries, warmup_cycles,
                 1e-9 * static_cast<double>(w1 - w0), warm_faults,
                 static_cast<unsigned long long>(master->feedback_counters().lost),
                 1e-6 * static_cast<double>(master->stats().cycle_wall_ns_max));
    master->finalize();
    master = std::make_unique<hc::CanRobotHal>(mc);
    sleep_ms(200);
  }
  // The measured run. Activation's cycles must bring every node's feedback within the period;
  // on a slow host (TCG) that can fail: up to 5 tries, each a fresh configure, all reported.
  int attempts = 0;
  bool active = false;
  for (attempts = 1; attempts <= 5; ++attempts) {
    if (attempts > 1) {
      master->finalize();
      master = std::make_unique<hc::CanRobotHal>(mc);
      sleep_ms(100);
    }
    if (const hal::HalStatus s = master->configure(hc_config); s != hal::HalStatus::kOk) {
      const hc::ConfigureError& e = master->configure_error();
      std::fprintf(stderr, "bus-timing: try %d: configure: %s (step %s bus %d node %u)\n", attempts,
                   hal::to_string(s), hc::to_string(e.step), e.bus, e.node_id);
    } else if (master->activate() != hal::HalStatus::kOk) {
      const hal::Fault f = master->fault();
      std::fprintf(stderr, "bus-timing: try %d: activate: %s %d %s detail 0x%x\n", attempts,
                   hal::to_string(f.device), f.index, hal::to_string(f.reason),
                   static_cast<unsigned>(f.detail));
    } else {
      active = true;
      break;
    }
  }
  if (!active) {
    std::fprintf(stderr, "bus-timing: FAIL not active\n");
    ++failures;
  } else if (master->read(r) != hal::HalStatus::kOk || r.joints.count != hc_config.joint_count) {
    fail("first read", master->fault());
  } else {
    // Hold the measured posture.
    cmd.count = r.joints.count;
    for (int i = 0; i < cmd.count; ++i)
      cmd.position_rad[static_cast<std::size_t>(i)] =
          r.joints.position_rad[static_cast<std::size_t>(i)];
    (void)timer.start(kPeriodNs);
    (void)hal::DeadlineTimer::now_ns(&loop_t0);
    for (; done < cycles; ++done) {
      const hal::TimerStatus ts = timer.wait_next();  // the SYNC leaves at the deadline
      if (ts == hal::TimerStatus::kOverrun) {
        ++timer_overruns;
        max_lateness_ns = std::max(max_lateness_ns, timer.last_lateness_ns());
      } else if (ts != hal::TimerStatus::kOnTime) {
        std::fprintf(stderr, "bus-timing: timer: %s\n", hal::to_string(ts));
        ++failures;
        break;
      }
      // In kFault the master holds the last targets by itself (write() is refused).
      if (faults == 0 && master->write(cmd) != hal::HalStatus::kOk) {
        fail("write", master->fault());
        break;
      }
      // Sends the RPDOs and SYNC now, drains just before the next deadline.
      const hal::HalStatus w =
          master->wait_for_tick(timer.next_deadline_ns() - 1000 * drain_slack_us);
      if (w == hal::HalStatus::kDeadlineMiss) ++deadline_misses;
      if (w == hal::HalStatus::kFault) {
        // In kFault the master keeps SYNC running (quick stop, hold), so the bus timing stays
        // measurable: the run goes on unless --stop-on-fault; the fault fails the run.
        if (faults++ == 0) {
          fail("cycle", master->fault());
          const hc::FaultLocation where = master->fault_location();
          std::fprintf(stderr, "bus-timing: first fault at cycle %ld, bus %d node 0x%02x\n", done,
                       where.bus, where.node_id);
        }
        if (stop_on_fault) {
          ++done;
          break;
        }
        continue;
      }
      if (master->read(r) != hal::HalStatus::kOk) {
        fail("read", master->fault());
        break;
      }
    }
    (void)hal::DeadlineTimer::now_ns(&loop_t1);
  }
  const hc::CanMasterStats st = master->stats();
  const hc::FeedbackCounters fc = master->feedback_counters();
  const hal::TimerStats tst = timer.stats();
  (void)master->deactivate();
  master->finalize();
  if (!nmt_stop_all(ifaces)) std::fprintf(stderr, "bus-timing: NMT stop not sent on every bus\n");
  int emu_rc = wait_child(child, 5000);
  if (emu_rc == -1) {
    std::fprintf(stderr, "bus-timing: the emulator did not exit after NMT stop: SIGTERM\n");
    kill(child, SIGTERM);
    emu_rc = wait_child(child, 2000);
  }
  if (emu_rc != 0) {
    std::fprintf(stderr, "bus-timing: FAIL emulator exit %d\n", emu_rc);
    ++failures;
  }
  if (max_overruns >= 0 && timer_overruns + deadline_misses > max_overruns) {
    std::fprintf(stderr, "bus-timing: FAIL %ld overruns > %ld\n", timer_overruns + deadline_misses,
                 max_overruns);
    ++failures;
  }
  const double elapsed_s = 1e-9 * static_cast<double>(loop_t1 - loop_t0);
  char report[1024];
  std::snprintf(
      report, sizeof report,
      "{\"cycles\": %ld, \"cycles_requested\": %ld, \"elapsed_s\": %.4f, "
      "\"timer_overruns\": %ld, \"deadline_misses\": %ld, \"cycles_in_fault\": %ld, "
      "\"max_lateness_us\": %.1f, \"max_wake_latency_us\": %.1f, "
      "\"feedback\": {\"fresh\": %llu, \"lost\": %llu, \"late\": %llu, "
      "\"duplicate\": %llu, \"corrupt\": %llu, \"out_of_range\": %llu}, "
      "\"master_cycles\": %llu, \"cycle_wall_max_us\": %.1f, \"emcy\": %llu, "
      "\"syscalls_per_cycle\": %.1f, \"emulator_exit\": %d, \"attempts\": %d}\n",
      done, cycles, elapsed_s, timer_overruns, deadline_misses, faults,
      1e-3 * static_cast<double>(max_lateness_ns),
      1e-3 * static_cast<double>(tst.max_wake_latency_ns),
      static_cast<unsigned long long>(fc.fresh), static_cast<unsigned long long>(fc.lost),
      static_cast<unsigned long long>(fc.late), static_cast<unsigned long long>(fc.duplicate),
      static_cast<unsigned long long>(fc.corrupt), static_cast<unsigned long long>(fc.out_of_range),
      static_cast<unsigned long long>(st.cycles), 1e-3 * static_cast<double>(st.cycle_wall_ns_max),
      static_cast<unsigned long long>(st.emcy),
      st.cycles > 0 ? static_cast<double>(st.syscalls_total) / static_cast<double>(st.cycles) : 0.0,
      emu_rc, active ? attempts : 0);
  std::printf("bus-timing: %s", report);
  if (!json_path.empty()) {
    if (FILE* f = std::fopen(json_path.c_str(), "w")) {
      std::fputs(report, f);
      std::fclose(f);
    }
  }
  std::printf("bus-timing: %s\n", failures == 0 ? "PASS" : "FAIL");
  return failures == 0 ? 0 : 1;
}
