// hrp4-joint-emulator: HRP-4's 34 joint drives, four force-torque sensors and the IMU as
// CANopen / CiA 402 nodes on four SocketCAN buses, with the ODE physics behind them
// (sim/README.md, "CAN joint-driver emulator"). Lock-step: one physics period per SYNC.
// A program of firmware/ (not sim/): it reads the URDF with the project's reader (wbc), which
// sim/ may not depend on.
// --plant kinematic: a bus-timing bench instead (drives on a test stand, no robot, no physics).
// The command line and the JSON summary are in their own files (emulator_cli.cpp,
// emulator_summary_json.cpp: tool flags, CLI11 and nlohmann-json throw); this file keeps the
// real-time flags.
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

#include "emulator_cli.hpp"
#include "emulator_summary_json.hpp"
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

// Moves what bus b holds into its receive queue (kRxCapacity at most), stamped `now` (one clock
// read per wake-up for every bus: under User-Mode Linux a clock read is a system call).
void receive(int b, int64_t now) {
  bool drained = false;
  while (!drained && g_rx[b].size() + hc::BatchIo::kMaxBatch <= g_rx[b].capacity()) {
    const int n =
        g_batch.receive(g_bus[b].fd(), g_batch_frames.data(), hc::BatchIo::kMaxBatch, now, drained);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) (void)g_rx[b].push(g_batch_frames[static_cast<std::size_t>(i)]);
  }
}

using Options = sim::canemu::EmulatorOptions;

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

// The scene as the firmware builds it (firmware/src/backend_factory.cpp): table 70 cm, the box of
// the scenario's mass, compliant servos; the robot in half-sitting. 0 or exit code 3.
int build_world(const Options& o, sim::PhysicsWorld& world) {
  sim::SceneConfig scene;
  wbc::UrdfError error;
  if (firmware::read_sim_robot(o.urdf.c_str(), scene.robot, &error) != wbc::UrdfStatus::kOk) {
    std::fprintf(stderr, "hrp4-joint-emulator: %s\n", error.message);
    return 3;
  }
  scene.box.enabled = o.scene != sim::canemu::EmulatorScene::kTableOnly;
  scene.box.mass_kg = o.scene == sim::canemu::EmulatorScene::kBox7_5kg ? 7.5 : 12.5;
  scene.servo.stiffness_per_effort_per_rad = o.stiffness;
  scene.sensors.ft_average_substeps = 5;  // the FT sensors average over the 5 ms cycle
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
    const int64_t now = hc::monotonic_ns();
    for (int b = 0; b < hc::kBusCount && !done; ++b) {
      if (!ready[b]) continue;
      receive(b, now);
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
  if (!o.summary_path.empty() &&
      !sim::canemu::write_emulator_summary(o.summary_path, s, mean_us, max_us)) {
    std::fprintf(stderr, "hrp4-joint-emulator: cannot write %s\n", o.summary_path.c_str());
    return 6;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int code = sim::canemu::parse_emulator_cli(argc, argv, o); code >= 0) return code;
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
    std::fprintf(
        stderr, "hrp4-joint-emulator: up on %s %s %s %s (%s)\n", o.ifaces[0].c_str(),
        o.ifaces[1].c_str(), o.ifaces[2].c_str(), o.ifaces[3].c_str(),
        o.kinematic ? "kinematic bench plant, no physics" : sim::canemu::scene_label(o.scene));
  RunCost cost;
  const int exit_code = serve(o, world, out, cost);
  flush_all(true);
  if (const int code = report(o, cost); code != 0) return code;
  return exit_code;
}
