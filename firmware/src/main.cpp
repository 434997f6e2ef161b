// hrp4-controller: runs one of the paper's experiments (section V) through the HAL at 5 ms,
// prints a one-screen summary, and optionally writes it as JSON and plots the log.
// Flags: firmware/include/firmware/cli_options.hpp (or --help).
// Exit code: 0 completed, 1 fault or failure (a detected fault: after the safe behaviour, with
// the summary; configure / activate: summary not written), 2 bad arguments (including a log
// directory or summary file that cannot be created), 128 + signal number when SIGINT (130) or
// SIGTERM (143) ended the run (between two ticks: log flushed, summary printed and written).
#include <fcntl.h>
#include <malloc.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "firmware/backend_factory.hpp"
#include "firmware/cli_options.hpp"
#include "firmware/control_loop.hpp"
#include "firmware/summary_json.hpp"
#include "hal/can/bus_budget.hpp"
#include "hrp4/data_dir.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

// Set by the signal handler, read by the loop between ticks (LoopConfig::stop_request).
std::atomic<bool> g_stop_request{false};
volatile sig_atomic_t g_stop_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free);  // async-signal-safe

void on_stop_signal(int sig) {
  g_stop_signal = sig;
  g_stop_request.store(true, std::memory_order_relaxed);
}

// SIGINT and SIGTERM end the run at the next tick; SA_RESETHAND: a second one kills as usual.
void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// A one-line progress display on a terminal (stderr, only when it is one): scenario time,
// real-time ratio and the minimum balance margin so far, rewritten twice a second with '\r'.
class ProgressLine {
 public:
  ProgressLine(const firmware::LoopProgress& progress, double duration_s)
      : progress_(progress), duration_s_(duration_s) {
    if (isatty(STDERR_FILENO) == 1) thread_ = std::thread([this] { run(); });
  }
  ~ProgressLine() { stop(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  void stop() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
    if (printed_) std::fputs("\r\033[K", stderr);  // erase the line
  }

 private:
  void run() {
    using Clock = std::chrono::steady_clock;
    Clock::time_point start{};
    double start_t_s = 0.0;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(500), [this] { return stopping_; })) {
      if (!progress_.active.load(std::memory_order_relaxed)) continue;
      const double t_s =
          static_cast<double>(progress_.ticks.load(std::memory_order_relaxed)) * firmware::kPeriodS;
      if (start == Clock::time_point{}) {  // the ratio is measured from this first look on
        start = Clock::now();
        start_t_s = t_s;
        continue;
      }
      const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
      const double margin_m = progress_.min_margin_m.load(std::memory_order_relaxed);
      char margin[32] = "-";
      if (margin_m < 1e9) std::snprintf(margin, sizeof margin, "%.1f mm", 1e3 * margin_m);
      std::fprintf(stderr, "\r\033[Kt %6.2f / %.2f s   realtime %5.2f x   min margin %s", t_s,
                   duration_s_, wall_s > 0.0 ? (t_s - start_t_s) / wall_s : 0.0, margin);
      std::fflush(stderr);
      printed_ = true;
    }
  }
  const firmware::LoopProgress& progress_;
  double duration_s_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  bool printed_ = false;
  std::thread thread_;
};

// Runs argv[0] (searched on PATH when it has no '/') and waits; the exit status, or -1 if it
// could not be started or did not exit normally. quiet: stdout and stderr to /dev/null.
int run_program(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  std::fflush(nullptr);  // our buffered output before the child's
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The first interpreter that can import matplotlib: $BALANCE_PYTHON, python3 on PATH (may be a
// pyenv or venv one without it), then Debian's. Empty if none.
std::string python_with_matplotlib() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("BALANCE_PYTHON"); env != nullptr && *env != '\0')
    candidates.emplace_back(env);
  candidates.emplace_back("python3");
  candidates.emplace_back("/usr/bin/python3");
  for (const std::string& py : candidates)
    if (run_program({py, "-c", "import matplotlib"}, true) == 0) return py;
  return {};
}

// Plots the log into dir with the installed scripts/plot-log.py (hrp4/data_dir.hpp); false (with a
// message on stderr) when it could not.
bool plot_log(const std::string& log_path, const std::string& dir) {
  const std::string script = hrp4::data_path("scripts/plot-log.py");
  std::error_code ec;
  if (!fs::exists(script, ec)) {
    std::fprintf(stderr, "hrp4-controller: plots: %s not found\n", script.c_str());
    return false;
  }
  if (!fs::exists(log_path, ec)) {
    std::fprintf(stderr, "hrp4-controller: plots: no log at %s\n", log_path.c_str());
    return false;
  }
  const std::string py = python_with_matplotlib();
  if (py.empty()) {
    std::fprintf(stderr,
                 "hrp4-controller: plots: no python3 with matplotlib (tried $BALANCE_PYTHON, "
                 "python3, /usr/bin/python3)\n");
    return false;
  }
  const int rc = run_program({py, script, log_path, "--out", dir}, false);
  if (rc != 0) {
    std::fprintf(stderr, "hrp4-controller: plots: %s %s failed (exit %d)\n", py.c_str(),
                 script.c_str(), rc);
    return false;
  }
  std::printf("plots         %s/*.png\n", dir.c_str());
  return true;
}

