// The security monitor's reading of Cyclone DDS 0.10's log and discovery trace, on lines as
// Cyclone wrote them here (a secured controller, an unsecured bimanual_teleop, a station from
// another CA, a permitted station).
#include "bimanual/firmware/telemetry/security_monitor.hpp"

#include <gtest/gtest.h>

namespace bimanual::firmware {
namespace {

TEST(SecurityMonitor, CountsUnsecuredUnauthenticatedAndAuthenticatedParticipants) {
  SecurityMonitor m;
  // An unsecured participant: each of its endpoints is refused; it counts once.
  m.consume("Non secure remote writer 110d356:d8060e8a:3faa81ab:3c2 is not allowed."
            "connect_proxy_writer_with_reader (pwr 110d356:d8060e8a:3faa81ab:3c2) with (rd "
            "b82136d5:5d610f6f:ffceb0b7:3c7) not allowed by security",
            true);
  m.consume("Non secure remote reader 110d356:d8060e8a:3faa81ab:3c7 is not allowed.", true);
  // Two secured participants; only the second completes its handshake.
  m.consume("SPDP ST0 ee5ae9f4:8233035b:1fba4c64:1c1 bes ffffc3f (secure) NEW (0x00000000 "
            "vm/0.10.2/Linux/Linux) (data udp/127.0.0.1:9663@1)",
            true);
  m.consume("SPDP ST0 f327d2f9:62b695fd:b8c6669c:1c1 bes ffffc3f (secure) NEW (0x0)", true);
  m.consume("handshake (lguid=b82136d5:5d610f6f:ffceb0b7:1c1 rguid=f327d2f9:62b695fd:b8c6669c:1c1) "
            "succeeded",
            true);
  // A certificate this side refused, from the log.
  m.consume("Begin handshake reply failed: Certificate not valid: error: unable to get local "
            "issuer certificate; subject: /C=DE/O=lab/CN=controller(code: 200)\n",
            false);
  // Lines that are not about security change nothing.
  m.consume("SPDP ST0 aaaa:bbbb:cccc:1c1 bes fc3f NEW (plain)", true);
  m.consume("handshake failed", true);  // the trace's handshake lines are read only for success

  const SecurityReport r = m.report();
  EXPECT_EQ(r.unsecured_participants, 1u);
  EXPECT_EQ(r.unauthenticated, 1u);
  EXPECT_EQ(r.authenticated, 1u);
  EXPECT_EQ(r.handshake_failures, 1u);
  ASSERT_EQ(r.refused.size(), 3u);
  EXPECT_EQ(r.refused[0],
            "participant 110d356:d8060e8a:3faa81ab has no security: its endpoints were not matched");
  EXPECT_NE(r.refused[1].find("authentication failed: Begin handshake reply failed: Certificate "
                              "not valid"),
            std::string::npos);
  EXPECT_EQ(r.refused[2].rfind("participant ee5ae9f4:8233035b:1fba4c64 did not authenticate", 0),
            0u);
}

}  // namespace
}  // namespace bimanual::firmware
