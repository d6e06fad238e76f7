// Generic subscription to every writer of a run (docs/toolchain.md §5: same type name, same keyed-ness,
// inline key hash so that the pass-through type never computes a key).
#include "run_tap.h"

#include <algorithm>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include "dds/service_node.h"
#include "dds/topic_names.h"

namespace cs {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

namespace {

std::string reliability_name(const eprosima::fastrtps::ReliabilityQosPolicy& r) {
  return r.kind == fdds::RELIABLE_RELIABILITY_QOS ? "reliable" : "best_effort";
}

std::string durability_name(const eprosima::fastrtps::DurabilityQosPolicy& d) {
  switch (d.kind) {
    case fdds::VOLATILE_DURABILITY_QOS:
      return "volatile";
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS:
      return "transient_local";
    case fdds::TRANSIENT_DURABILITY_QOS:
      return "transient";
    case fdds::PERSISTENT_DURABILITY_QOS:
      return "persistent";
  }
  return "?";
}

// Reliable, transient-local (history of writers matched a little late), keep-all with no limits, memory
// grown on demand, key hash expected inline (docs/toolchain.md §5).
fdds::DataReaderQos tap_reader_qos() {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_samples = 0;
  q.resource_limits().max_instances = 0;
  q.resource_limits().max_samples_per_instance = 0;
  q.resource_limits().allocated_samples = 64;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  q.expects_inline_qos(true);
  q.data_sharing().off();
  return q;
}

}  // namespace

// One reader per topic: takes each sample in the listener and hands its bytes to the sink.
class RunTap::TopicReader : public fdds::DataReaderListener {
 public:
  TopicReader(RunTap& tap, std::string topic, int channel)
      : tap_(tap), topic_(std::move(topic)), channel_(channel) {}
  // Takes in batches: Fast DDS 2.9's take_next_sample scans the reader's whole history on every call, which
  // turned into a quadratic cost (the recorder at 100 % CPU, the run 5x slower at 16 satellites) whenever
  // out-of-order samples waited there for a repair.
  void on_data_available(fdds::DataReader* r) override {
    for (;;) {
      fdds::LoanableSequence<dds::RawSample> data;
      fdds::SampleInfoSeq infos;
      if (r->take(data, infos, 1024) != ReturnCode_t::RETCODE_OK) return;
      for (fdds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
        if (!infos[i].valid_data) continue;
        tap_.on_sample_(channel_, data[i].bytes,
                        tap_.from_run(infos[i].sample_identity.writer_guid().guidPrefix));
      }
      r->return_loan(data, infos);
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    tap_.matched(topic_, s);
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    tap_.on_loss_(channel_, s.total_count_change);
    tap_.wake_->set_trigger_value(true);
  }
  fdds::DataReader* reader = nullptr;

 private:
  RunTap& tap_;
  std::string topic_;
  int channel_;
};

RunTap::RunTap(const dds::ParticipantOptions& opts, const std::string& run_id,
               std::set<std::string> run_processes, bool restarts_allowed, TopicCallback on_topic,
               SampleCallback on_sample, LossCallback on_loss, fdds::GuardCondition* wake)
    : run_id_(run_id),
      run_processes_(std::move(run_processes)),
      on_topic_(std::move(on_topic)),
      on_sample_(std::move(on_sample)),
      on_loss_(std::move(on_loss)),
      wake_(wake),
      owners_(restarts_allowed) {
  dds_ = std::make_unique<dds::RunParticipant>(opts, run_id, this, fdds::StatusMask::none());
}

RunTap::~RunTap() { dds_.reset(); }

bool RunTap::in_run(const std::vector<std::string>& partitions) const {
  const std::string run = dds::run_partition(run_id_);
  for (const auto& p : partitions) {
    if (p == run || p.rfind(run + ".sat.", 0) == 0) return true;
  }
  return false;
}

void RunTap::on_participant_discovery(fdds::DomainParticipant*, ParticipantDiscoveryInfo&& info) {
  if (info.status != ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
  int generation = 0;
  const std::string proc =
      dds::process_of_participant(info.info.m_participantName.to_string(), run_id_, &generation);
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& prefix = info.info.m_guid.guidPrefix;
  if (!run_processes_.count(proc)) {
    foreign_.insert(prefix);
    return;
  }
  owners_.discovered(proc, generation, prefix);  // the same rule as every process of the run
}

// A writer not yet discovered counts as the run's: its participant's discovery can trail its first samples.
bool RunTap::from_run(const eprosima::fastrtps::rtps::GuidPrefix_t& writer) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return foreign_.count(writer) == 0 && !owners_.impostor(writer);
}

void RunTap::on_publisher_discovery(fdds::DomainParticipant*, WriterDiscoveryInfo&& info) {
  const auto& names = info.info.m_qos.m_partition.names();
  if (!in_run(names)) return;
  if (info.status != WriterDiscoveryInfo::DISCOVERED_WRITER) {
    if (info.status == WriterDiscoveryInfo::REMOVED_WRITER) {
      std::lock_guard<std::mutex> lock(mutex_);
      discovered_[info.info.topicName().to_string()].erase(info.info.guid());
    }
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    discovered_[info.info.topicName().to_string()].insert(info.info.guid());
  }
  TappedTopic t;
  t.topic = info.info.topicName().to_string();
  t.type_name = info.info.typeName().to_string();
  t.keyed = info.info.topicKind() == eprosima::fastrtps::rtps::WITH_KEY;
  t.qos["dds.type_name"] = t.type_name;
  t.qos["dds.topic_kind"] = t.keyed ? "with_key" : "no_key";
  t.qos["dds.reliability"] = reliability_name(info.info.m_qos.m_reliability);
  t.qos["dds.durability"] = durability_name(info.info.m_qos.m_durability);
  std::string parts;
  for (const auto& n : names) parts += (parts.empty() ? "" : ",") + n;
  t.qos["dds.partitions_of_first_writer"] = parts;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!known_topics_.insert(t.topic).second) return;
    pending_[t.topic] = t;
  }
  wake_->set_trigger_value(true);
}

