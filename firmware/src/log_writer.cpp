#include "firmware/log_writer.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <new>

namespace firmware {
namespace {

constexpr std::size_t kStdioBufferBytes = 1 << 16;
constexpr int kDrainBatch = 512;  // records per pass, so snapshots are not starved

// Appends comma-separated fields to a fixed buffer; remembers overflow instead of failing.
class Line {
 public:
  Line(char* buf, std::size_t size, int digits) : buf_(buf), size_(size), digits_(digits) {}

  void text(const char* s) {
    while (*s != '\0') put(*s++);
  }
  void name(const char* prefix, const char* n) {
    sep();
    if (prefix != nullptr) {
      text(prefix);
      put('_');
    }
    text(n);
  }
  void u(uint64_t v) {
    sep();
    char tmp[24];
    const auto res = std::to_chars(tmp, tmp + sizeof(tmp), v);
    append(tmp, res.ptr);
  }
  void i(long v) {
    sep();
    char tmp[24];
    const auto res = std::to_chars(tmp, tmp + sizeof(tmp), v);
    append(tmp, res.ptr);
  }
  void d(double v) {
    sep();
    if (std::isnan(v)) return text("nan");  // not "-nan": one spelling for readers
    if (std::isinf(v)) return text(v > 0 ? "inf" : "-inf");
    char tmp[40];
    const auto res = std::to_chars(tmp, tmp + sizeof(tmp), v, std::chars_format::general, digits_);
    append(tmp, res.ptr);
  }
  std::size_t finish() {
    put('\n');
    return ok_ ? len_ : 0;
  }
  void put_char(char c) { put(c); }

 private:
  void sep() {
    if (fields_++ > 0) put(',');
  }
  void append(const char* b, const char* e) {
    while (b != e) put(*b++);
  }
  void put(char c) {
    if (len_ + 1 >= size_) {  // keep room for a terminating '\0'
      ok_ = false;
      return;
    }
    buf_[len_++] = c;
    buf_[len_] = '\0';
  }

