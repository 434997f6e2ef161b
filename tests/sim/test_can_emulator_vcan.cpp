// End to end on real SocketCAN (vcan, through toolchain/vcan-uml.sh): this test is a scripted
// CAN master for the hrp4-joint-emulator process. It boots the emulator, waits for every node's
// boot-up, configures the drives by SDO, starts the nodes, enables the drives and runs 200
// lock-step cycles, checking every node's feedback each cycle; then NMT stop ends the emulator,
// whose summary must report the run (cycles, no missed command, no fault, robot standing).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "hal/can/batch_io.hpp"
#include "hal/can/bus_layout.hpp"
#include "hal/can/canopen.hpp"
#include "hal/can/cia402.hpp"
#include "hal/can/pdo.hpp"
#include "hal/can/socketcan_bus.hpp"

namespace {

namespace hc = hal::can;

std::array<std::string, 4> iface_names() {
  std::array<std::string, 4> names{"vcan0", "vcan1", "vcan2", "vcan3"};
  if (const char* env = std::getenv("VCAN_IFACES")) {
    std::istringstream in(env);
    for (auto& n : names) {
      std::string s;
      if (in >> s) n = s;
    }
  }
  return names;
}

struct Master {
  std::array<hc::SocketCanBus, 4> bus;
  std::array<hc::StaticFrameQueue<1024>, 4> rx;
  std::array<std::vector<hc::CanFrame>, 4> pending;  // a cycle's frames per bus
  hc::BatchIo batch;

  bool open(const std::array<std::string, 4>& names) {
    hc::BusConfig c;
    c.error_mask = 0;
    for (int b = 0; b < 4; ++b)
      if (bus[b].open(names[b].c_str(), c) != hc::CanStatus::kOk) return false;
    return true;
  }
  void send(int b, const hc::CanFrame& f) {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const hc::CanStatus s = bus[b].send(f);
      if (s == hc::CanStatus::kOk) return;
      usleep(100);
    }
    ADD_FAILURE() << "send failed on bus " << b;
  }
  // Sends the pending frames of every bus, one system call per bus when batching.
  void flush() {
    for (int b = 0; b < 4; ++b) {
      const int n = static_cast<int>(pending[b].size());
      int sent = 0;
      for (int attempt = 0; sent < n && attempt < 1000; ++attempt) {
        const int r = batch.send(bus[b].fd(), pending[b].data() + sent, n - sent);
        if (r > 0) sent += r;
        if (sent < n) usleep(100);
      }
      EXPECT_EQ(sent, n) << "bus " << b;
      pending[b].clear();
    }
  }
  // Receives into rx until `done()` or the timeout.
  template <class Done>
  bool receive_until(Done done, int64_t timeout_ns) {
    const int64_t end = hc::monotonic_ns() + timeout_ns;
    hc::SocketCanBus* buses[4] = {&bus[0], &bus[1], &bus[2], &bus[3]};
    while (!done()) {
      const int64_t left = end - hc::monotonic_ns();
      if (left <= 0) return false;
      bool ready[4] = {};
      if (hc::wait_any_readable(buses, 4, left, ready) != hc::CanStatus::kOk) continue;
      for (int b = 0; b < 4; ++b)
        if (ready[b]) (void)bus[b].poll_receive(rx[b]);
    }
    return true;
  }
  void clear() {
    for (auto& q : rx) q.clear();
  }
  int count(int b, uint32_t id) const {
    int n = 0;
    for (int i = 0; i < rx[b].size(); ++i) n += rx[b].at(i)->id == id;
    return n;
  }
};

bool all_booted(const Master& m) {
  for (const hc::NodeEntry& e : hc::bus_layout()) {
    bool seen = false;
    const hc::FrameQueue& q = m.rx[e.bus];
    for (int i = 0; i < q.size() && !seen; ++i)
      seen = q.at(i)->id == hc::cob_id_heartbeat(e.node_id) && q.at(i)->len == 1 &&
             q.at(i)->data[0] == 0;
    if (!seen) return false;
  }
  return true;
}

