// hrp4-joint-emulator: HRP-4's 34 joint drives, four force-torque sensors and the IMU as
// CANopen / CiA 402 nodes on four SocketCAN buses, with the ODE physics behind them
// (sim/README.md, "CAN joint-driver emulator"). Lock-step: one physics period per SYNC.
// A program of firmware/ (not sim/): it reads the URDF with the project's reader (wbc), which
// sim/ may not depend on.
// --plant kinematic: a bus-timing bench instead (drives on a test stand, no robot, no physics).
#include <signal.h>
#include <time.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/sim_robot_description.hpp"
#include "hal/can/batch_io.hpp"  // sendmmsg / recvmmsg: one system call per bus and direction
#include "hal/can/socketcan_bus.hpp"
#include "hrp4/data_dir.hpp"
#include "hrp4/half_sitting.hpp"
#include "sim/can_emulator/emulator.hpp"
#include "wbc/urdf_document.hpp"

namespace {

namespace hc = hal::can;
using sim::canemu::Emulator;

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

constexpr int kRxCapacity = 512;
constexpr int kTxCapacity = 4096;
hc::StaticFrameQueue<kRxCapacity> g_rx[hc::kBusCount];
hc::StaticFrameQueue<kTxCapacity> g_tx[hc::kBusCount];
hc::SocketCanBus g_bus[hc::kBusCount];
Emulator g_emulator;

void usage() {
  std::fprintf(
      stderr,
      "usage: hrp4-joint-emulator [options]\n"
      "  --ifaces \"A B C D\"        the four interfaces (default vcan0 vcan1 vcan2 vcan3)\n"
      "  --iface0..--iface3 NAME    one of them\n"
      "  --plant ode|kinematic      ode (default): the ODE simulation of the robot and its scene.\n"
      "                             kinematic: a bus-timing bench mode, NOT a simulation: no\n"
      "                             robot and no physics; the drives are on a test stand, each\n"
      "                             position follows its servo target with a first-order lag\n"
      "                             (--lag-ms), velocity its derivative, torque 0; the ankle FT\n"
      "                             sensors read half the URDF's weight each, the wrists zero,\n"
      "                             the IMU upright and still (for real-time runs of the bus)\n"
      "  --lag-ms T                 kinematic plant: the lag's time constant (default 20 ms)\n"
      "  --scene table-only|box-12.5kg|box-7.5kg   (default box-12.5kg)\n"
      "  --urdf FILE                robot description (default the bundled HRP-4)\n"
      "  --servo-stiffness K        servo stiffness per effort, 1/rad (default 100, as the "
      "firmware; 0: rigid)\n"
      "  --table-top-offset M       table height change (m)\n"
      "  --response-delay-us N      wait N us after the physics step before the TPDO1s\n"
      "  --cycles N                 stop after N SYNC cycles (default: until every node\n"
      "                             is NMT-stopped, or SIGTERM / SIGINT)\n"
      "  --summary FILE             JSON ground truth at exit\n"
      "  --seed N                   fault injection RNG seed (default 1)\n"
      "  --drop|--duplicate|--corrupt|--delay BUS:NODE@CYCLE | BUS:NODE%%RATE\n"
      "                             TPDO1 faults (BUS, NODE may be '*')\n"
      "  --kill BUS:NODE@CYCLE      the node goes silent from that cycle on\n"
      "  --drive-fault BUS:NODE@CYCLE[:CODE]   raise a drive fault (EMCY CODE, hex)\n"
      "  --flood BUS:FRAMES@CYCLE[+CYCLES]     high-priority frames (id 0x001) per cycle\n"
      "  --verbose                  per-run statistics on stderr\n");
}

bool write_summary(const char* path, const sim::canemu::EmulatorSummary& s, double cycle_us_mean,
                   double cycle_us_max) {
  char buf[2048];
  const int n = std::snprintf(
      buf, sizeof buf,
      "{\n  \"cycles\": %lld,\n  \"box_present\": %s,\n  \"box_displacement_m\": %.6f,\n"
      "  \"base_min_height_m\": %.6f,\n  \"foot_slip_max_m\": %.6f,\n"
      "  \"missed_commands\": %lld,\n  \"corrupt_commands\": %lld,\n  \"faults_raised\": %lld,\n"
      "  \"sync_overruns\": %lld,\n  \"physics_fault\": %s,\n"
      "  \"injected\": {\"dropped\": %lld, \"duplicated\": %lld, \"corrupted\": %lld, "
      "\"delayed\": %lld, \"flood_frames\": %lld},\n"
      "  \"cycle_cost_us\": {\"mean\": %.1f, \"max\": %.1f}\n}\n",
      static_cast<long long>(s.cycles), s.box_present ? "true" : "false",
      s.box_present ? s.box_end_x_m - s.box_start_x_m : 0.0,
      std::isfinite(s.base_min_height_m) ? s.base_min_height_m : 0.0, s.foot_slip_max_m,
      static_cast<long long>(s.missed_commands), static_cast<long long>(s.corrupt_commands),
      static_cast<long long>(s.faults_raised), static_cast<long long>(s.sync_overruns),
      s.physics_fault ? "true" : "false", static_cast<long long>(s.injected.dropped),
      static_cast<long long>(s.injected.duplicated), static_cast<long long>(s.injected.corrupted),
      static_cast<long long>(s.injected.delayed), static_cast<long long>(s.injected.flood_frames),
      cycle_us_mean, cycle_us_max);
  if (n <= 0 || n >= static_cast<int>(sizeof buf)) return false;
  FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  const bool ok =
      std::fwrite(buf, 1, static_cast<std::size_t>(n), f) == static_cast<std::size_t>(n);
  return std::fclose(f) == 0 && ok;
}

hc::BatchIo g_batch;
std::array<hc::CanFrame, hc::BatchIo::kMaxBatch> g_batch_frames;

// Sends what is queued; a full socket gets a few short retries (the queue keeps the rest).
void flush_all(bool insist) {
  (void)insist;  // batched: always a few short retries (bounded: 200 x 50 us per bus)
  for (int b = 0; b < hc::kBusCount; ++b) {
    int retries = 0;
    while (!g_tx[b].empty()) {
      int n = 0;
      while (n < hc::BatchIo::kMaxBatch && !g_tx[b].empty()) {
        g_batch_frames[static_cast<std::size_t>(n++)] = *g_tx[b].front();
        g_tx[b].pop_front();
      }
      int sent = g_batch.send(g_bus[b].fd(), g_batch_frames.data(), n);
      // A full socket: short waits, then the rest (in order) again.
      while (sent < n && sent >= 0 && retries++ < 200) {
        const timespec ts{0, 50'000};
        nanosleep(&ts, nullptr);
        const int more = g_batch.send(g_bus[b].fd(), g_batch_frames.data() + sent, n - sent);
        if (more <= 0 && g_batch.last_errno() != EAGAIN && g_batch.last_errno() != ENOBUFS) break;
        sent += more > 0 ? more : 0;
      }
    }
  }
}

// Moves what bus b holds into its receive queue (kRxCapacity at most).
void receive(int b) {
  const int64_t now = hc::monotonic_ns();
  bool drained = false;
  while (!drained && g_rx[b].size() + hc::BatchIo::kMaxBatch <= g_rx[b].capacity()) {
    const int n =
        g_batch.receive(g_bus[b].fd(), g_batch_frames.data(), hc::BatchIo::kMaxBatch, now, drained);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) (void)g_rx[b].push(g_batch_frames[static_cast<std::size_t>(i)]);
  }
}

struct Options {
  std::array<std::string, hc::kBusCount> ifaces = {"vcan0", "vcan1", "vcan2", "vcan3"};
  std::string scene_name = "box-12.5kg";
  std::string urdf = hrp4::data_path("models/hrp4/hrp4.urdf");
  std::string summary_path;
  double stiffness = 100.0, table_offset_m = 0.0;
  long long response_delay_us = 0, max_cycles = 0;
  bool verbose = false;
  bool kinematic = false;
  double lag_ms = 20.0;
  sim::canemu::EmulatorConfig config;
};

// One option with its value `v`; false on a bad value. `known` false: not an option of ours.
bool parse_value(const std::string& a, const char* v, Options& o, bool& known) {
  known = true;
  if (a == "--ifaces") {
    char tmp[256];
    std::snprintf(tmp, sizeof tmp, "%s", v);
    int n = 0;
    for (char* t = std::strtok(tmp, " ,"); t != nullptr && n < hc::kBusCount;
         t = std::strtok(nullptr, " ,"))
      o.ifaces[static_cast<std::size_t>(n++)] = t;
    return n == hc::kBusCount;
  }
  if (a.rfind("--iface", 0) == 0 && a.size() == 8 && a[7] >= '0' && a[7] <= '3') {
    o.ifaces[static_cast<std::size_t>(a[7] - '0')] = v;
    return true;
  }
  if (a == "--plant") {
    const std::string p = v;
    o.kinematic = p == "kinematic";
    return p == "ode" || p == "kinematic";
  }
  if (a == "--lag-ms") {
    o.lag_ms = std::strtod(v, nullptr);
    return o.lag_ms > 0.0 && o.lag_ms < 10'000.0;
  }
  if (a == "--scene") {
    o.scene_name = v;
    return o.scene_name == "table-only" || o.scene_name == "box-12.5kg" ||
           o.scene_name == "box-7.5kg";
  }
  if (a == "--urdf") {
    o.urdf = v;
  } else if (a == "--servo-stiffness") {
    o.stiffness = std::strtod(v, nullptr);
  } else if (a == "--table-top-offset") {
    o.table_offset_m = std::strtod(v, nullptr);
  } else if (a == "--response-delay-us") {
    o.response_delay_us = std::strtoll(v, nullptr, 10);
    return o.response_delay_us >= 0 && o.response_delay_us < 1'000'000;
  } else if (a == "--cycles") {
    o.max_cycles = std::strtoll(v, nullptr, 10);
    return o.max_cycles >= 0;
  } else if (a == "--summary") {
    o.summary_path = v;
  } else if (a == "--seed") {
    o.config.faults.seed = std::strtoull(v, nullptr, 0);
  } else if (a == "--drop" || a == "--duplicate" || a == "--corrupt" || a == "--delay") {
    const std::string spec = a.substr(2) + ":" + v;
    return sim::canemu::parse_frame_rule(spec.c_str(), o.config.faults);
  } else if (a == "--kill") {
    return sim::canemu::parse_kill(v, o.config.faults);
  } else if (a == "--drive-fault") {
    return sim::canemu::parse_drive_fault(v, o.config.faults);
  } else if (a == "--flood") {
    return sim::canemu::parse_flood(v, o.config.faults);
  } else {
    known = false;
  }
  return true;
}

// The command line into `o`; -1 to run, else the exit code (0 after --help, 2 bad arguments).
int parse_options(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    const char* v = has_value ? argv[i + 1] : "";
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else if (a == "--verbose") {
      o.verbose = true;
      continue;
    }
    if (!has_value) {
      std::fprintf(stderr, "hrp4-joint-emulator: %s needs a value\n", a.c_str());
      return 2;
    }
    ++i;
    bool known = true;
    const bool ok = parse_value(a, v, o, known);
    if (!known) {
      std::fprintf(stderr, "hrp4-joint-emulator: unknown option %s\n", a.c_str());
      usage();
      return 2;
    }
    if (!ok) {
      std::fprintf(stderr, "hrp4-joint-emulator: bad value for %s: '%s'\n", a.c_str(), v);
      return 2;
    }
  }
  return -1;
}

