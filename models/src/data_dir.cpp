#include "hrp4/data_dir.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>

namespace hrp4 {
namespace {

constexpr const char* kShareSuffix = "/share/hrp4_balance";
constexpr int kParentsSearched = 3;

bool is_directory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Directory of the running executable (symlinks resolved by the kernel); empty if unknown.
std::string executable_dir() {
  char buffer[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return {};
  std::string path(buffer, static_cast<std::size_t>(n));
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return {};
  path.resize(slash == 0 ? 1 : slash);
  return path;
}

std::string parent_of(const std::string& dir) {
  const std::size_t slash = dir.rfind('/');
  if (slash == std::string::npos || slash == 0) return {};
  return dir.substr(0, slash);
}

struct Lookup {
  std::string found;     // the data directory, or empty
  std::string expected;  // where an installed program looks (for messages)
};

Lookup find_data_dir() {
  Lookup lookup;
  if (const char* env = std::getenv("HRP4_BALANCE_DATA_DIR"); env != nullptr && *env != '\0') {
    lookup.found = lookup.expected = env;
    return lookup;
  }
  const std::string exe_dir = executable_dir();
  lookup.expected = parent_of(exe_dir) + kShareSuffix;
  std::string dir = exe_dir;
  for (int level = 0; level <= kParentsSearched; ++level) {
    const std::string parent = parent_of(dir);
    if (parent.empty()) break;
    if (const std::string candidate = parent + kShareSuffix; is_directory(candidate)) {
      lookup.found = candidate;
      return lookup;
    }
    dir = parent;
  }
  return lookup;
}

const Lookup& lookup() {
  static const Lookup result = find_data_dir();
  return result;
}

}  // namespace

const std::string& data_dir() { return lookup().found; }

std::string data_path(std::string_view relative) {
  const Lookup& l = lookup();
  std::string path = l.found.empty() ? l.expected : l.found;
  path += '/';
  path += relative;
  return path;
}

}  // namespace hrp4
