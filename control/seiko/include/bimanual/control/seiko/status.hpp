// What SEIKO's real-time calls return: a code plus a static reason naming the refused field, in
// the shape of hal::Status (hal::BasicStatus; docs/architecture.md, "Errors"). Never allocates or
// throws; a refused call keeps the old value. Reasons name the field, e.g. "Seiko::setState: q has
// a non-finite entry".
#pragma once

#include <cstdint>

#include "bimanual/hal/status.hpp"

namespace bimanual::seiko {

enum class StatusCode : std::uint8_t {
  kOk = 0,
  kNonFinite,     // a joint position, wrench or posture entry is NaN/Inf
  kInvalidPose,   // a target pose is non-finite or its rotation is not a rotation matrix
  kInvalidValue,  // a configuration, object model or grasp value outside its range
};

// Short name of a code, for logs ("ok", "non_finite", ...). Static strings only.
constexpr const char* toString(StatusCode code) noexcept {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kNonFinite:
      return "non_finite";
    case StatusCode::kInvalidPose:
      return "invalid_pose";
    case StatusCode::kInvalidValue:
      return "invalid_value";
  }
  return "unknown";
}

using Status = hal::BasicStatus<StatusCode>;

}  // namespace bimanual::seiko
