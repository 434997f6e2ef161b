#pragma once
// The four vcan interfaces of a vcan test: VCAN_IFACES ("vcan0 vcan1 vcan2 vcan3", set by
// toolchain/vcan-vm.sh and vcan-uml.sh), or those names when it is not set.
#include <array>
#include <cstdlib>
#include <string>

namespace vcan_test {

inline std::array<std::string, 4> interface_names() {
  std::array<std::string, 4> names{"vcan0", "vcan1", "vcan2", "vcan3"};
  if (const char* env = std::getenv("VCAN_IFACES")) {
    const std::string s(env);
    std::size_t pos = 0;
    for (auto& n : names) {
      const std::size_t b = s.find_first_not_of(' ', pos);
      if (b == std::string::npos) break;
      const std::size_t e = s.find(' ', b);
      n = s.substr(b, e == std::string::npos ? std::string::npos : e - b);
      pos = e == std::string::npos ? s.size() : e;
    }
  }
  return names;
}

}  // namespace vcan_test