  char* buf_;
  std::size_t size_;
  int digits_;
  std::size_t len_ = 0;
  int fields_ = 0;
  bool ok_ = true;
};

// Header and row come from the same walk over the fields, so they cannot disagree.
struct HeaderVisitor {
  Line& line;
  void u(const char* prefix, const char* n, uint64_t) { line.name(prefix, n); }
  void d(const char* prefix, const char* n, double) { line.name(prefix, n); }
  template <class Pick>
  void e(const char* prefix, const char* n, uint64_t, Pick) {
    line.name(prefix, n);
  }
};
struct ValueVisitor {
  Line& line;
  const LogEnumNames* names;  // nullptr: enum columns as numbers
  void u(const char*, const char*, uint64_t v) { line.u(v); }
  void d(const char*, const char*, double v) { line.d(v); }
  // An enum column: its name from `pick(*names)` when there is one, else the number.
  template <class Pick>
  void e(const char* prefix, const char* n, uint64_t v, Pick pick) {
    if (names != nullptr) {
      const std::span<const std::string_view> list = pick(*names);
      if (v < list.size() && !list[v].empty()) {
        line.name(nullptr, "");
        for (const char c : list[v]) line.put_char(c == ',' || c == '\n' || c == '\r' ? '_' : c);
        return;
      }
    }
    u(prefix, n, v);
  }
};

template <class V>
void visit_record(const LogRecord& r, V& v) {
  v.u(nullptr, "tick", r.tick);
  v.d(nullptr, "time_s", r.time_s);
  v.e(nullptr, "phase", r.phase, [](const LogEnumNames& n) { return n.phase; });
  v.e(nullptr, "fsm_state", r.fsm_state, [](const LogEnumNames& n) { return n.fsm_state; });
  for (int k = 0; k < kLogContactSlots; ++k) {
    const char* p = kContactSlotNames[k];
    const ContactLog& c = r.contacts[k];
    v.u(p, "active", c.active);
    v.d(p, "target_fn_N", c.target_normal_force_N);
    v.d(p, "meas_fn_N", c.measured_normal_force_N);
    v.d(p, "meas_fx_N", c.measured_force_N[0]);
    v.d(p, "meas_fy_N", c.measured_force_N[1]);
    v.d(p, "meas_fz_N", c.measured_force_N[2]);
    v.d(p, "qp_fx_N", c.qp_force_N[0]);
    v.d(p, "qp_fy_N", c.qp_force_N[1]);
    v.d(p, "qp_fz_N", c.qp_force_N[2]);
    v.d(p, "x_m", c.position_m[0]);
    v.d(p, "y_m", c.position_m[1]);
    v.d(p, "z_m", c.position_m[2]);
  }
  v.d("com", "x_m", r.com_m[0]);
  v.d("com", "y_m", r.com_m[1]);
  v.d("com", "z_m", r.com_m[2]);
  v.d("com", "cmd_x_m", r.command_com_m[0]);
  v.d("com", "cmd_y_m", r.command_com_m[1]);
  v.d("com", "cmd_z_m", r.command_com_m[2]);
  v.d("com", "vx_mps", r.com_velocity_mps[0]);
  v.d("com", "vy_mps", r.com_velocity_mps[1]);
  v.d("com", "vz_mps", r.com_velocity_mps[2]);
  v.d("com", "target_vx_mps", r.com_target_velocity_mps[0]);
  v.d("com", "target_vy_mps", r.com_target_velocity_mps[1]);
  v.d("com", "target_vz_mps", r.com_target_velocity_mps[2]);
  v.u("region", "faces", r.region_faces);
  v.u("region", "vertices", r.region_vertices);
  v.u("region", "seq", r.region_sequence);
  v.d("region", "margin_m", r.region_margin_m);
  v.e("qp", "status", r.qp_status, [](const LogEnumNames& n) { return n.qp_status; });
  v.u("qp", "iterations", r.qp_iterations);
  v.u("qp", "active_set", r.qp_active_set);
  v.e(nullptr, "controller_status", r.controller_status,
      [](const LogEnumNames& n) { return n.controller_status; });
  v.e(nullptr, "estimator_status", r.estimator_status,
      [](const LogEnumNames& n) { return n.estimator_status; });
  v.d("t", "estimate_us", r.estimate_us);
  v.d("t", "region_us", r.region_us);
  v.d("t", "qp_us", r.qp_us);
  v.d("t", "total_us", r.total_us);
  v.u(nullptr, "overrun", r.overrun);
  v.e(nullptr, "detected_fault", r.detected_fault,
      [](const LogEnumNames& n) { return n.detected_fault; });
  v.d(nullptr, "box_x_m", r.box_x_m);
  v.d(nullptr, "base_error_m", r.base_position_error_m);
  v.d(nullptr, "base_z_m", r.base_height_m);
  v.d(nullptr, "foot_slip_m", r.foot_slip_m);
}

// Columns of a snapshot line before the vertex columns.
template <class V>
void visit_snapshot(const RegionSnapshot& s, uint64_t index, V& v) {
  v.u(nullptr, "snapshot", index);
  v.u(nullptr, "tick", s.tick);
  v.d(nullptr, "time_s", s.time_s);
  v.e(nullptr, "label", s.label, [](const LogEnumNames& n) { return n.snapshot_label; });
  v.u("region", "seq", s.region_sequence);
  v.u(nullptr, "vertex_count", s.vertex_count);
  v.d("com", "x_m", s.com_m[0]);
  v.d("com", "y_m", s.com_m[1]);
  v.d("com", "z_m", s.com_m[2]);
  for (int k = 0; k < kLogContactSlots; ++k) {
    v.d(kContactSlotNames[k], "fmin_N", s.force_bounds_N[k][0]);
    v.d(kContactSlotNames[k], "fmax_N", s.force_bounds_N[k][1]);
  }
}

std::string sanitized(std::string_view name) {
  std::string out(name);
  for (char& c : out) {
    if (c == ',' || c == ';' || c == '\n' || c == '\r') c = '_';
  }
  return out;
}

void write_list(std::FILE* f, const char* key, std::span<const std::string_view> names) {
  std::fprintf(f, "# %s: ", key);
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::fprintf(f, "%s%s", k == 0 ? "" : ";", sanitized(names[k]).c_str());
  }
  std::fputc('\n', f);
}

void write_metadata(std::FILE* f, const char* kind, const LogHeader& h, int digits) {
  std::fprintf(f, "# balance-log: %s 1\n", kind);
  std::fprintf(f, "# scenario: %s\n", sanitized(h.scenario).c_str());
  std::fprintf(f, "# backend: %s\n", sanitized(h.backend).c_str());
  char period[40];  // shortest text that reads back as the same double
  const auto res = std::to_chars(period, period + sizeof(period) - 1, h.period_s);
  *res.ptr = '\0';
  std::fprintf(f, "# period_s: %s\n", period);
  std::fprintf(f, "# contact_slots: rf;lf;rh;lh\n");
  write_list(f, "phases", h.phase_names);
  write_list(f, "fsm_states", h.fsm_state_names);
  write_list(f, "snapshot_labels", h.snapshot_labels);
  std::fprintf(f, "# double_digits: %d\n", digits);
}

std::FILE* open_buffered(const std::string& path, std::unique_ptr<char[]>& buffer) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return nullptr;
  if (!buffer) buffer.reset(new (std::nothrow) char[kStdioBufferBytes]);
  // Our own buffer: stdio then never allocates on the writer thread.
  if (buffer) std::setvbuf(f, buffer.get(), _IOFBF, kStdioBufferBytes);
  return f;
}

}  // namespace

