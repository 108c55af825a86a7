// Test peer: a subscriber that never takes. Its readers keep all samples up to a small resource
// limit, so once full they stop acknowledging and push back on the reliable writers: the worst
// kind of stalled subscriber. Runs until killed or --duration S elapses.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"
#include "bimanual_msgs.h"

using namespace bimanual::firmware;

int main(int argc, char** argv) {
  DdsOptions dds;
  double duration = 30.0;
  try {  // the peer's flags, checked as the tools check theirs (cli::Args)
    const bimanual::cli::Args args(argc, argv,
                                   bimanual::cli::withFlags({{"--duration", true}}, kDdsFlags));
    dds = ddsOptionsFrom(args);
    duration = bimanual::cli::duration("--duration", args.value("--duration", "30"), 3600.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "telemetry_stall_peer: %s\n", e.what());
    return 2;
  }
  DdsParticipant participant(dds);
  const dds_entity_t p = participant.handle();
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(qos, 16, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  const dds_topic_descriptor_t* descs[] = {
      &bimanual_msgs_msg_dds__ArmState__desc, &bimanual_msgs_msg_dds__ObjectState__desc,
      &bimanual_msgs_msg_dds__SeikoStatus__desc, &bimanual_msgs_msg_dds__LoopStats__desc,
      &bimanual_msgs_msg_dds__Event__desc};
  const char* names[] = {topics::kArmState, topics::kObjectState, topics::kSeikoStatus,
                         topics::kLoopStats, topics::kEvents};
  for (int i = 0; i < 5; ++i) {
    ddsCheck(dds_create_reader(p, createTopic(p, descs[i], names[i]), qos, nullptr), names[i]);
  }
  dds_delete_qos(qos);
  std::printf("stall peer ready\n");
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<long>(duration * 1000)));
  return 0;
}
