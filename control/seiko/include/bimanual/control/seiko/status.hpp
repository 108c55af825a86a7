// What SEIKO's real-time calls return: a code plus a static reason naming the refused field, the
// shape of hal::Status (docs/architecture.md, "Errors"). Never allocates or throws; a refused call
// keeps the old value.
#pragma once

#include <cstdint>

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

// The reason MUST be a string literal: Status never owns or copies text.
class [[nodiscard]] Status {
 public:
  constexpr Status() noexcept = default;
  constexpr Status(StatusCode code, const char* reason) noexcept
      : code_(code), reason_(reason != nullptr ? reason : "") {}

  static constexpr Status Ok() noexcept { return Status{}; }

  constexpr bool ok() const noexcept { return code_ == StatusCode::kOk; }
  constexpr explicit operator bool() const noexcept { return ok(); }
  constexpr StatusCode code() const noexcept { return code_; }
  // Names the refused field in words ("Seiko::setState: q has a non-finite entry"); "" when ok.
  constexpr const char* reason() const noexcept { return reason_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  const char* reason_ = "";
};

}  // namespace bimanual::seiko
