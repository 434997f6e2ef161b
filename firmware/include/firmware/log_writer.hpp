#pragma once
// Writes the control loop's log to CSV from a background thread.
//
// start() (configure time: opens the files, allocates the rings and stdio buffers, starts the
// thread) -> push()/push_snapshot() from the control thread each tick (wait-free, no
// allocation, no system call; a full ring drops the record and counts it) -> stop() (joins the
// thread after it drained both rings, flushes, closes, reports the counts).
//
// Files (both '.'-decimal, comma-separated, locale-independent via std::to_chars):
//   <path>                 "# key: value" metadata lines, one column header line, one line
//                          per LogRecord, then "# records_written: N" / "# records_dropped: N".
//   snapshot_path(<path>)  <path> with ".csv" replaced by ".regions.csv" (or that suffix
//                          appended): same layout, one line per polygon vertex of each
//                          RegionSnapshot (a snapshot with no vertex gets one line, vertex -1,
//                          x/y nan), columns listed by format_snapshot_header().
// Doubles are written with LogWriterConfig::double_digits significant digits (%.9g by default;
// 17 round-trips exactly); NaN as "nan", infinities as "inf" / "-inf".
// LogFormat::kPlotJuggler (LogWriterConfig::format): the same two files with no "#" line at
// all (one header line, then the rows: what PlotJuggler's CSV loader and other plain CSV
// readers expect) and the enum columns (phase, fsm_state, qp_status, controller_status,
// estimator_status, detected_fault, label) as their names from LogHeader (the number when a name is
// missing). scripts/plot-log.py reads the default, annotated format (it needs the metadata).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "firmware/log_format.hpp"
#include "firmware/log_record.hpp"
#include "firmware/log_ring.hpp"

namespace firmware {

inline constexpr std::size_t kLogRingCapacity = 4096;     // 20 s of 5 ms ticks
inline constexpr std::size_t kSnapshotRingCapacity = 64;  // 64 x ~5 kB
inline constexpr std::size_t kMaxLogLineChars = 4096;     // one CSV line, with margin

enum class LogStatus : uint8_t {
  kOk,
  kAlreadyStarted,  // start() while running
  kNotStarted,      // stop() while not running
  kBadConfig,       // double_digits outside [1, 17], empty path
  kOpenFailed,      // a file could not be created
  kOutOfMemory,     // the rings or buffers could not be allocated
  kWriteFailed,     // stop(): a write or the final flush failed (disk full, ...)
};

[[nodiscard]] const char* to_string(LogStatus status);

// Metadata written once as "# key: value" lines. Names must not contain line breaks; ',' and
// ';' in names are replaced by '_' (lists are ';'-separated).
struct LogHeader {
  std::string_view scenario;                          // e.g. "box-push-12.5kg"
  std::string_view backend;                           // e.g. "sim", "hrp4"
  double period_s = 0.005;                            // control period
  std::span<const std::string_view> phase_names;      // index = LogRecord::phase
  std::span<const std::string_view> fsm_state_names;  // index = LogRecord::fsm_state
  std::span<const std::string_view> snapshot_labels;  // index = RegionSnapshot::label
  // Names of the other enum columns, for LogFormat::kPlotJuggler (empty: numbers).
  std::span<const std::string_view> qp_status_names;          // index = LogRecord::qp_status
  std::span<const std::string_view> controller_status_names;  // LogRecord::controller_status
  std::span<const std::string_view> estimator_status_names;   // LogRecord::estimator_status
  std::span<const std::string_view> detected_fault_names;     // LogRecord::detected_fault
};

// The names an enum column is written with (kPlotJuggler); an empty span: the number.
struct LogEnumNames {
  std::span<const std::string_view> phase, fsm_state, qp_status, controller_status,
      estimator_status, detected_fault, snapshot_label;
};

struct LogWriterConfig {
  LogFormat format = LogFormat::kAnnotated;
  int double_digits = 9;      // significant digits of doubles; 17 = exact round trip
  int idle_sleep_us = 2000;   // writer's sleep when both rings are empty
  int flush_period_ms = 500;  // the writer flushes stdio at least this often
};

struct LogStats {
  uint64_t records_written = 0;
  uint64_t records_dropped = 0;  // push() found the ring full
  uint64_t snapshots_written = 0;
  uint64_t snapshots_dropped = 0;
  bool write_failed = false;
};

class LogWriter {
 public:
  LogWriter();
  ~LogWriter();  // stops if still running
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  // Configure time (allocates). Restartable after stop().
  [[nodiscard]] LogStatus start(std::string_view path, const LogHeader& header,
                                const LogWriterConfig& config = {});
  // Control thread (the single producer). False if not running or the ring is full.
  [[nodiscard]] bool push(const LogRecord& record);
  [[nodiscard]] bool push_snapshot(const RegionSnapshot& snapshot);
  // Call after the control thread stopped pushing. Drains, flushes, closes; stats() then holds
  // the final counts (also written at the end of the log file).
  [[nodiscard]] LogStatus stop();