const char* to_string(LogStatus status) {
  switch (status) {
    case LogStatus::kOk:
      return "ok";
    case LogStatus::kAlreadyStarted:
      return "already started";
    case LogStatus::kNotStarted:
      return "not started";
    case LogStatus::kBadConfig:
      return "bad config";
    case LogStatus::kOpenFailed:
      return "open failed";
    case LogStatus::kOutOfMemory:
      return "out of memory";
    case LogStatus::kWriteFailed:
      return "write failed";
  }
  return "unknown";
}

std::string snapshot_path_for(std::string_view log_path) {
  constexpr std::string_view kCsv = ".csv";
  std::string out(log_path);
  if (out.size() >= kCsv.size() && out.compare(out.size() - kCsv.size(), kCsv.size(), kCsv) == 0) {
    out.resize(out.size() - kCsv.size());
  }
  out += ".regions.csv";
  return out;
}

std::size_t format_log_header(char* buf, std::size_t size) {
  Line line(buf, size, 1);
  HeaderVisitor v{line};
  LogRecord dummy{};
  visit_record(dummy, v);
  return line.finish();
}

std::size_t format_log_record(const LogRecord& r, int double_digits, char* buf, std::size_t size) {
  return format_log_record(r, double_digits, nullptr, buf, size);
}

std::size_t format_log_record(const LogRecord& r, int double_digits, const LogEnumNames* names,
                              char* buf, std::size_t size) {
  Line line(buf, size, double_digits);
  ValueVisitor v{line, names};
  visit_record(r, v);
  return line.finish();
}

std::size_t format_snapshot_header(char* buf, std::size_t size) {
  Line line(buf, size, 1);
  HeaderVisitor v{line};
  RegionSnapshot dummy{};
  visit_snapshot(dummy, 0, v);
  line.name(nullptr, "vertex");
  line.name(nullptr, "x_m");
  line.name(nullptr, "y_m");
  return line.finish();
}

