// The remote haptic device (firmware/remote): what the controller reads from a device whose states
// arrive over a link (waiting, the anchoring first contact, live, lost, re-engage), the replayed
// and the too-old states, the feedback it sends back, and the refusals of bad states.
#include "bimanual/firmware/remote/remote_haptic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bimanual/hal/clock.hpp"

namespace bimanual::firmware {
namespace {

constexpr std::int64_t kMs = 1000000;

hal::HapticState handle(std::uint64_t seq, double x, bool clutch = false) {
  hal::HapticState s;
  s.position = Eigen::Vector3d(x, 0.0, 0.01);
  s.linear_velocity = Eigen::Vector3d(0.1, 0.0, 0.0);
  s.buttons = clutch ? hal::kButtonClutch : 0u;
  s.sequence = seq;
  return s;
}

// The right device, opened, configured and started.
struct Started {
  explicit Started(const RemoteHapticConfig& config = {}) : d(1, config) {
    EXPECT_TRUE(d.open().ok());
    EXPECT_TRUE(d.configure().ok());
    EXPECT_TRUE(d.start().ok());
  }
  // The first state in and read (the anchoring cycle): the link is live from here.
  void live() {
    ASSERT_TRUE(d.post(handle(1, 0.0), hal::monotonicNs()));
    hal::HapticState s;
    ASSERT_TRUE(d.read(s).ok());
    ASSERT_EQ(d.link(), RemoteLink::kLive);
  }
  RemoteHaptic d;
};

hal::HapticState readOne(RemoteHaptic& d) {
  hal::HapticState s;
  EXPECT_TRUE(d.read(s).ok());
  return s;
}

bool clutchHeld(const hal::HapticState& s) { return (s.buttons & hal::kButtonClutch) != 0; }

TEST(RemoteHaptic, BeforeAnyStateItReadsAtRestWithTheClutchHeldAndAFreshSequence) {
  Started started;
  RemoteHaptic& d = started.d;
  const hal::HapticState a = readOne(d), b = readOne(d);
  EXPECT_EQ(d.link(), RemoteLink::kWaiting);
  EXPECT_TRUE(clutchHeld(a));
  EXPECT_EQ(a.position, Eigen::Vector3d::Zero());
  EXPECT_GT(b.sequence, a.sequence)
      << "the loop's stale-state check must not fault on a waiting link";
}

TEST(RemoteHaptic, TheFirstContactAnchorsForOneCycleThenGoesLive) {
  Started started;
  RemoteHaptic& d = started.d;
  ASSERT_TRUE(d.post(handle(1, 0.02), hal::monotonicNs()));
  const hal::HapticState anchor = readOne(d);
  EXPECT_EQ(d.link(), RemoteLink::kLive);
  EXPECT_TRUE(clutchHeld(anchor)) << "re-anchors: no jump to where the handle is";
  EXPECT_DOUBLE_EQ(anchor.position.x(), 0.02);
  const hal::HapticState live = readOne(d);
  EXPECT_FALSE(clutchHeld(live));
  EXPECT_DOUBLE_EQ(live.linear_velocity.x(), 0.1);
}

TEST(RemoteHaptic, AReplayedOrOlderSequenceIsIgnored) {
  Started started;
  RemoteHaptic& d = started.d;
  ASSERT_TRUE(d.post(handle(5, 0.02), hal::monotonicNs()));
  (void)readOne(d);
  ASSERT_TRUE(d.post(handle(5, 0.05), hal::monotonicNs()));
  ASSERT_TRUE(d.post(handle(3, 0.06), hal::monotonicNs()));
  EXPECT_DOUBLE_EQ(readOne(d).position.x(), 0.02);
}

TEST(RemoteHaptic, AStateOlderThanTheLinkAgeHoldsWithTheClutchAndNoForce) {
  Started started;
  RemoteHaptic& d = started.d;
  ASSERT_TRUE(d.post(handle(1, 0.02), hal::monotonicNs() - 150 * kMs));  // 150 ms > 100 ms
  const hal::HapticState s = readOne(d);
  EXPECT_EQ(d.link(), RemoteLink::kLost);
  EXPECT_EQ(d.linkLosses(), 1u);
  EXPECT_TRUE(clutchHeld(s));
  EXPECT_EQ(s.linear_velocity, Eigen::Vector3d::Zero()) << "at rest: nothing moves on stale input";
  EXPECT_EQ(s.mode, hal::HapticMode::kIdle);
  hal::HapticCommand c;
  c.enable = true;
  c.force = Eigen::Vector3d(3.0, 0.0, 0.0);
  RemoteFeedback f;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(d.write(c).ok());
  ASSERT_TRUE(d.takeFeedback(f));
  EXPECT_EQ(f.link, RemoteLink::kLost);
  EXPECT_FALSE(f.enabled);
  EXPECT_EQ(f.force_D[0], 0.0) << "no force on a held device";
}

TEST(RemoteHaptic, AfterALossMotionResumesOnlyOnceTheClutchIsPressedAndReleased) {
  Started started;
  RemoteHaptic& d = started.d;
  ASSERT_TRUE(d.post(handle(1, 0.0), hal::monotonicNs() - 150 * kMs));
  (void)readOne(d);
  ASSERT_EQ(d.link(), RemoteLink::kLost);
  ASSERT_TRUE(d.post(handle(2, 0.03), hal::monotonicNs()));  // fresh again, far from before
  EXPECT_TRUE(clutchHeld(readOne(d)));
  EXPECT_EQ(d.link(), RemoteLink::kReengage);
  ASSERT_TRUE(d.post(handle(3, 0.03), hal::monotonicNs()));
  EXPECT_TRUE(clutchHeld(readOne(d))) << "fresh states alone do not resume";
  ASSERT_TRUE(d.post(handle(4, 0.03, true), hal::monotonicNs()));  // press
  EXPECT_TRUE(clutchHeld(readOne(d)));
  EXPECT_EQ(d.link(), RemoteLink::kReengage);
  ASSERT_TRUE(d.post(handle(5, 0.03, false), hal::monotonicNs()));  // release
  EXPECT_FALSE(clutchHeld(readOne(d)));
  EXPECT_EQ(d.link(), RemoteLink::kLive);
}

TEST(RemoteHaptic, FeedbackGoesBackEveryNthWriteSaturatedToTheLimits) {
  RemoteHapticConfig config;
  config.feedback_every = 4;
  Started started(config);
  RemoteHaptic& d = started.d;
  started.live();
  hal::HapticCommand c;
  c.enable = true;
  c.force = Eigen::Vector3d(0.0, 30.0, 0.0);  // beyond the 12 N limit
  c.sequence = 1;
  RemoteFeedback f;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(d.write(c).ok());
  EXPECT_FALSE(d.takeFeedback(f));
  ASSERT_TRUE(d.write(c).ok());
  ASSERT_TRUE(d.takeFeedback(f));
  EXPECT_TRUE(f.enabled);
  EXPECT_EQ(f.link, RemoteLink::kLive);
  EXPECT_EQ(f.state_sequence, 1u);
  EXPECT_NEAR(f.force_D[1], 12.0, 1e-12);
}

TEST(RemoteHaptic, ANonFiniteCommandIsRefusedWithForcesOff) {
  RemoteHapticConfig config;
  config.feedback_every = 1;
  Started started(config);
  RemoteHaptic& d = started.d;
  started.live();
  hal::HapticCommand c;
  c.enable = true;
  c.force.x() = std::numeric_limits<double>::quiet_NaN();
  const hal::Status s = d.write(c);
  EXPECT_EQ(s.code(), hal::StatusCode::kInvalidArgument);
  EXPECT_STREQ(s.reason(), "haptic command contains NaN or Inf; forces off");
  RemoteFeedback f;
  ASSERT_TRUE(d.takeFeedback(f));
  EXPECT_FALSE(f.enabled);
  EXPECT_EQ(f.force_D[0], 0.0);
}

TEST(RemoteHaptic, ReadAndWriteBeforeStartAreRefused) {
  RemoteHaptic d(0, {});
  hal::HapticState s;
  EXPECT_EQ(d.read(s).code(), hal::StatusCode::kInvalidState);
  EXPECT_EQ(d.write(hal::HapticCommand{}).code(), hal::StatusCode::kInvalidState);
  EXPECT_STREQ(d.name(), "remote_haptic_left");
}

TEST(RemoteHaptic, AConfigurationOutOfRangeIsRefusedInWords) {
  RemoteHapticConfig bad;
  bad.max_age = 0.0;
  EXPECT_THROW(RemoteHaptic(0, bad), std::invalid_argument);
  EXPECT_THROW(RemoteHaptic(2, {}), std::invalid_argument);
  bad = {};
  bad.feedback_every = 0;
  EXPECT_THROW(RemoteHaptic(0, bad), std::invalid_argument);
}

TEST(RemoteStateProblem, NamesWhatIsWrongWithAReceivedState) {
  const hal::HapticLimits limits;
  hal::HapticState s = handle(1, 0.02);
  EXPECT_EQ(remoteStateProblem(s, limits), nullptr);
  s.position.x() = std::numeric_limits<double>::infinity();
  EXPECT_STREQ(remoteStateProblem(s, limits), "a device state value is not finite");
  s = handle(1, 0.2);
  EXPECT_STREQ(remoteStateProblem(s, limits), "the handle is outside the device workspace");
  s = handle(1, 0.0);
  s.rotation(0, 1) = 0.5;
  EXPECT_STREQ(remoteStateProblem(s, limits), "the handle rotation is not a rotation");
  s = handle(1, 0.0);
  s.gripper_angle = 2.0;
  EXPECT_STREQ(remoteStateProblem(s, limits), "the gripper angle is out of range");
}

}  // namespace
}  // namespace bimanual::firmware