void print_extra(const firmware::LoopSummary& s) {
  if (s.wall_time_s > 0.0)
    std::printf("realtime      %.2f x (%.2f s simulated in %.2f s wall)\n",
                s.time_s / s.wall_time_s, s.time_s, s.wall_time_s);
  if (s.ground_truth)
    std::printf(
        "fell          %s (base min height %.3f m, foot slip max %.1f mm); CoM outside "
        "region %d ticks\n",
        s.fell ? "YES" : "no", s.base_height_min_m < 1e9 ? s.base_height_min_m : 0.0,
        1e3 * s.foot_slip_max_m, s.com_outside_region_ticks);
  else
    std::printf(
        "fell          %s (estimated base min height %.3f m; slip: see the simulator's "
        "summary); CoM outside region %d ticks\n",
        s.fell ? "YES" : "no", s.base_height_min_m < 1e9 ? s.base_height_min_m : 0.0,
        s.com_outside_region_ticks);
}

// The process's resident set (VmRSS of /proc/self/status) in kB; -1 where there is none.
long resident_kb() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return -1;
  char line[256];
  long kb = -1;
  while (std::fgets(line, sizeof line, f) != nullptr)
    if (std::sscanf(line, "VmRSS: %ld kB", &kb) == 1) break;
  std::fclose(f);
  return kb;
}

// --repeat: one line per run, for soak runs (scripts/soak.py reads it): the outcome, the
// deadline and log figures, the estimator's base position error against the simulator at the
// run's last tick, and the process's memory with this run's loop and backend still alive: the
// resident set, and the bytes the allocator has handed out and not got back (glibc's mallinfo2:
// the main arena, where the main thread's configure allocates, and the mmap-ed blocks).
void print_run_line(int run, int runs, const firmware::ControlLoop& loop, firmware::LoopStatus st) {
  const firmware::LoopSummary& s = loop.summary();
  const struct mallinfo2 heap = mallinfo2();
  std::printf(
      "run %d/%d: outcome %s sim_s %.3f wall_s %.3f ticks %llu overruns %d tick_max_us %.1f "
      "log_dropped %llu fell %d base_error_end_mm %.3f rss_kB %ld heap_in_use_B %zu\n",
      run, runs, firmware::to_string(st), s.time_s, s.wall_time_s,
      static_cast<unsigned long long>(s.ticks), s.overruns, s.tick_max_us,
      static_cast<unsigned long long>(s.log_records_dropped), s.fell ? 1 : 0,
      1e3 * loop.last_record().base_position_error_m, resident_kb(), heap.uordblks + heap.hblkhd);
  std::fflush(stdout);
}

