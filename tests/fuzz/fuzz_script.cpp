// libFuzzer target for an operator script parser (docs/sim_scripts.md), chosen at compile time:
// -DBIMANUAL_FUZZ_DOOR=1 the remote operator's (.op), 2 the local operator's (.local).
// Properties: the parser never crashes or hangs; an accepted script evaluates, at every time
// from before its start to after its end, to finite values (the remote operator's hand to a
// rotation); a refused one throws "fuzz.op:line N: what".
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "bimanual/sim_hal/world/script.hpp"
#include "fuzz_property.hpp"

namespace fz = bimanual::test::fuzz;
namespace sim = bimanual::sim;

namespace {

constexpr const char* kSource = BIMANUAL_FUZZ_DOOR == 1 ? "fuzz.op" : "fuzz.local";

bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

// 41 times from 1 s before the start to 1 s past the end.
template <typename F>
void forTimes(double duration, F&& f) {
  for (int i = 0; i <= 40; ++i) f(-1.0 + (duration + 2.0) * i / 40.0);
}

[[maybe_unused]] void checkRemote(const sim::RemoteOperatorScript& s) {
  fz::require(std::isfinite(s.duration()) && s.duration() >= 0.0, "a finite duration");
  forTimes(s.duration(), [&](double t) {
    for (int dev = 0; dev < sim::kNumDevices; ++dev) {
      const sim::HandSample h = s.at(dev, t);
      fz::require(finite(h.pose.position) && finite(h.pose.rotation) && finite(h.linear_velocity) &&
                      finite(h.angular_velocity) && std::isfinite(h.pose.gripper) &&
                      std::isfinite(h.gripper_rate),
                  "an accepted script gives finite hand motion at every time");
      const Eigen::Matrix3d R = h.pose.rotation;
      fz::require(
          (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0,
          "the hand's orientation is a rotation");
    }
    (void)s.modeAt(t);
  });
}

[[maybe_unused]] void checkLocal(const sim::LocalOperatorScript& s) {
  forTimes(s.duration(), [&](double t) {
    const sim::ObjectAction a = s.at(t);
    fz::require(finite(a.force_W) && finite(a.torque_W) && finite(a.target_W) &&
                    finite(a.target_velocity_W) && std::isfinite(a.stiffness) &&
                    std::isfinite(a.damping),
                "an accepted script gives a finite action at every time");
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fz::text(data, size);
  fz::expectAcceptOrError(
      [&] {
#if BIMANUAL_FUZZ_DOOR == 1
        checkRemote(sim::RemoteOperatorScript::parse(text, kSource));
#elif BIMANUAL_FUZZ_DOOR == 2
        checkLocal(sim::LocalOperatorScript::parse(text, kSource));
#else
#error "BIMANUAL_FUZZ_DOOR must be 1 or 2"
#endif
      },
      [&](const std::exception& e) {
        fz::require(fz::startsWithSource(e.what(), kSource), "an error names the script and line",
                    e.what());
      });
  return 0;
}
