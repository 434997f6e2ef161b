#pragma once
// Minimal reader of the log CSVs for the tests: "# key: value" lines, one header line, rows.
// Written independently of the writer (plain string splitting + strtod).
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace firmware::test {

struct Csv {
  std::map<std::string, std::string> meta;  // from "# key: value" lines (before and after)
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  bool ok = false;

  [[nodiscard]] int column(const std::string& name) const {
    for (std::size_t k = 0; k < columns.size(); ++k) {
      if (columns[k] == name) return static_cast<int>(k);
    }
    return -1;
  }
};

inline std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  for (char c : line) {
    if (c == sep) {
      out.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  out.push_back(field);
  return out;
}

inline Csv read_csv(const std::string& path) {
  Csv csv;
  std::ifstream in(path);
  if (!in) return csv;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string key = line.substr(1, colon - 1);
        std::string value = line.substr(colon + 1);
        while (!key.empty() && key.front() == ' ') key.erase(key.begin());
        while (!value.empty() && value.front() == ' ') value.erase(value.begin());
        csv.meta[key] = value;
      }
      continue;
    }
    if (!header) {
      csv.columns = split(line, ',');
      header = true;
    } else {
      csv.rows.push_back(split(line, ','));
    }
  }
  csv.ok = header;
  return csv;
}

// Strict parse: the whole field must be a number ("nan", "inf" accepted).
inline bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

inline bool parse_u64(const std::string& s, unsigned long long& out) {
  if (s.empty() || s[0] == '-') return false;
  char* end = nullptr;
  out = std::strtoull(s.c_str(), &end, 10);
  return end == s.c_str() + s.size();
}

// The data lines of a log (header line first), each without its wall-clock timing columns
// ("t_*_us": not reproducible), cells joined by ','. For run-to-run comparisons.
inline std::vector<std::string> log_without_timing(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  std::vector<bool> drop;
  while (std::getline(in, line)) {
    if (line.rfind('#', 0) == 0) continue;
    const std::vector<std::string> cells = split(line, ',');
    if (drop.empty())
      for (const std::string& c : cells)
        drop.push_back(c.rfind("t_", 0) == 0 && c.size() > 3 && c.substr(c.size() - 3) == "_us");
    std::string kept;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i >= drop.size() || !drop[i]) kept += cells[i] + ",";
    lines.push_back(kept);
  }
  return lines;
}

}  // namespace firmware::test