// The log directory exists (created) and the summary file can be written; the reason on stderr
// otherwise.
bool output_places_writable(const firmware::CliOptions& options) {
  std::error_code ec;
  fs::create_directories(options.log_dir, ec);
  if (ec || !fs::is_directory(options.log_dir)) {
    std::fprintf(stderr, "hrp4-controller: --log %s: cannot create the directory (%s)\n",
                 options.log_dir.c_str(), ec ? ec.message().c_str() : "not a directory");
    return false;
  }
  if (!options.summary_path.empty()) {
    std::FILE* f = std::fopen(options.summary_path.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "hrp4-controller: --summary %s: %s\n", options.summary_path.c_str(),
                   std::strerror(errno));
      return false;
    }
    std::fclose(f);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  firmware::CliOptions options;
  const firmware::CliResult parsed = firmware::parse_cli(argc, argv, options);
  if (parsed.status == firmware::CliStatus::kHelp) {
    std::fputs(firmware::usage_text().c_str(), stdout);
    return 0;
  }
  if (parsed.status == firmware::CliStatus::kVersion) {
    std::printf("%s\n", firmware::version_text().c_str());
    return 0;
  }
  if (parsed.status == firmware::CliStatus::kBusBudget) {
    char table[4096];
    std::size_t written = 0;
    if (hal::can::write_bus_budget_table(hal::can::BusTiming{}, table, sizeof table, written) !=
        hal::can::ProtocolStatus::kOk) {
      std::fputs("hrp4-controller: the bus budget table does not fit its buffer\n", stderr);
      return 1;
    }
    std::fwrite(table, 1, written, stdout);
    return 0;
  }
  if (parsed.status != firmware::CliStatus::kOk) {
    std::fprintf(stderr, "hrp4-controller: %s\nRun with --help for the options.\n",
                 parsed.message.c_str());
    return 2;
  }
  options.loop.stop_request = &g_stop_request;
  firmware::LoopConfig& config = options.loop;

  // Output places first: a typo in a path should not cost a whole run.
  if (!output_places_writable(options)) return 2;

  // The model, the backend it chose, and the loop over that backend. The loop's workspace is
  // large (controller, regions): on the heap.
  auto robot = std::make_unique<firmware::RobotModel>();
  // --robot DIR: a folder that does not load is a bad argument (the reason is on stderr), and so
  // is a robot the CAN backend's bus layout does not cover.
  if (firmware::load_robot_model(*robot, config.robot_dir) != firmware::LoopStatus::kOk) return 2;
  if (config.backend == firmware::Backend::kCan && !firmware::can_backend_supports(robot->model)) {
    std::fprintf(stderr,
                 "hrp4-controller: --backend can: the CAN bus layout (hal/can/bus_layout.hpp) is "
                 "HRP-4's; robot '%s' is not supported over CAN\n",
                 robot->config.name.c_str());
    return 2;
  }
  // The robot's scene geometry replaces the scenario file's (robot_model.hpp); --perturb's
  // hand-target offsets stay on top of it.
  firmware::apply_robot_scene(*robot, config.scenario.settings);
  firmware::apply_perturbation_targets(config.perturbation, config.scenario.settings);
  install_stop_handlers();
  // --repeat N: each run from a fresh start (a new backend, its world at the scenario's start,
  // and a new loop) in this process; the last one is summarised. A run that does not complete
  // ends the series. (The scenarios cannot be chained: each script starts from half-sitting
  // with the table and the box where the robot's scene puts them.)
  firmware::BackendInstance backend;
  std::unique_ptr<firmware::ControlLoop> loop;
  firmware::LoopStatus st = firmware::LoopStatus::kOk;
  const std::string log_path = config.log_path;
  for (int run = 1; run <= options.repeat; ++run) {
    // Each run its own log: DIR/<scenario>.run<k>.csv (its region snapshots next to it).
    if (options.repeat > 1 && !log_path.empty())
      config.log_path =
          log_path.substr(0, log_path.size() - 4) + ".run" + std::to_string(run) + ".csv";
    loop.reset();
    backend = firmware::BackendInstance{};
    // The previous run's freed blocks back to the system: glibc keeps freed pages resident, and
    // the next run's workspace, placed elsewhere in the heap, would touch other pages, so each
    // run's resident set would add to the last's without one more byte allocated.
    if (run > 1) (void)malloc_trim(0);
    loop = std::make_unique<firmware::ControlLoop>();
    st = firmware::make_backend(config, *robot, backend);
    if (st != firmware::LoopStatus::kOk) break;
    ProgressLine progress(loop->progress(), config.duration_cap_s > 0.0
                                                ? config.duration_cap_s
                                                : firmware::scenario_duration_s(config.scenario));
    st = loop->run(config, *robot, backend.ports());
    progress.stop();
    if (options.repeat > 1) print_run_line(run, options.repeat, *loop, st);
    if (st != firmware::LoopStatus::kDone) break;
  }
  firmware::LoopSummary summary = loop->summary();
  summary.outcome = st;  // configure / activate failures never reach finish()
  const bool ran = st == firmware::LoopStatus::kDone || st == firmware::LoopStatus::kHalFault ||
                   st == firmware::LoopStatus::kSafeStop ||
                   st == firmware::LoopStatus::kInterrupted;
  if (ran) {
    firmware::print_summary(summary, config);
    print_extra(summary);
  } else {
    std::fprintf(stderr, "hrp4-controller: %s\n", firmware::to_string(st));
  }

  bool ok = st == firmware::LoopStatus::kDone || st == firmware::LoopStatus::kInterrupted;
  if (!options.summary_path.empty()) {
    if (firmware::write_summary_json(options.summary_path, summary, config)) {
      if (ran) std::printf("summary       %s\n", options.summary_path.c_str());
    } else {
      std::fprintf(stderr, "hrp4-controller: --summary %s: %s\n", options.summary_path.c_str(),
                   std::strerror(errno));
      ok = false;
    }
  }
  // Plots are for people: their failure is reported but does not change the outcome.
  if (options.plots && ran) (void)plot_log(config.log_path, options.log_dir);
  std::fflush(stdout);
  if (ok && st == firmware::LoopStatus::kInterrupted) return 128 + g_stop_signal;
  return ok ? 0 : 1;
}