std::size_t format_snapshot_vertex(const RegionSnapshot& s, uint64_t index, int vertex,
                                   int double_digits, char* buf, std::size_t size,
                                   const LogEnumNames* names) {
  Line line(buf, size, double_digits);
  ValueVisitor v{line, names};
  visit_snapshot(s, index, v);
  const int count = s.vertex_count < kMaxSnapshotVertices ? s.vertex_count : kMaxSnapshotVertices;
  if (vertex >= 0 && vertex < count) {
    line.i(vertex);
    line.d(s.vertices_xy_m[vertex][0]);
    line.d(s.vertices_xy_m[vertex][1]);
  } else {  // no polygon (empty region): keep the snapshot's CoM and bounds anyway
    line.i(-1);
    line.d(std::nan(""));
    line.d(std::nan(""));
  }
  return line.finish();
}

LogWriter::LogWriter() = default;

LogWriter::~LogWriter() {
  if (thread_.joinable()) (void)stop();
}

LogStatus LogWriter::start(std::string_view path, const LogHeader& header,
                           const LogWriterConfig& config) {
  if (thread_.joinable()) return LogStatus::kAlreadyStarted;
  if (path.empty() || config.double_digits < 1 || config.double_digits > 17 ||
      config.idle_sleep_us < 0 || config.flush_period_ms < 0) {
    return LogStatus::kBadConfig;
  }
  if (!records_) records_.reset(new (std::nothrow) RecordRing);
  if (!snapshots_) snapshots_.reset(new (std::nothrow) SnapshotRing);
  if (!records_ || !snapshots_) return LogStatus::kOutOfMemory;
  records_->reset();
  snapshots_->reset();

  config_ = config;
  log_path_ = std::string(path);
  snapshot_path_ = snapshot_path_for(path);
  log_file_ = open_buffered(log_path_, log_buffer_);
  if (log_file_ == nullptr) return LogStatus::kOpenFailed;
  snapshot_file_ = open_buffered(snapshot_path_, snapshot_buffer_);
  if (snapshot_file_ == nullptr) {
    std::fclose(log_file_);
    log_file_ = nullptr;
    return LogStatus::kOpenFailed;
  }

  char line[kMaxLogLineChars];
  const bool annotated = config_.format == LogFormat::kAnnotated;
  if (annotated) write_metadata(log_file_, "records", header, config_.double_digits);
  std::fwrite(line, 1, format_log_header(line, sizeof(line)), log_file_);
  if (annotated) write_metadata(snapshot_file_, "region-snapshots", header, config_.double_digits);
  std::fwrite(line, 1, format_snapshot_header(line, sizeof(line)), snapshot_file_);
  row_names_ = annotated ? nullptr : copy_names(header);

  records_written_.store(0);
  snapshots_written_.store(0);
  write_failed_ = false;
  final_ = LogStats{};
  stopping_.store(false);
  thread_ = std::thread(&LogWriter::run, this);
  running_.store(true, std::memory_order_release);
  return LogStatus::kOk;
}

// Owned copies of the header's enum names (configure time: allocates), and the views into them
// the writer thread formats rows with.
const LogEnumNames* LogWriter::copy_names(const LogHeader& h) {
  const std::span<const std::string_view> lists[] = {h.phase_names,
                                                     h.fsm_state_names,
                                                     h.qp_status_names,
                                                     h.controller_status_names,
                                                     h.estimator_status_names,
                                                     h.detected_fault_names,
                                                     h.snapshot_labels};
  names_storage_.clear();
  for (const auto& list : lists)
    for (const std::string_view n : list) names_storage_.emplace_back(n);
  name_views_.assign(names_storage_.begin(), names_storage_.end());
  std::span<const std::string_view>* fields[] = {&names_.phase,
                                                 &names_.fsm_state,
                                                 &names_.qp_status,
                                                 &names_.controller_status,
                                                 &names_.estimator_status,
                                                 &names_.detected_fault,
                                                 &names_.snapshot_label};
  std::size_t at = 0;
  for (std::size_t k = 0; k < std::size(lists); ++k) {
    *fields[k] = std::span<const std::string_view>(name_views_.data() + at, lists[k].size());
    at += lists[k].size();
  }
  return &names_;
}

bool LogWriter::push(const LogRecord& record) {
  if (!running_.load(std::memory_order_acquire)) return false;
  return records_->push(record);
}