void RunTap::create_pending_readers() {
  std::map<std::string, TappedTopic> todo;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    todo.swap(pending_);
  }
  if (todo.empty()) return;
  auto* sub = dds_->subscriber_in({dds::run_partition(run_id_), dds::run_partition(run_id_) + ".sat.*"});
  for (auto& [name, t] : todo) {
    const int channel = on_topic_(t);
    fdds::TypeSupport ts(new dds::RawPayloadType(t.type_name, t.keyed));
    ts.register_type(dds_->participant());
    fdds::Topic* topic = dds_->participant()->create_topic(t.topic, t.type_name, fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw std::runtime_error("recorder: cannot create topic " + t.topic);
    auto reader = std::make_unique<TopicReader>(*this, t.topic, channel);
    reader->reader = sub->create_datareader(topic, tap_reader_qos(), reader.get(), fdds::StatusMask::all());
    if (reader->reader == nullptr) throw std::runtime_error("recorder: cannot read topic " + t.topic);
    std::lock_guard<std::mutex> lock(mutex_);
    readers_.push_back(std::move(reader));
  }
}

void RunTap::matched(const std::string& topic, const fdds::SubscriptionMatchedStatus& s) {
  GUID_t g = eprosima::fastrtps::rtps::iHandle2GUID(s.last_publication_handle);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::set<GUID_t>& m = matched_[topic];
    if (s.current_count_change > 0) {
      m.insert(g);
    } else if (s.current_count_change < 0) {
      m.erase(g);
    }
    const auto count = static_cast<std::size_t>(std::max(s.current_count, 0));
    const std::set<GUID_t>& seen = discovered_[topic];
    if (count > m.size() && count == seen.size()) m = seen;  // a match whose handle was overwritten
  }
  wake_->set_trigger_value(true);
}

std::uint32_t RunTap::matched_writers_of(const std::string& process) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint32_t n = 0;
  for (const auto& [topic, writers] : matched_) {
    for (const GUID_t& w : writers) {
      if (owners_.owns(w.guidPrefix) && owners_.process_of(w.guidPrefix) == process) ++n;
    }
  }
  return n;
}

}  // namespace cs
