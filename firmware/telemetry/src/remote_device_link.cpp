#include "bimanual/firmware/telemetry/remote_device_link.hpp"

#include "bimanual/firmware/telemetry/remote_device_msg.hpp"
#include "bimanual/hal/clock.hpp"

namespace bimanual::firmware {

struct RemoteDeviceLink::Dds {
  dds_entity_t reader = 0, writer = 0;
  // dds_take copies into these: fixed-size type, so taking allocates nothing.
  std::array<RemoteDeviceMsg, kTakeBatch> buffers{};
  std::array<void*, kTakeBatch> pointers{};
  std::array<dds_sample_info_t, kTakeBatch> infos{};
};

RemoteDeviceLink::RemoteDeviceLink(const DdsParticipant& participant,
                                   std::array<RemoteHaptic*, 2> devices)
    : devices_(devices), dds_(std::make_unique<Dds>()) {
  const dds_entity_t p = participant.handle();
  dds_qos_t* qos = makeTelemetryQos();  // reliable, keep last 8: both hands' newest survive
  const dds_entity_t state_topic =
      createTopic(p, &bimanual_msgs_msg_dds__RemoteDevice__desc, topics::kRemoteDevice);
  const dds_entity_t feedback_topic =
      createTopic(p, &bimanual_msgs_msg_dds__RemoteFeedback__desc, topics::kRemoteFeedback);
  dds_->reader = dds_create_reader(p, state_topic, qos, nullptr);
  dds_->writer = dds_create_writer(p, feedback_topic, qos, nullptr);
  dds_delete_qos(qos);
  ddsCheck(dds_->reader, "dds_create_reader rt/bimanual/remote_device");
  ddsCheck(dds_->writer, "dds_create_writer rt/bimanual/remote_feedback");
  thread_ = std::make_unique<ReaderThread>(p, dds_->reader);
  for (std::size_t i = 0; i < kTakeBatch; ++i) dds_->pointers[i] = &dds_->buffers[i];
}

RemoteDeviceLink::~RemoteDeviceLink() {
  thread_.reset();  // stops it; its conditions go before the reader
  dds_delete(dds_->reader);
  dds_delete(dds_->writer);
}

void RemoteDeviceLink::start() {
  thread_->start([this] { poll(std::chrono::milliseconds(2)); });
}

void RemoteDeviceLink::stop() { thread_->stop(); }

void RemoteDeviceLink::poll(std::chrono::milliseconds timeout) {
  thread_->wait(timeout);
  take(hal::monotonicNs());
  publishFeedback();
}

void RemoteDeviceLink::refuse(const char* reason) {
  refused_.fetch_add(1, std::memory_order_relaxed);
  last_refusal_.store(reason, std::memory_order_relaxed);
}

void RemoteDeviceLink::take(std::int64_t now_ns) {
  for (;;) {
    const dds_return_t n = dds_take(dds_->reader, dds_->pointers.data(), dds_->infos.data(),
                                    kTakeBatch, static_cast<std::uint32_t>(kTakeBatch));
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!dds_->infos[k].valid_data) continue;  // dispose/unregister
      const RemoteDeviceMsg& m = dds_->buffers[k];
      RemoteHaptic* device = m.hand < 2 ? devices_[m.hand] : nullptr;
      if (device == nullptr) {
        refuse("a device state for a hand that is not remote");
        continue;
      }
      if (const char* problem = sampleProblem(m, device->limits())) {
        refuse(problem);
        continue;
      }
      taken_.fetch_add(1, std::memory_order_relaxed);
      (void)device->post(stateOf(m), now_ns);  // a full queue is counted by the device (drops)
    }
    if (static_cast<std::size_t>(n) < kTakeBatch) return;
  }
}

void RemoteDeviceLink::publishFeedback() {
  for (int hand = 0; hand < 2; ++hand) {
    RemoteHaptic* device = devices_[static_cast<std::size_t>(hand)];
    if (device == nullptr) continue;
    RemoteFeedback f;
    bool have = false;
    while (device->takeFeedback(f)) have = true;  // the newest only
    if (!have) continue;
    RemoteFeedbackMsg m = msgOf(f, hand);
    m.link_losses = device->linkLosses();
    m.states_refused = refused_.load(std::memory_order_relaxed);
    dds_write(dds_->writer, &m);  // best effort: a lost sample never affects the loop
  }
}

RemoteLinkReport RemoteDeviceLink::report() const {
  RemoteLinkReport r;
  r.states_taken = taken_.load(std::memory_order_relaxed);
  r.states_refused = refused_.load(std::memory_order_relaxed);
  for (int hand = 0; hand < 2; ++hand) {
    const RemoteHaptic* d = devices_[static_cast<std::size_t>(hand)];
    if (d == nullptr) continue;
    r.queue_drops += d->drops();
    r.link_losses[static_cast<std::size_t>(hand)] = d->linkLosses();
  }
  const char* last = last_refusal_.load(std::memory_order_relaxed);
  if (last != nullptr) r.last_refusal = last;
  return r;
}

}  // namespace bimanual::firmware