// Half-sitting angle of a joint by name (0 when the posture does not name it).
double half_sitting_rad(const char* joint) {
  for (const auto& e : hrp4::posture::kHalfSitting) {
    if (std::strcmp(e.joint, joint) == 0) return e.degrees * 3.14159265358979323846 / 180.0;
  }
  return 0.0;
}

// The bench: the URDF's movable joints (limits, efforts) and mass, no world. 0 or exit code 3.
int build_bench(const Options& o, sim::canemu::KinematicPlantConfig& bench) {
  wbc::UrdfDocument d;
  wbc::UrdfError error;
  if (wbc::read_urdf_file(o.urdf.c_str(), d, &error) != wbc::UrdfStatus::kOk) {
    std::fprintf(stderr, "hrp4-joint-emulator: %s\n", error.message);
    return 3;
  }
  for (const wbc::UrdfLink& l : d.links)
    if (l.inertial.present) bench.robot_mass_kg += l.inertial.mass_kg;
  for (const wbc::UrdfJoint& j : d.joints) {
    if (!j.movable()) continue;
    sim::canemu::KinematicJoint k;
    k.name = j.name;
    if (j.has_limit && j.type != wbc::UrdfJointType::kContinuous && j.lower <= j.upper) {
      k.lower_rad = j.lower;
      k.upper_rad = j.upper;
    }
    k.effort_Nm = j.has_limit ? j.effort : 0.0;
    k.initial_rad = half_sitting_rad(j.name.c_str());
    bench.joints.push_back(k);
  }
  for (const auto& e : hrp4::posture::kHalfSitting) {
    bool found = false;
    for (const auto& k : bench.joints) found = found || k.name == e.joint;
    if (!found) {
      std::fprintf(stderr, "hrp4-joint-emulator: the URDF has no joint %s\n", e.joint);
      return 3;
    }
  }
  bench.time_constant_s = 1e-3 * o.lag_ms;
  bench.period_s = 0.005;
  return 0;
}

