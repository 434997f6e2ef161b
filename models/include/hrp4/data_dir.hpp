#pragma once
// Where the installed data lives (robot descriptions, the plot script): share/hrp4_balance/ of
// the prefix the running program was installed into, found at run time from the program's own
// location, so that a prefix still works after it is moved. Configure time only (allocates
// once, on the first call).
//
// Search order: $HRP4_BALANCE_DATA_DIR if set and non-empty; else, for the directory D of the
// running executable (/proc/self/exe) and up to three of its parents, D/../share/hrp4_balance
// (installed: <prefix>/bin/../share/hrp4_balance; build tree: <build>/share/hrp4_balance, a
// mirror of the source data made at configure time, for programs one or more levels below
// <build>). The first directory that exists wins.
#include <string>
#include <string_view>

namespace hrp4 {

// The data directory, without a trailing '/'; empty if none was found.
[[nodiscard]] const std::string& data_dir();

// data_dir() + "/" + relative (e.g. "models/hrp4/hrp4.urdf"). If no data directory was found,
// the path where an installed program would have looked, so that "not found" messages name it.
[[nodiscard]] std::string data_path(std::string_view relative);

}  // namespace hrp4
