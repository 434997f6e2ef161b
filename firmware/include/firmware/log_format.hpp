#pragma once
// The layout of the control loop's CSV log (log_writer.hpp): annotated (the default: "# key:
// value" metadata lines and enum columns as numbers, what scripts/plot-log.py reads) or
// plotjuggler (one header line and the rows only, enum columns as names).
#include <cstdint>

namespace firmware {

enum class LogFormat : uint8_t { kAnnotated, kPlotJuggler };

}  // namespace firmware
