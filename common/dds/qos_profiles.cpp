// QoS of the run's topics: reliable everywhere; per-step streams transient-local with a deep keep-last writer
// history (kStreamDepth) and keep-all readers; instance limits sized to the run (docs/architecture.md
// "Topics").
#include "dds/qos_profiles.h"

namespace cs::dds {
namespace fdds = eprosima::fastdds::dds;

namespace {
void no_data_sharing(fdds::DataWriterQos& q) { q.data_sharing().off(); }
void no_data_sharing(fdds::DataReaderQos& q) { q.data_sharing().off(); }

void size_reader(fdds::DataReaderQos& q, int max_instances, int per_instance) {
  q.resource_limits().max_instances = max_instances;
  q.resource_limits().max_samples_per_instance = per_instance;
  q.resource_limits().max_samples = max_instances * per_instance;
  q.resource_limits().allocated_samples = std::min(q.resource_limits().max_samples, 64);
}
}  // namespace

fdds::DataWriterQos stream_writer_qos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(30, 0);
  // Transient-local: a reader matched a little late (the recorder, whose match the writer may learn of after
  // its first samples) still receives the history from step 0.
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  // Keep-last with a deep history, not keep-all: a keep-all writer blocks once its history is full until
  // acknowledgements arrive, and the environment writes from its reader's listener — the very thread that
  // would process them. Every sample is pushed to the readers when written; the history only serves
  // repairs, and no reader of a lock-step run is more than a few steps behind (kStreamDepth bounds it).
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = kStreamDepth;
  q.resource_limits().max_instances = 16;
  q.resource_limits().max_samples_per_instance = kStreamDepth;
  q.resource_limits().max_samples = 16 * kStreamDepth;
  q.resource_limits().allocated_samples = 16;
  q.reliable_writer_qos().times.heartbeatPeriod =
      eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(kStreamHeartbeatPeriod.count() * 1000000));
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  no_data_sharing(q);
  return q;
}

fdds::DataReaderQos stream_reader_qos(int max_instances) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  // Transient-local: a satellite restarted from its checkpoint (--restart-on-failure) receives the steps
  // since the checkpoint from its partners' writer histories. Every reader of a run is matched before step 0
  // is written, so on a start this changes nothing.
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  size_reader(q, std::max(max_instances, 1), 4096);
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  no_data_sharing(q);
  return q;
}

fdds::DataWriterQos window_writer_qos(int window_steps) {
  fdds::DataWriterQos q = stream_writer_qos();
  const int depth = std::max(2, (kStreamDepth + window_steps - 1) / std::max(window_steps, 1));
  q.history().depth = depth;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().max_samples = 16 * depth;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return q;
}

fdds::DataReaderQos window_reader_qos(int max_instances) {
  fdds::DataReaderQos q = stream_reader_qos(max_instances);
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return q;
}

fdds::DataWriterQos latched_writer_qos(bool keep_all) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(30, 0);
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  if (keep_all) {
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.resource_limits().max_samples = 100000;
    q.resource_limits().max_instances = 1;
    q.resource_limits().max_samples_per_instance = 100000;
  } else {
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
  }
  q.resource_limits().allocated_samples = 4;
  // A reader matched after a sample was written learns of it at the writer's next heartbeat, and a writer
  // waiting for acknowledgements before it leaves hears them after one: Fast DDS's default 3 s period made
  // start-up and shut-down take 3 s at random. 100 ms here.
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  no_data_sharing(q);
  return q;
}

fdds::DataReaderQos latched_reader_qos(bool keep_all, int max_instances) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  if (keep_all) {
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.resource_limits().max_instances = std::max(max_instances, 1);
    q.resource_limits().max_samples_per_instance = 100000;
    q.resource_limits().max_samples = 0;  // unlimited total, bounded per instance
    q.resource_limits().max_samples = q.resource_limits().max_instances * 100000;
  } else {
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    size_reader(q, std::max(max_instances, 1), 1);
  }
  q.resource_limits().allocated_samples = 4;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  no_data_sharing(q);
  return q;
}

}  // namespace cs::dds
