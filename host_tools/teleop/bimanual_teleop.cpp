// bimanual_teleop: sends operator commands (mode switches, reset, targets) to the controller over
// DDS and prints the controller's verdict from rt/bimanual/command_status and, for a mode request,
// the loop's answer from rt/bimanual/events (the event that carries the command's seq).
//
//   bimanual_teleop mode bimanual
//   bimanual_teleop reset
//   bimanual_teleop target x y z qw qx qy qz            (object pose in W)
//   bimanual_teleop hand left|right x y z qw qx qy qz   (one hand's contact-frame pose in W)
//   bimanual_teleop modes left|right pose|twist pose|twist  (a device's rotation, translation)
#include <dds/dds.h>

#include <chrono>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/firmware/loop/commands.hpp"
#include "bimanual/firmware/telemetry/command_msg.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"
#include "bimanual/hal/clock.hpp"
#include "bimanual_msgs.h"

namespace {

using namespace bimanual::firmware;

void usage(std::ostream& out = std::cout) {
  out << "usage: bimanual_teleop [--domain N] [--dds-config FILE] [--system FILE | --security "
         "DIR]\n"
         "                       [--identity NAME] [--wait S] [--no-ack] COMMAND\n"
         "COMMAND:\n"
         "  mode idle|teleop|bimanual|release   request a mode switch\n"
         "  reset                               leave a latched fault (back to idle)\n"
         "  target x y z qw qx qy qz            object target pose in W [m, unit quaternion]; the\n"
         "                                      object frame has the left pad's axes (as grasped:\n"
         "                                      qw = qx = 0.7071, qy = qz = 0)\n"
         "  hand left|right x y z qw qx qy qz   hand (contact frame) target pose in W\n"
         "  modes left|right ROT TRANS          a device's command modes, each pose|twist: the\n"
         "                                      rotation's, then the translation's\n"
         "Waits up to S seconds (0..3600, default 3) for the controller and its verdict; for mode\n"
         "and reset, also for the loop's answer (a mode the state machine or SEIKO's grasp check\n"
         "refuses is rejected, with the reason); --no-ack: send without waiting for them.\n"
         "--domain N: the DDS domain (0..230, default 0); --dds-config FILE: a Cyclone file or\n"
         "XML (default: CYCLONEDDS_URI, else loopback only).\n"
         "DDS Security: --system FILE takes the system configuration's security.directory,\n"
         "--security DIR a site folder; --identity NAME its identity (default station).\n"
         "Exit status: 0 accepted, 1 rejected, 2 bad arguments, 3 no controller answered.\n";
}

void parsePose(const std::vector<std::string>& a, std::size_t first, Command& c) {
  if (a.size() != first + 7) throw std::invalid_argument("a pose needs x y z qw qx qy qz");
  const char* names[] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  // NaN/Inf pass here on purpose: the controller's validation must reject them.
  for (std::size_t i = 0; i < 3; ++i)
    c.position_W[i] = bimanual::cli::anyNumber(names[i], a[first + i]);
  for (std::size_t i = 0; i < 4; ++i) {
    c.orientation_W[i] = bimanual::cli::anyNumber(names[3 + i], a[first + 3 + i]);
  }
}

std::uint8_t modeBit(const std::string& word, const char* part, std::uint8_t twist_bit) {
  if (word == "pose") return 0;
  if (word == "twist") return twist_bit;
  throw std::invalid_argument(std::string("modes: the ") + part +
                              " mode must be pose or twist, not '" + word + "'");
}

void parseModes(const std::vector<std::string>& a, Command& c) {
  if (a.size() != 4 || (a[1] != "left" && a[1] != "right")) {
    throw std::invalid_argument(
        "modes needs left|right, then pose|twist twice (rotation, translation)");
  }
  c.kind = static_cast<std::uint8_t>(CommandKind::kCommandModes);
  c.hand = static_cast<std::uint8_t>(a[1] == "left" ? Hand::kLeft : Hand::kRight);
  c.mode = static_cast<std::uint8_t>(modeBit(a[2], "rotation", kRotationTwist) |
                                     modeBit(a[3], "translation", kTranslationTwist));
}

Command parseCommand(const std::vector<std::string>& a) {
  if (a.empty()) throw std::invalid_argument("no command given");
  Command c;
  c.seq =
      static_cast<std::uint32_t>(bimanual::hal::monotonicNs() / 1000);  // distinct per invocation
  c.stamp_ns = bimanual::hal::monotonicNs();
  if (a[0] == "mode") {
    if (a.size() != 2)
      throw std::invalid_argument("mode needs one of idle|teleop|bimanual|release");
    const auto mode = bimanual::modeFromName(a[1]);
    if (!mode) throw std::invalid_argument("unknown mode '" + a[1] + "'");
    c.kind = static_cast<std::uint8_t>(CommandKind::kModeSwitch);
    c.mode = static_cast<std::uint8_t>(*mode);
  } else if (a[0] == "reset") {
    if (a.size() != 1) throw std::invalid_argument("reset takes no arguments");
    c.kind = static_cast<std::uint8_t>(CommandKind::kReset);
  } else if (a[0] == "target") {
    c.kind = static_cast<std::uint8_t>(CommandKind::kObjectTarget);
    parsePose(a, 1, c);
  } else if (a[0] == "hand") {
    if (a.size() < 2 || (a[1] != "left" && a[1] != "right")) {
      throw std::invalid_argument("hand needs left|right");
    }
    c.kind = static_cast<std::uint8_t>(CommandKind::kHandTarget);
    c.hand = static_cast<std::uint8_t>(a[1] == "left" ? Hand::kLeft : Hand::kRight);
    parsePose(a, 2, c);
  } else if (a[0] == "modes") {
    parseModes(a, c);
  } else {
    throw std::invalid_argument("unknown command '" + a[0] + "'");
  }
  return c;
}

bool isModeRequest(const Command& c) {
  return c.kind == static_cast<std::uint8_t>(CommandKind::kModeSwitch) ||
         c.kind == static_cast<std::uint8_t>(CommandKind::kReset);
}

// The station's side of the command path: the command writer, the validator's verdicts
// (command_status) and, for a mode request, the loop's event that answers it (the state machine
// or SEIKO's grasp check may still refuse a request the validator accepted).
struct Link {
  dds_entity_t writer = 0, status_reader = 0, event_reader = 0;

