// Satellite-state reader of the benchmark (see the header). The run's QoS: stream_reader_qos, keyed by
// sat_id.
#include "step_probe.h"

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "SatelliteStatePubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/topic_names.h"

namespace cs::bench {

namespace fdds = eprosima::fastdds::dds;

StepProbe::StepProbe(int domain_id, const std::string& partition, int satellites, std::uint64_t steps)
    : satellites_(satellites), steps_(steps + 1) {
  dds::ParticipantOptions po;
  po.domain_id = domain_id;
  po.transport = Transport::kShm;
  po.name = "constellation_bench/step-probe";  // no "@<run id>": the run's processes ignore it as a peer
  po.expected_participants = satellites + 8;
  dds_ = std::make_unique<dds::RunParticipant>(po, "bench-probe");
  reader_ = dds_->reader(dds_->topic<constellation::SatelliteStatePubSubType>(dds::kSatelliteStateTopic),
                         dds::stream_reader_qos(satellites), partition, this);
}

StepProbe::~StepProbe() {
  // Entities go before the listener does.
  dds_.reset();
}

void StepProbe::on_data_available(fdds::DataReader* reader) {
  constellation::SatelliteState st;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const std::int64_t arrival = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count();
    const std::int64_t source = info.source_timestamp.to_ns();
    std::lock_guard<std::mutex> lock(m_);
    ++samples_;
    if (st.step() >= steps_.size()) continue;
    Step& s = steps_[st.step()];
    ++s.count;
    s.latest_source_ns = std::max(s.latest_source_ns, source);
    s.latest_arrival_ns = std::max(s.latest_arrival_ns, arrival);
  }
}

StepTimes StepProbe::result() const {
  if (const char* dbg = std::getenv("BENCH_DEBUG_PROBE")) {
    std::ofstream o(dbg);
    for (std::size_t k = 0; k < steps_.size(); ++k) o << k << " " << steps_[k].count << " " << steps_[k].latest_source_ns << " " << steps_[k].latest_arrival_ns << "\n";
  }
  StepTimes r;
  fdds::SubscriptionMatchedStatus sm;
  reader_->get_subscription_matched_status(sm);
  r.matched_writers = sm.total_count;
  std::lock_guard<std::mutex> lock(m_);
  r.samples = samples_;
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    const bool full = steps_[k].count == satellites_;
    if (full) {
      ++r.complete_steps;
      r.last_full_step = k;
    }
    if (k == 0 || !full || steps_[k - 1].count != satellites_) continue;
    r.source_dt_s.push_back(1e-9 *
                            static_cast<double>(steps_[k].latest_source_ns - steps_[k - 1].latest_source_ns));
    r.arrival_dt_s.push_back(
        1e-9 * static_cast<double>(steps_[k].latest_arrival_ns - steps_[k - 1].latest_arrival_ns));
  }
  return r;
}

}  // namespace cs::bench