// The scene as the firmware builds it (firmware/src/control_loop.cpp): table 70 cm, the box of
// the scenario's mass, compliant servos; the robot in half-sitting. 0 or exit code 3.
int build_world(const Options& o, sim::PhysicsWorld& world) {
  sim::SceneConfig scene;
  wbc::UrdfError error;
  if (firmware::read_sim_robot(o.urdf.c_str(), scene.robot, &error) != wbc::UrdfStatus::kOk) {
    std::fprintf(stderr, "hrp4-joint-emulator: %s\n", error.message);
    return 3;
  }
  scene.box.enabled = o.scene_name != "table-only";
  scene.box.mass_kg = o.scene_name == "box-7.5kg" ? 7.5 : 12.5;
  scene.servo.stiffness_per_effort_per_rad = o.stiffness;
  scene.table.top_z += o.table_offset_m;
  if (const sim::Status s = world.create(scene); s != sim::Status::kOk) {
    std::fprintf(stderr, "hrp4-joint-emulator: physics world: %s\n", sim::to_string(s));
    return 3;
  }
  // reset() puts the soles flat with their midpoint at the origin, as the firmware's
  // hrp4::set_half_sitting() places the base.
  std::vector<double> q(static_cast<std::size_t>(world.num_joints()), 0.0);
  for (const auto& e : hrp4::posture::kHalfSitting) {
    const int j = world.joint_index(e.joint);
    if (j < 0) {
      std::fprintf(stderr, "hrp4-joint-emulator: the URDF has no joint %s\n", e.joint);
      return 3;
    }
    q[static_cast<std::size_t>(j)] = e.degrees * 3.14159265358979323846 / 180.0;
  }
  if (const sim::Status s = world.reset(q); s != sim::Status::kOk) {
    std::fprintf(stderr, "hrp4-joint-emulator: physics reset: %s\n", sim::to_string(s));
    return 3;
  }
  return 0;
}

