// A DDS reader in the benchmark process on a run's satellite state stream: for every step it keeps the latest
// source timestamp and arrival time over the satellites, from which the per-step wall times are taken.
#pragma once
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "dds/run_participant.h"

namespace cs::bench {

struct StepTimes {
  std::vector<double>
      source_dt_s;  // t(k) - t(k-1), t = latest source timestamp of step k over all satellites
  std::vector<double> arrival_dt_s;  // the same with the arrival times in this process
  std::uint64_t complete_steps = 0;  // steps whose state arrived from every satellite
  std::uint64_t samples = 0;
  int matched_writers = 0;           // at the end
  std::uint64_t last_full_step = 0;  // the highest step received from every satellite
};

class StepProbe : public eprosima::fastdds::dds::DataReaderListener {
 public:
  // partition: e.g. "cs.<hex launcher pid>-*", which matches the run's partition "cs.<run id>".
  StepProbe(int domain_id, const std::string& partition, int satellites, std::uint64_t steps);
  ~StepProbe() override;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  StepTimes result() const;

 private:
  struct Step {
    int count = 0;
    std::int64_t latest_source_ns = 0;
    std::int64_t latest_arrival_ns = 0;
  };
  int satellites_;
  std::unique_ptr<dds::RunParticipant> dds_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  mutable std::mutex m_;
  std::vector<Step> steps_;
  std::uint64_t samples_ = 0;
};

}  // namespace cs::bench