  explicit Link(dds_entity_t p) {
    dds_qos_t* qos = makeCommandQos();
    const dds_entity_t cmd_topic =
        createTopic(p, &bimanual_msgs_msg_dds__Command__desc, topics::kCommand);
    const dds_entity_t status_topic =
        createTopic(p, &bimanual_msgs_msg_dds__CommandStatus__desc, topics::kCommandStatus);
    writer = ddsCheck(dds_create_writer(p, cmd_topic, qos, nullptr), "writer");
    status_reader = ddsCheck(dds_create_reader(p, status_topic, qos, nullptr), "reader");
    dds_delete_qos(qos);
    dds_qos_t* events_qos = makeEventQos();
    const dds_entity_t event_topic =
        createTopic(p, &bimanual_msgs_msg_dds__Event__desc, topics::kEvents);
    event_reader = ddsCheck(dds_create_reader(p, event_topic, events_qos, nullptr), "reader");
    dds_delete_qos(events_qos);
  }

  // Both ways matched before sending: the verdict is not kept for late readers (volatile), so
  // one written before the controller has matched our status reader is lost (seen on a loaded
  // machine: exit 3 although the controller had accepted the command).
  bool matched(std::int64_t deadline_ns, bool want_ack) const {
    dds_publication_matched_status_t out{};
    dds_subscription_matched_status_t in{}, events{};
    while (bimanual::hal::monotonicNs() < deadline_ns) {
      dds_get_publication_matched_status(writer, &out);
      dds_get_subscription_matched_status(status_reader, &in);
      dds_get_subscription_matched_status(event_reader, &events);
      if (out.current_count > 0 &&
          (!want_ack || (in.current_count > 0 && events.current_count > 0))) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  // The validator's verdict: 0 accepted, 1 rejected, 3 none within the deadline.
  int verdict(std::uint32_t seq, std::int64_t deadline_ns) const {
    const int rc = takeUntil<bimanual_msgs_msg_dds__CommandStatus_>(
        status_reader, deadline_ns, [seq](const bimanual_msgs_msg_dds__CommandStatus_& status) {
          if (status.seq != seq) return -1;
          std::cout << (status.accepted ? "accepted" : "rejected") << ": " << status.text
                    << " (accepted " << status.accepted_total << ", rejected "
                    << status.rejected_total << " so far)\n";
          return status.accepted ? 0 : 1;
        });
    if (rc < 0) std::cerr << "bimanual_teleop: no verdict for seq " << seq << " within the wait\n";
    return rc < 0 ? 3 : rc;
  }

  // The loop's answer to a mode request: its event (0 taken, 1 refused, 3 none in time).
  int loopVerdict(std::uint32_t seq, std::int64_t deadline_ns) const {
    const int rc = takeUntil<bimanual_msgs_msg_dds__Event_>(
        event_reader, deadline_ns, [seq](bimanual_msgs_msg_dds__Event_& event) {
          if (event.command_seq != seq) return -1;
          event.text[sizeof(event.text) - 1] = '\0';
          std::cout << "controller: " << event.text << "\n";
          return event.severity != 0 ? 1 : 0;  // a warning: refused
        });
    if (rc < 0) {
      std::cerr << "bimanual_teleop: the controller took seq " << seq
                << " but announced no mode change or refusal within the wait\n";
    }
    return rc < 0 ? 3 : rc;
  }

 private:
  // Takes `reader`'s samples until `answer` returns an exit status (>= 0) for one, or -1 at the
  // deadline.
  template <typename Msg, typename Answer>
  static int takeUntil(dds_entity_t reader, std::int64_t deadline_ns, Answer answer) {
    Msg sample{};
    void* ptr = &sample;
    dds_sample_info_t info{};
    while (bimanual::hal::monotonicNs() < deadline_ns) {
      while (dds_take(reader, &ptr, &info, 1, 1) > 0) {
        if (!info.valid_data) continue;
        if (const int rc = answer(sample); rc >= 0) return rc;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return -1;
  }
};

struct Options {
  DdsOptions dds;
  double wait_s = 3.0;
  bool want_ack = true;
  Command command;
};

// Throws std::invalid_argument naming the flag or the command's word; exits 0 after --help.
Options parseOptions(int argc, char** argv) {
  const bimanual::cli::Args args(
      argc, argv, bimanual::cli::withFlags({{"--wait", true}, {"--no-ack", false}}, kDdsFlags),
      /*takes_positional=*/true);
  if (args.help()) {
    usage();
    std::exit(0);
  }
  Options o;
  o.dds.security.identity = "station";  // the default identity of a station
  o.dds = ddsOptionsFrom(args, o.dds);
  if (args.has("--wait"))
    o.wait_s = bimanual::cli::numberIn("--wait", args.value("--wait"), 0.0, 3600.0);
  o.want_ack = !args.has("--no-ack");
  o.command = parseCommand(args.positional());
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parseOptions(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bimanual_teleop: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  }
  const Command& command = o.command;
  // Local pre-check with the controller's own rules, so an obvious mistake is named right away;
  // the controller validates again (it trusts no sender).
  const RejectReason local = CommandValidator().checkContent(command);
  if (local != RejectReason::kNone) {
    std::cerr << "bimanual_teleop: warning: the controller will reject this: "
              << rejectReasonText(local) << " (sending anyway)\n";
  }
  try {
    DdsParticipant participant(o.dds);
    Link link(participant.handle());
    const std::int64_t deadline_ns =
        bimanual::hal::monotonicNs() + static_cast<std::int64_t>(o.wait_s * 1e9);
    if (!link.matched(deadline_ns, o.want_ack)) {
      std::cerr << "bimanual_teleop: no controller subscribed to " << topics::kCommand
                << " on domain " << participant.domainId() << " within " << o.wait_s << " s ("
                << participant.securitySource()
                << "; a secured controller matches only a permitted, secured station)\n";
      return 3;
    }
    const auto msg = toMsg(command);
    ddsCheck(dds_write(link.writer, &msg), "dds_write");
    std::cout << "sent seq " << command.seq << "\n";
    if (!o.want_ack) {
      dds_wait_for_acks(link.writer, DDS_SECS(1));
      return 0;
    }
    const int verdict = link.verdict(command.seq, deadline_ns);
    if (verdict != 0 || !isModeRequest(command)) return verdict;
    return link.loopVerdict(command.seq, deadline_ns);
  } catch (const std::exception& e) {
    std::cerr << "bimanual_teleop: " << e.what() << "\n";
    return 3;
  }
}