bool LogWriter::push_snapshot(const RegionSnapshot& snapshot) {
  if (!running_.load(std::memory_order_acquire)) return false;
  return snapshots_->push(snapshot);
}

bool LogWriter::drain_once() {
  char line[kMaxLogLineChars];
  bool any = false;
  LogRecord r;
  for (int k = 0; k < kDrainBatch && records_->pop(r); ++k) {
    any = true;
    const std::size_t n =
        format_log_record(r, config_.double_digits, row_names_, line, sizeof(line));
    if (n == 0 || std::fwrite(line, 1, n, log_file_) != n) write_failed_ = true;
    records_written_.fetch_add(1, std::memory_order_relaxed);
  }
  // Snapshots are rare: drain them all.
  RegionSnapshot s;
  while (snapshots_->pop(s)) {
    any = true;
    const uint64_t index = snapshots_written_.load(std::memory_order_relaxed);
    const int lines = s.vertex_count > 0 ? s.vertex_count : 1;
    for (int vtx = 0; vtx < lines && vtx < kMaxSnapshotVertices; ++vtx) {
      const std::size_t n = format_snapshot_vertex(s, index, vtx, config_.double_digits, line,
                                                   sizeof(line), row_names_);
      if (n == 0 || std::fwrite(line, 1, n, snapshot_file_) != n) write_failed_ = true;
    }
    snapshots_written_.store(index + 1, std::memory_order_relaxed);
  }
  return any;
}

void LogWriter::run() {
  using Clock = std::chrono::steady_clock;
  auto last_flush = Clock::now();
  for (;;) {
    // Read the flag before draining: everything pushed before stop() is then drained.
    const bool stopping = stopping_.load(std::memory_order_acquire);
    const bool any = drain_once();
    if (stopping && !any) break;
    const auto now = Clock::now();
    if (now - last_flush >= std::chrono::milliseconds(config_.flush_period_ms)) {
      if (std::fflush(log_file_) != 0 || std::fflush(snapshot_file_) != 0) write_failed_ = true;
      last_flush = now;
    }
    if (!any) std::this_thread::sleep_for(std::chrono::microseconds(config_.idle_sleep_us));
  }
}

LogStatus LogWriter::stop() {
  if (!thread_.joinable()) return LogStatus::kNotStarted;
  running_.store(false, std::memory_order_release);
  stopping_.store(true, std::memory_order_release);
  thread_.join();

  final_.records_written = records_written_.load();
  final_.records_dropped = records_->dropped();
  final_.snapshots_written = snapshots_written_.load();
  final_.snapshots_dropped = snapshots_->dropped();
  if (config_.format == LogFormat::kAnnotated) {
    std::fprintf(log_file_, "# records_written: %llu\n# records_dropped: %llu\n",
                 static_cast<unsigned long long>(final_.records_written),
                 static_cast<unsigned long long>(final_.records_dropped));
    std::fprintf(snapshot_file_, "# snapshots_written: %llu\n# snapshots_dropped: %llu\n",
                 static_cast<unsigned long long>(final_.snapshots_written),
                 static_cast<unsigned long long>(final_.snapshots_dropped));
  }
  if (std::ferror(log_file_) != 0 || std::ferror(snapshot_file_) != 0) write_failed_ = true;
  if (std::fclose(log_file_) != 0) write_failed_ = true;
  if (std::fclose(snapshot_file_) != 0) write_failed_ = true;
  log_file_ = nullptr;
  snapshot_file_ = nullptr;
  final_.write_failed = write_failed_;
  return write_failed_ ? LogStatus::kWriteFailed : LogStatus::kOk;
}

LogStats LogWriter::stats() const {
  if (thread_.joinable() && records_ && snapshots_) {
    LogStats live;
    live.records_written = records_written_.load(std::memory_order_relaxed);
    live.records_dropped = records_->dropped();
    live.snapshots_written = snapshots_written_.load(std::memory_order_relaxed);
    live.snapshots_dropped = snapshots_->dropped();
    return live;
  }
  return final_;
}

}  // namespace firmware