// 0 or exit code 4.
int open_buses(const Options& o) {
  hc::BusConfig bus_config;
  bus_config.error_mask = 0;  // the emulated nodes do not act on error frames
  for (int b = 0; b < hc::kBusCount; ++b) {
    const char* name = o.ifaces[static_cast<std::size_t>(b)].c_str();
    const hc::CanStatus s = g_bus[b].open(name, bus_config);
    if (s != hc::CanStatus::kOk) {
      std::fprintf(stderr, "hrp4-joint-emulator: cannot open %s: %s\n", name, hc::to_string(s));
      return 4;
    }
  }
  return 0;
}

struct RunCost {
  int64_t cost_sum_ns = 0, cost_max_ns = 0, wakeups = 0, send_sum_ns = 0;
};

// Serves the buses until every node is stopped, --cycles, or a signal; 0 or exit code 5.
int serve(const Options& o, const sim::PhysicsWorld& world, sim::canemu::BusQueues& out,
          RunCost& cost) {
  hc::SocketCanBus* buses[hc::kBusCount] = {&g_bus[0], &g_bus[1], &g_bus[2], &g_bus[3]};
  while (!g_stop) {
    bool ready[hc::kBusCount] = {};
    const hc::CanStatus w = hc::wait_any_readable(buses, hc::kBusCount, 100'000'000, ready);
    if (w == hc::CanStatus::kTimeout) continue;
    ++cost.wakeups;
    if (w != hc::CanStatus::kOk) {
      if (g_stop) break;
      std::fprintf(stderr, "hrp4-joint-emulator: wait: %s\n", hc::to_string(w));
      return 5;
    }
    bool done = false;
    for (int b = 0; b < hc::kBusCount && !done; ++b) {
      if (!ready[b]) continue;
      receive(b);
      hc::CanFrame f;
      while (g_rx[b].pop(f)) {
        g_emulator.on_frame(b, f, out);
        if (!g_emulator.cycle_due()) continue;
        // Run the cycle as soon as the fourth SYNC is in: later frames are for the next one.
        const int64_t t0 = hc::monotonic_ns();
        const sim::canemu::EmulatorStatus s = g_emulator.run_cycle(out);
        const int64_t dt = hc::monotonic_ns() - t0;
        cost.cost_sum_ns += dt;
        if (dt > cost.cost_max_ns) cost.cost_max_ns = dt;
        if (s == sim::canemu::EmulatorStatus::kPhysicsFault && o.verbose)
          std::fprintf(stderr, "hrp4-joint-emulator: physics fault at cycle %lld: %s\n",
                       static_cast<long long>(g_emulator.cycle()), world.fault_message());
        if (o.response_delay_us > 0) {
          const timespec ts{static_cast<time_t>(o.response_delay_us / 1'000'000),
                            static_cast<long>(o.response_delay_us % 1'000'000) * 1000};
          nanosleep(&ts, nullptr);
        }
        const int64_t t1 = hc::monotonic_ns();
        flush_all(true);
        cost.send_sum_ns += hc::monotonic_ns() - t1;
        if (o.max_cycles > 0 && g_emulator.cycle() >= o.max_cycles) {
          done = true;
          break;
        }
      }
    }
    flush_all(false);  // SDO answers, boot-ups
    if (done || g_emulator.all_stopped()) break;
  }
  return 0;
}