  [[nodiscard]] bool running() const { return running_.load(std::memory_order_acquire); }
  // Final counts after stop(); live (approximate) counts while running.
  [[nodiscard]] LogStats stats() const;
  [[nodiscard]] const std::string& log_path() const { return log_path_; }
  [[nodiscard]] const std::string& snapshot_path() const { return snapshot_path_; }

 private:
  using RecordRing = LogRing<LogRecord, kLogRingCapacity>;
  using SnapshotRing = LogRing<RegionSnapshot, kSnapshotRingCapacity>;

  void run();
  bool drain_once();
  const LogEnumNames* copy_names(const LogHeader& header);

  std::unique_ptr<RecordRing> records_;
  std::unique_ptr<SnapshotRing> snapshots_;
  std::unique_ptr<char[]> log_buffer_, snapshot_buffer_;  // stdio buffers
  std::FILE* log_file_ = nullptr;
  std::FILE* snapshot_file_ = nullptr;
  std::string log_path_, snapshot_path_;
  LogWriterConfig config_;
  std::thread thread_;
  std::atomic<bool> running_{false};   // producer may push
  std::atomic<bool> stopping_{false};  // writer: drain and exit
  std::atomic<uint64_t> records_written_{0}, snapshots_written_{0};
  bool write_failed_ = false;  // writer thread only until joined
  // kPlotJuggler: the enum names, copied at start() (views into names_storage_).
  std::vector<std::string> names_storage_;
  std::vector<std::string_view> name_views_;
  LogEnumNames names_{};
  const LogEnumNames* row_names_ = nullptr;  // nullptr: enums as numbers
  LogStats final_{};
};

// The snapshot file that belongs to a log file (see the top of this file).
[[nodiscard]] std::string snapshot_path_for(std::string_view log_path);

// Formatting, exposed for tests and tools. Each writes one line with its '\n' into buf and
// returns its length, or 0 if buf is too small. None allocates.
[[nodiscard]] std::size_t format_log_header(char* buf, std::size_t size);
[[nodiscard]] std::size_t format_log_record(const LogRecord& r, int double_digits, char* buf,
                                            std::size_t size);
// With enum columns as names (names == nullptr: as numbers, the function above).
[[nodiscard]] std::size_t format_log_record(const LogRecord& r, int double_digits,
                                            const LogEnumNames* names, char* buf, std::size_t size);
[[nodiscard]] std::size_t format_snapshot_header(char* buf, std::size_t size);
// Vertex line `vertex` (0 <= vertex < max(1, s.vertex_count)) of snapshot number `index`.
[[nodiscard]] std::size_t format_snapshot_vertex(const RegionSnapshot& s, uint64_t index,
                                                 int vertex, int double_digits, char* buf,
                                                 std::size_t size,
                                                 const LogEnumNames* names = nullptr);

}  // namespace firmware