// One emulator process and the scripted master talking to it.
class Session {
 public:
  ~Session() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (!summary_.empty()) std::remove(summary_.c_str());
  }

  // Starts the emulator with `extra` options, waits for every boot-up, configures every node by
  // SDO and starts them.
  void boot(const std::vector<std::string>& extra) {
    const auto names = iface_names();
    ASSERT_TRUE(m.open(names)) << "cannot open the vcan interfaces (run through vcan-uml.sh)";
    char path[] = "/tmp/hrp4-emu-summary-XXXXXX";
    const int sfd = mkstemp(path);
    ASSERT_GE(sfd, 0);
    close(sfd);
    summary_ = path;
    const std::string ifaces = names[0] + " " + names[1] + " " + names[2] + " " + names[3];
    std::vector<std::string> args = {HRP4_JOINT_EMULATOR, "--can-ifaces", ifaces,
                                     "--summary",         summary_,       "--verbose"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = fork();
    ASSERT_GE(pid_, 0);
    if (pid_ == 0) {
      execv(HRP4_JOINT_EMULATOR, argv.data());
      _exit(127);
    }
    // NMT reset communication every 0.5 s until every node has said boot-up.
    hc::CanFrame nmt;
    ASSERT_EQ(hc::encode_nmt({hc::NmtCommand::kResetCommunication, 0}, nmt),
              hc::ProtocolStatus::kOk);
    bool booted = false;
    for (int attempt = 0; attempt < 60 && !booted; ++attempt) {
      m.clear();
      for (int b = 0; b < 4; ++b) m.send(b, nmt);
      booted = m.receive_until([&] { return all_booted(m); }, 500'000'000);
    }
    ASSERT_TRUE(booted);
    for (const hc::NodeEntry& e : hc::bus_layout()) {
      sdo(e.bus, e.node_id, 0x1017, 0, 100, 2);
      if (e.kind != hc::NodeKind::kDrive) continue;
      sdo(e.bus, e.node_id, 0x6065, 0, 20000, 4);
      sdo(e.bus, e.node_id, 0x1016, 1, 0x007F00FA, 4);
      sdo(e.bus, e.node_id, 0x6060, 0, 8, 1);
    }
    hc::CanFrame start;
    ASSERT_EQ(hc::encode_nmt({hc::NmtCommand::kStartRemoteNode, 0}, start),
              hc::ProtocolStatus::kOk);
    for (int b = 0; b < 4; ++b) m.send(b, start);
  }

  // An expedited download answered before the next.
  void sdo(int b, uint8_t node, uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
    hc::SdoRequest req;
    req.node_id = node;
    req.kind = hc::SdoRequestKind::kDownload;
    req.index = index;
    req.subindex = sub;
    req.size_bytes = size;
    req.value = value;
    hc::CanFrame f;
    ASSERT_EQ(hc::encode_sdo_request(req, f), hc::ProtocolStatus::kOk);
    m.clear();
    m.send(b, f);
    ASSERT_TRUE(
        m.receive_until([&] { return m.count(b, hc::cob_id_sdo_tx(node)) > 0; }, 2'000'000'000));
    for (int i = 0; i < m.rx[b].size(); ++i) {
      if (m.rx[b].at(i)->id != hc::cob_id_sdo_tx(node)) continue;
      hc::SdoResponse r;
      ASSERT_EQ(hc::decode_sdo_response(*m.rx[b].at(i), r), hc::ProtocolStatus::kOk);
      EXPECT_EQ(r.kind, hc::SdoResponseKind::kDownloadConfirmed) << std::hex << index;
    }
  }

  // Cycle c (1-based): RPDO1s (shutdown, switch on, then enable; targets = the first feedback),
  // the master's heartbeat every 20 cycles, SYNC; then waits until `done()` holds for what
  // arrived (by default: a TPDO1 of every node), at most 2 s.
  template <class Done>
  bool cycle(int c, Done done) {
    k = hc::next_sync_counter(k);
    const uint16_t cw = c == 1   ? hc::kControlwordShutdown
                        : c == 2 ? hc::kControlwordSwitchOn
                                 : hc::kControlwordEnableOperation;
    m.clear();
    const int64_t t0 = hc::monotonic_ns();
    for (const hc::NodeEntry& e : hc::bus_layout()) {
      if (e.kind != hc::NodeKind::kDrive) continue;
      hc::DriveRpdo1 pdo;
      pdo.sync_counter = k;
      pdo.controlword = cw;
      pdo.target_position_counts = target[e.bus][e.node_id];
      hc::CanFrame f;
      if (hc::encode_drive_rpdo1(e.node_id, pdo, f) != hc::ProtocolStatus::kOk) return false;
      m.pending[e.bus].push_back(f);
    }
    if (c % 20 == 1) {
      hc::CanFrame hb;
      (void)hc::encode_heartbeat({hc::kMasterNodeId, hc::NmtState::kOperational}, hb);
      for (int b = 0; b < 4; ++b) m.pending[b].push_back(hb);
    }
    hc::CanFrame s;
    (void)hc::encode_sync(k, s);
    for (int b = 0; b < 4; ++b) m.pending[b].push_back(s);  // last: the targets are there first
    m.flush();
    const bool ok = m.receive_until(done, 2'000'000'000);
    round_trip_ns.push_back(hc::monotonic_ns() - t0);
    if (c == 1) {
      for (const hc::NodeEntry& e : hc::bus_layout()) {
        const hc::CanFrame* f = find(e.bus, hc::cob_id_tpdo1(e.node_id));
        hc::DriveTpdo1 pdo;
        if (e.kind == hc::NodeKind::kDrive && f != nullptr &&
            hc::decode_drive_tpdo1(*f, e.node_id, hc::DriveLimits{}, pdo) ==
                hc::ProtocolStatus::kOk)
          target[e.bus][e.node_id] = pdo.position_actual_counts;
      }
    }
    return ok;
  }
  bool all_fed_back() const {
    for (const hc::NodeEntry& e : hc::bus_layout())
      if (m.count(e.bus, hc::cob_id_tpdo1(e.node_id)) == 0) return false;
    return true;
  }
  const hc::CanFrame* find(int b, uint32_t id, int nth = 0) const {
    for (int i = 0; i < m.rx[b].size(); ++i)
      if (m.rx[b].at(i)->id == id && nth-- == 0) return m.rx[b].at(i);
    return nullptr;
  }

  // NMT stop: the emulator ends; returns its summary JSON ("" on failure).
  std::string stop() {
    hc::CanFrame f;
    (void)hc::encode_nmt({hc::NmtCommand::kStopRemoteNode, 0}, f);
    for (int b = 0; b < 4; ++b) m.send(b, f);
    int status = 0;
    pid_t done = 0;
    for (int i = 0; i < 100 && done == 0; ++i) {
      done = waitpid(pid_, &status, WNOHANG);
      if (done == 0) usleep(100'000);
    }
    if (done == 0) return "";
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "";
    std::ifstream in(summary_);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  Master m;
  std::array<std::array<int32_t, 128>, 4> target{};
  uint8_t k = 0;
  std::vector<int64_t> round_trip_ns;

 private:
  pid_t pid_ = -1;
  std::string summary_;
};

TEST(EmulatorOverVcan, BootConfigureEnableAndRun200Cycles) {
  Session s;
  s.boot({});
  if (HasFatalFailure()) return;
  const int total = 203;
  for (int c = 1; c <= total; ++c) {
    ASSERT_TRUE(s.cycle(c, [&] { return s.all_fed_back(); })) << "cycle " << c;
    for (const hc::NodeEntry& e : hc::bus_layout()) {
      ASSERT_EQ(s.m.count(e.bus, hc::cob_id_tpdo1(e.node_id)), 1) << e.name;
      const hc::CanFrame& f = *s.find(e.bus, hc::cob_id_tpdo1(e.node_id));
      ASSERT_EQ(f.data[0], s.k);
      if (e.kind == hc::NodeKind::kDrive) {
        hc::DriveTpdo1 pdo;
        ASSERT_EQ(hc::decode_drive_tpdo1(f, e.node_id, hc::DriveLimits{}, pdo),
                  hc::ProtocolStatus::kOk);
        hc::Cia402State st;
        ASSERT_EQ(hc::decode_statusword(pdo.statusword, st), hc::ProtocolStatus::kOk);
        const hc::Cia402State want = c == 1   ? hc::Cia402State::kReadyToSwitchOn
                                     : c == 2 ? hc::Cia402State::kSwitchedOn
                                              : hc::Cia402State::kOperationEnabled;
        ASSERT_EQ(st, want) << e.name << " cycle " << c;
        // Holding: within 0.02 rad (834 counts) of the target once enabled.
        if (c > 3) {
          EXPECT_LE(std::abs(pdo.position_actual_counts - s.target[e.bus][e.node_id]), 834)
              << e.name;
        }
      } else if (e.kind == hc::NodeKind::kForceTorqueSensor) {
        hc::FtTpdo1 pdo;
        ASSERT_EQ(hc::decode_ft_tpdo1(f, hc::FtSensorRange{}, pdo), hc::ProtocolStatus::kOk);
        EXPECT_TRUE(pdo.valid);
      } else {
        hc::ImuTpdo1 pdo;
        ASSERT_EQ(hc::decode_imu_tpdo1(f, hc::ImuRange{}, pdo), hc::ProtocolStatus::kOk);
        EXPECT_TRUE(pdo.valid);
      }
    }
  }
  std::vector<int64_t> sorted = s.round_trip_ns;
  std::sort(sorted.begin(), sorted.end());
  std::printf("cycle round trip (RPDOs + SYNC -> all 39 TPDO1s): median %.0f us, max %.0f us\n",
              1e-3 * static_cast<double>(sorted[sorted.size() / 2]),
              1e-3 * static_cast<double>(sorted.back()));
  const std::string json = s.stop();
  ASSERT_FALSE(json.empty()) << "the emulator did not stop cleanly on NMT stop";
  std::printf("%s", json.c_str());
  EXPECT_NE(json.find("\"cycles\": 203,"), std::string::npos);
  EXPECT_NE(json.find("\"missed_commands\": 0,"), std::string::npos);
  EXPECT_NE(json.find("\"faults_raised\": 0,"), std::string::npos);
  const std::size_t p = json.find("\"base_min_height_m\": ");
  ASSERT_NE(p, std::string::npos);
  EXPECT_GT(std::strtod(json.c_str() + p + 21, nullptr), 0.6);
}

// The fault injections of the command line, seen on the real bus.
TEST(EmulatorOverVcan, FaultInjectionsShowOnTheBus) {
  Session s;
  s.boot({"--drop", "0:3@6", "--duplicate", "1:2@7", "--corrupt", "2:0x30@8", "--delay", "3:0x38@9",
          "--kill", "0:5@11", "--drive-fault", "1:4@12:2310", "--flood", "2:20@13+1"});
  if (HasFatalFailure()) return;
  for (int c = 1; c <= 15; ++c) {
    // Every node except the dropped / delayed / killed ones, then a short wait for extras.
    const auto expected = [&](int bus, uint8_t node) {
      if (bus == 0 && node == 3 && c == 6) return false;
      if (bus == 3 && node == 0x38 && c == 9) return false;
      if (bus == 0 && node == 5 && c >= 11) return false;
      return true;
    };
    const auto arrived = [&] {
      for (const hc::NodeEntry& e : hc::bus_layout())
        if (expected(e.bus, e.node_id) && s.find(e.bus, hc::cob_id_tpdo1(e.node_id)) == nullptr)
          return false;
      return true;
    };
    ASSERT_TRUE(s.cycle(c, arrived)) << "cycle " << c;
    (void)s.m.receive_until([] { return false; }, 20'000'000);  // stragglers
    SCOPED_TRACE(::testing::Message() << "cycle " << c);
    EXPECT_EQ(s.m.count(0, 0x183), c == 6 ? 0 : 1);
    EXPECT_EQ(s.m.count(1, 0x182), c == 7 ? 2 : 1);
    const hc::CanFrame* ft = s.find(2, 0x1B0);
    ASSERT_NE(ft, nullptr);
    hc::FtTpdo1 ftp;
    EXPECT_EQ(hc::decode_ft_tpdo1(*ft, hc::FtSensorRange{}, ftp) == hc::ProtocolStatus::kOk,
              c != 8);
    EXPECT_EQ(s.m.count(3, 0x1B8), c == 9 ? 0 : c == 10 ? 2 : 1);
    if (c == 10) {
      EXPECT_NE(s.find(3, 0x1B8)->data[0], s.k);  // the late one first: its old counter
    }
    EXPECT_EQ(s.m.count(0, 0x185), c >= 11 ? 0 : 1);
    EXPECT_EQ(s.m.count(1, 0x084), c == 12 ? 1 : 0);
    if (c >= 12) {
      hc::DriveTpdo1 pdo;
      ASSERT_EQ(hc::decode_drive_tpdo1(*s.find(1, 0x184), 4, hc::DriveLimits{}, pdo),
                hc::ProtocolStatus::kOk);
      EXPECT_EQ(pdo.statusword, 0x0218);
      EXPECT_EQ(pdo.error_code, 0x2310);
    }
    EXPECT_EQ(s.m.count(2, 0x001), c == 13 ? 20 : 0);
  }
  const std::string json = s.stop();
  ASSERT_FALSE(json.empty());
  // One injection of each kind (the summary is indented JSON: one key per line).
  for (const char* key : {"\"dropped\": 1,", "\"duplicated\": 1,", "\"corrupted\": 1,",
                          "\"delayed\": 1,", "\"flood_frames\": 20"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
  EXPECT_NE(json.find("\"faults_raised\": 1,"), std::string::npos) << json;
}

}  // namespace