// The statistics on stderr (--verbose) and the summary file; 0 or exit code 6.
int report(const Options& o, const RunCost& cost) {
  const sim::canemu::EmulatorSummary& s = g_emulator.summary();
  const double n = s.cycles > 0 ? static_cast<double>(s.cycles) : 1.0;
  const double mean_us = 1e-3 * static_cast<double>(cost.cost_sum_ns) / n;
  const double max_us = 1e-3 * static_cast<double>(cost.cost_max_ns);
  if (o.verbose)
    std::fprintf(
        stderr, "hrp4-joint-emulator: %.1f wake-ups per cycle, TPDO send %.0f us per cycle\n",
        static_cast<double>(cost.wakeups) / n, 1e-3 * static_cast<double>(cost.send_sum_ns) / n);
  if (o.verbose)
    std::fprintf(stderr,
                 "hrp4-joint-emulator: %lld cycles, cycle cost mean %.0f us max %.0f us, missed "
                 "commands %lld, faults %lld, box %.4f m, base min %.4f m, slip %.4f m\n",
                 static_cast<long long>(s.cycles), mean_us, max_us,
                 static_cast<long long>(s.missed_commands), static_cast<long long>(s.faults_raised),
                 s.box_present ? s.box_end_x_m - s.box_start_x_m : 0.0, s.base_min_height_m,
                 s.foot_slip_max_m);
  if (!o.summary_path.empty() && !write_summary(o.summary_path.c_str(), s, mean_us, max_us)) {
    std::fprintf(stderr, "hrp4-joint-emulator: cannot write %s\n", o.summary_path.c_str());
    return 6;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int code = parse_options(argc, argv, o); code >= 0) return code;
  static sim::PhysicsWorld world;
  sim::canemu::KinematicPlantConfig bench;
  if (const int code = o.kinematic ? build_bench(o, bench) : build_world(o, world); code != 0)
    return code;
  if (const int code = open_buses(o); code != 0) return code;
  sim::canemu::BusQueues out{&g_tx[0], &g_tx[1], &g_tx[2], &g_tx[3]};
  if (const auto s = o.kinematic ? g_emulator.configure(bench, o.config, out)
                                 : g_emulator.configure(world, o.config, out);
      s != sim::canemu::EmulatorStatus::kOk) {
    std::fprintf(stderr, "hrp4-joint-emulator: %s\n", sim::canemu::to_string(s));
    return 3;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  flush_all(true);  // boot-up messages
  if (o.verbose)
    std::fprintf(stderr, "hrp4-joint-emulator: up on %s %s %s %s (%s)\n", o.ifaces[0].c_str(),
                 o.ifaces[1].c_str(), o.ifaces[2].c_str(), o.ifaces[3].c_str(),
                 o.kinematic ? "kinematic bench plant, no physics" : o.scene_name.c_str());
  RunCost cost;
  const int exit_code = serve(o, world, out, cost);
  flush_all(true);
  if (const int code = report(o, cost); code != 0) return code;
  return exit_code;
}
