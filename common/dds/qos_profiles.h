// QoS of the run's topics (docs/toolchain.md §9: readers keep only 10 keys unless max_instances is set).
//  - stream: per-step data, reliable, transient-local, deep keep-last writer history, keep-all readers.
//  - latched: transient-local, reliable: late joiners get what was published (grants, model, status).
#pragma once
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace cs::dds {

// Samples a stream writer keeps for repairs per instance (steps a reader may lag behind and still be
// repaired).
inline constexpr int kStreamDepth = 1000;
// How often a stream writer announces what it holds (RTPS heartbeat) while samples are unacknowledged; its
// readers answer each one (ACKNACK). Every sample is pushed when written, so the heartbeat only paces the
// repair of a sample lost on a full shared-memory port and the acknowledgements a writer waits for before it
// leaves. 20 ms made heartbeats and acknowledgements most of the messages of a slow 64-satellite run
// (docs/benchmark.md "Scale"); the ports and the recorder's lead below are sized so that nothing is lost.
inline constexpr std::chrono::milliseconds kStreamHeartbeatPeriod{200};

// The recorder's shared-memory port: messages it queues before a sender must drop the sample and repair it
// at its next heartbeat (Fast DDS's default is 512). It hears every writer of the run.
inline constexpr std::uint32_t kRecorderPortQueueCapacity = 65536;
// Messages the recorder is sent per satellite and step, with a margin: state, environment sample, ADCS
// telemetry, and formation traffic or events now and then.
inline constexpr int kRecorderMessagesPerSatelliteStep = 4;
// A satellite's shared-memory port. In Fast DDS 2.9 it also sets how many buffers the participant's own
// segment may have in flight (SharedMemManager's max_allocations = its port_queue_capacity): a message the
// recorder has not read yet holds one, and when none is free the sender reclaims the oldest one still queued
// at a reader, which loses that message (a repair at the next heartbeat, and the recorder's reader scans
// every sample after the hole at each take until it is filled). With Fast DDS's 512 and the recorder two
// leads of 200 steps behind, a satellite with ADCS telemetry ran out: 10 satellites with full models ran at
// 148x with steps of 6 s instead of 1,100x.
inline constexpr std::uint32_t kSatellitePortQueueCapacity = 2048;
inline constexpr int kRecorderMaxLeadSteps = 200;
inline constexpr int kRecorderMinLeadSteps = 8;
// With a recorder, the supervisor grants windows of this many steps and opens the next one only while the
// recorder holds a step at most this far behind: the recorder is never more than 2 leads behind, so what it
// has not read (2 × lead × messages per step) fills at most half its port, and no stream writer ever drops a
// sample the recorder has not acknowledged (2 × lead < kStreamDepth). A fixed 200 steps overflowed the port
// at 64 satellites after 20–30 steps of backlog, and every overflow cost a repair round and a stall.
// Likewise a satellite's messages the recorder has not read (2 × lead × messages per step) take at most 3/4
// of the buffers of its segment (kSatellitePortQueueCapacity).
inline int recorder_lead_steps(std::size_t satellites) {
  const auto n = static_cast<long>(std::max<std::size_t>(satellites, 1));
  const long by_port =
      static_cast<long>(kRecorderPortQueueCapacity) / (2 * 2 * kRecorderMessagesPerSatelliteStep * n);
  const long by_sender =
      static_cast<long>(kSatellitePortQueueCapacity) * 3 / (4 * 2 * kRecorderMessagesPerSatelliteStep);
  return static_cast<int>(
      std::clamp<long>(std::min(by_port, by_sender), kRecorderMinLeadSteps, kRecorderMaxLeadSteps));
}
static_assert(2 * kRecorderMaxLeadSteps < kStreamDepth, "the recorder's lead must fit the writers' history");

eprosima::fastdds::dds::DataWriterQos stream_writer_qos();
eprosima::fastdds::dds::DataReaderQos stream_reader_qos(int max_instances);
// The stream profile for messages whose size varies up to a large bound (a window of environment samples, up
// to 100 of them): history memory sized to each message and reused, not preallocated at the type's maximum
// (≈ 20 kB × the writer's 1000-deep history per satellite). The writer keeps as many windows of
// `window_steps` steps as cover kStreamDepth steps — the same repair horizon as a per-step stream; 1000
// windows made the environment's memory grow for 10 000 steps (+93 MB at 64 satellites, 7200 steps).
eprosima::fastdds::dds::DataWriterQos window_writer_qos(int window_steps);
eprosima::fastdds::dds::DataReaderQos window_reader_qos(int max_instances);

// keep_all: every sample is kept for late joiners (grants); otherwise the last one per instance.
eprosima::fastdds::dds::DataWriterQos latched_writer_qos(bool keep_all);
eprosima::fastdds::dds::DataReaderQos latched_reader_qos(bool keep_all, int max_instances);

}  // namespace cs::dds
