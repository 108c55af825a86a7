#include "bimanual/firmware/loop/state_machine.hpp"

#include <gtest/gtest.h>

namespace bimanual::firmware {
namespace {

StateMachine booted() {
  StateMachine sm;
  sm.bootComplete(0);
  return sm;
}

TEST(StateMachine, BootsIntoIdle) {
  StateMachine sm;
  EXPECT_EQ(sm.mode(), Mode::kBoot);
  EXPECT_FALSE(sm.request(Request::kTeleop, 0)) << "no operator mode before boot completes";
  sm.bootComplete(1);
  EXPECT_EQ(sm.mode(), Mode::kIdle);
}

TEST(StateMachine, NominalSequenceIsAccepted) {
  StateMachine sm = booted();
  EXPECT_TRUE(sm.request(Request::kTeleop, 1));
  EXPECT_TRUE(sm.request(Request::kBimanual, 2));
  EXPECT_TRUE(sm.request(Request::kRelease, 3));
  EXPECT_TRUE(sm.request(Request::kTeleop, 4));
  EXPECT_TRUE(sm.request(Request::kIdle, 5));
  EXPECT_EQ(sm.mode(), Mode::kIdle);
}

TEST(StateMachine, BimanualCanOnlyBeLeftThroughRelease) {
  StateMachine sm = booted();
  ASSERT_TRUE(sm.request(Request::kTeleop, 1));
  ASSERT_TRUE(sm.request(Request::kBimanual, 2));
  EXPECT_FALSE(sm.request(Request::kIdle, 3));
  EXPECT_FALSE(sm.request(Request::kTeleop, 3));
  EXPECT_EQ(sm.mode(), Mode::kBimanual);
  const Event& refused = sm.event(sm.eventCount() - 1);
  EXPECT_FALSE(refused.accepted);
  EXPECT_EQ(refused.request, Request::kTeleop);
}

TEST(StateMachine, AnAllowedRequestRefusedForAGraspKeepsTheModeAndSaysWhy) {
  StateMachine sm = booted();
  ASSERT_TRUE(sm.request(Request::kTeleop, 1));
  ASSERT_TRUE(sm.allowed(Request::kBimanual));
  seiko::GraspVerdict why;
  why.limit = seiko::GraspLimit::kFriction;
  why.hand = 1;
  why.excess = 6.7;
  sm.refuse(Request::kBimanual, why, 2);
  EXPECT_EQ(sm.mode(), Mode::kTeleop);
  EXPECT_FALSE(sm.faulted());
  const Event& e = sm.event(sm.eventCount() - 1);
  EXPECT_FALSE(e.accepted);
  EXPECT_EQ(e.request, Request::kBimanual);
  EXPECT_EQ(e.from, Mode::kTeleop);
  EXPECT_EQ(e.to, Mode::kTeleop);
  EXPECT_EQ(e.grasp.limit, seiko::GraspLimit::kFriction);
  EXPECT_TRUE(sm.request(Request::kBimanual, 3)) << "a later request may be taken";
}

TEST(StateMachine, FaultIsLatchedUntilReset) {
  StateMachine sm = booted();
  ASSERT_TRUE(sm.request(Request::kTeleop, 1));
  sm.fault(FaultCode::kStaleArmState, 1, 10);
  EXPECT_EQ(sm.mode(), Mode::kFault);
  EXPECT_EQ(sm.latchedFault(), FaultCode::kStaleArmState);
  for (Request r : {Request::kIdle, Request::kTeleop, Request::kBimanual, Request::kRelease}) {
    EXPECT_FALSE(sm.request(r, 11)) << toString(r);
  }
  sm.fault(FaultCode::kNonFinite, 0, 12);
  EXPECT_EQ(sm.latchedFault(), FaultCode::kStaleArmState) << "the first fault is the one latched";
  EXPECT_EQ(sm.faultsWhileFaulted(), 1u);
  EXPECT_TRUE(sm.request(Request::kReset, 13));
  EXPECT_EQ(sm.mode(), Mode::kIdle);
  EXPECT_EQ(sm.latchedFault(), FaultCode::kNone);
}

TEST(StateMachine, EveryTransitionIsLogged) {
  StateMachine sm = booted();
  ASSERT_TRUE(sm.request(Request::kTeleop, 1));
  sm.fault(FaultCode::kMissedDeadlines, 0, 2);
  ASSERT_EQ(sm.eventCount(), 3u);
  EXPECT_EQ(sm.event(0).to, Mode::kIdle);
  EXPECT_EQ(sm.event(1).to, Mode::kTeleop);
  EXPECT_EQ(sm.event(2).to, Mode::kFault);
  EXPECT_EQ(sm.event(2).fault, FaultCode::kMissedDeadlines);
  EXPECT_EQ(sm.event(2).cycle, 2u);
}

TEST(StateMachine, EventRingKeepsTheNewestEvents) {
  StateMachine sm = booted();
  for (std::uint64_t i = 0; i < 3 * StateMachine::kEventCapacity; ++i) {
    sm.request(Request::kBimanual, i);  // refused from idle, but logged
  }
  EXPECT_EQ(sm.eventCount(), 1 + 3 * StateMachine::kEventCapacity);
  EXPECT_EQ(sm.firstEvent(), sm.eventCount() - StateMachine::kEventCapacity);
  EXPECT_EQ(sm.event(sm.eventCount() - 1).cycle, 3 * StateMachine::kEventCapacity - 1);
}

}  // namespace
}  // namespace bimanual::firmware
