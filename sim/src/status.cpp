#include "sim/status.hpp"

namespace sim {

const char* to_string(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kBadDescription:
      return "bad robot description";
    case Status::kUnsupportedModel:
      return "unsupported model";
    case Status::kBadConfig:
      return "bad config";
    case Status::kOdeUnavailable:
      return "ODE unavailable (double precision required)";
    case Status::kCapacityExceeded:
      return "capacity exceeded";
    case Status::kNotReady:
      return "not ready";
    case Status::kInvalidArgument:
      return "invalid argument";
    case Status::kFault:
      return "fault";
  }
  return "unknown";
}

}  // namespace sim
