#include "bridge.hpp"

#include "bimanual/firmware/telemetry/command_msg.hpp"
#include "bimanual/firmware/telemetry/remote_device_msg.hpp"
#include "bimanual_msgs.h"

namespace bimanual::console {
namespace {

using firmware::ddsCheck;

dds_entity_t reader(dds_entity_t p, const dds_topic_descriptor_t* d, const char* name,
                    dds_qos_t* qos) {
  const dds_entity_t topic = firmware::createTopic(p, d, name);
  return ddsCheck(dds_create_reader(p, topic, qos, nullptr), name);
}

// Takes every valid sample of `r` into `out`; returns how many.
template <class T, class F>
int takeAll(dds_entity_t r, F&& each) {
  T sample{};
  void* ptr = &sample;
  dds_sample_info_t info{};
  int n = 0;
  while (dds_take(r, &ptr, &info, 1, 1) > 0) {
    if (!info.valid_data) continue;
    each(sample);
    ++n;
  }
  return n;
}

}  // namespace

Bridge::Bridge(const firmware::DdsOptions& options) : participant_(options) {
  const dds_entity_t p = participant_.handle();
  dds_qos_t* telemetry = firmware::makeTelemetryQos();
  arm_ = reader(p, &bimanual_msgs_msg_dds__ArmState__desc, firmware::topics::kArmState, telemetry);
  object_ = reader(p, &bimanual_msgs_msg_dds__ObjectState__desc, firmware::topics::kObjectState,
                   telemetry);
  seiko_ = reader(p, &bimanual_msgs_msg_dds__SeikoStatus__desc, firmware::topics::kSeikoStatus,
                  telemetry);
  loop_ =
      reader(p, &bimanual_msgs_msg_dds__LoopStats__desc, firmware::topics::kLoopStats, telemetry);
  feedback_ = reader(p, &bimanual_msgs_msg_dds__RemoteFeedback__desc,
                     firmware::topics::kRemoteFeedback, telemetry);
  const dds_entity_t device_topic = firmware::createTopic(
      p, &bimanual_msgs_msg_dds__RemoteDevice__desc, firmware::topics::kRemoteDevice);
  device_writer_ =
      ddsCheck(dds_create_writer(p, device_topic, telemetry, nullptr), "writer remote_device");
  dds_delete_qos(telemetry);
  dds_qos_t* event_qos = firmware::makeEventQos();
  events_ = reader(p, &bimanual_msgs_msg_dds__Event__desc, firmware::topics::kEvents, event_qos);
  dds_delete_qos(event_qos);
  dds_qos_t* command_qos = firmware::makeCommandQos();
  status_ = reader(p, &bimanual_msgs_msg_dds__CommandStatus__desc, firmware::topics::kCommandStatus,
                   command_qos);
  const dds_entity_t cmd_topic =
      firmware::createTopic(p, &bimanual_msgs_msg_dds__Command__desc, firmware::topics::kCommand);
  command_writer_ = ddsCheck(dds_create_writer(p, cmd_topic, command_qos, nullptr), "writer");
  dds_delete_qos(command_qos);
}

Bridge::~Bridge() = default;  // the participant deletes its readers and writer

void Bridge::poll(Snapshot& s) {
  takeAll<bimanual_msgs_msg_dds__ArmState_>(arm_, [&](const auto& a) {
    if (a.arm > 1) return;
    s.arm[a.arm] = a;
    s.have_arm[a.arm] = true;
  });
  if (takeAll<bimanual_msgs_msg_dds__ObjectState_>(object_, [&](const auto& o) { s.object = o; }))
    s.have_object = true;
  if (takeAll<bimanual_msgs_msg_dds__SeikoStatus_>(seiko_, [&](const auto& v) { s.seiko = v; }))
    s.have_seiko = true;
  if (takeAll<bimanual_msgs_msg_dds__LoopStats_>(loop_, [&](const auto& v) { s.loop = v; }))
    s.have_loop = true;
  takeAll<bimanual_msgs_msg_dds__Event_>(events_, [&](const auto& e) { s.addEvent(e); });
  takeAll<firmware::RemoteFeedbackMsg>(feedback_, [&](const auto& f) {
    if (f.hand > 1) return;
    s.feedback[f.hand] = f;
    s.have_feedback[f.hand] = true;
  });
}

bool Bridge::send(const firmware::Command& c, std::string& error) {
  const firmware::CommandMsg m = firmware::toMsg(c);
  const dds_return_t rc = dds_write(command_writer_, &m);
  if (rc < 0) error = std::string("dds_write: ") + dds_strretcode(rc);
  return rc >= 0;
}

bool Bridge::sendDevice(const hal::HapticState& state, int hand, std::string& error) {
  const firmware::RemoteDeviceMsg m = firmware::msgOf(state, hand);
  const dds_return_t rc = dds_write(device_writer_, &m);
  if (rc < 0) error = std::string("dds_write: ") + dds_strretcode(rc);
  return rc >= 0;
}

void Bridge::verdicts(const std::function<void(const bimanual_msgs_msg_dds__CommandStatus_&)>& f) {
  takeAll<bimanual_msgs_msg_dds__CommandStatus_>(status_, f);
}

}  // namespace bimanual::console
