// The launcher's progress reader and progress line — see run_progress.h.
#include "run_progress.h"

#include <unistd.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "ProcessStatusPubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/service_timing.h"
#include "dds/topic_names.h"

namespace cs {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

// How often the progress line is drawn again: on a terminal it is redrawn in place, 4 times a second reads
// as live; in a log file each one is a line, and one every 2 s keeps a long run's log short.
constexpr std::chrono::milliseconds kProgressPeriodOnTerminal{250};
constexpr std::chrono::milliseconds kProgressPeriodInLog{2000};

}  // namespace

void RunProgress::open(fdds::WaitSet& ws) {
  dds::ParticipantOptions po;
  po.domain_id = plan_.sc.run.domain_id;
  po.transport = plan_.sc.run.transport;
  if (!plan_.ds_endpoint.empty()) po.transport.discovery_server = plan_.ds_endpoint;
  if (plan_.hosts) {
    if (plan_.hosts->launcher_address.empty()) return;
    po.transport.interface = plan_.hosts->launcher_address;
  }
  if (!plan_.security_dir.empty()) {
    po.security_dir = plan_.security_dir;
    po.security_identity = "launcher";
  }
  po.name = "constellation@" + plan_.run_id;
  po.expected_participants = dds::expected_participants(plan_.sc.satellites.size());
  po.lease_duration_s = dds::lease_duration_s(plan_.sc.satellites.size());
  dds_ = std::make_unique<dds::RunParticipant>(po, plan_.run_id);
  status_reader_ =
      dds_->reader(dds_->topic<constellation::ProcessStatusPubSubType>(dds::kProcessStatusTopic),
                   dds::latched_reader_qos(false, dds::status_instances(plan_.sc.satellites.size())));
  auto& c = status_reader_->get_statuscondition();
  c.set_enabled_statuses(fdds::StatusMask::data_available());
  ws.attach_condition(c);
}

void RunProgress::close(fdds::WaitSet& ws) {
  if (status_reader_ != nullptr) ws.detach_condition(status_reader_->get_statuscondition());
  status_reader_ = nullptr;
  dds_.reset();
}

void RunProgress::drain() {
  if (status_reader_ == nullptr) return;
  constellation::ProcessStatus st;
  fdds::SampleInfo info;
  while (status_reader_->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || st.run_id().to_string() != plan_.run_id) continue;
    if (st.role() == constellation::ROLE_SATELLITE) sat_step_[st.name().to_string()] = st.step();
    if (st.role() == constellation::ROLE_SATELLITE && st.wall_s() > 0)
      last_wall_ = std::max(last_wall_, st.wall_s());
  }
}

std::uint64_t RunProgress::step_of(const std::string& satellite_process) const {
  auto it = sat_step_.find(satellite_process);
  return it == sat_step_.end() ? 0 : it->second;
}

void RunProgress::show(bool force) {
  if (plan_.options.quiet) return;
  const auto period = isatty(2) ? kProgressPeriodOnTerminal : kProgressPeriodInLog;
  if (!force && Clock::now() - last_progress_ < period) return;
  last_progress_ = Clock::now();
  const Scenario& sc = plan_.sc;
  std::uint64_t min_step = sat_step_.size() == sc.satellites.size() ? UINT64_MAX : 0;
  for (const auto& [n, s] : sat_step_) min_step = std::min(min_step, s);
  if (min_step == UINT64_MAX) min_step = 0;
  const double t = static_cast<double>(min_step) * sc.step_s;
  const double pct = 100.0 * t / sc.duration_s;
  std::ostringstream line;
  line << std::fixed << std::setprecision(0) << "t = " << t << " s / " << sc.duration_s << " s  ("
       << std::setprecision(1) << pct << " %)  " << std::setprecision(0)
       << (last_wall_ > 0 ? t / last_wall_ : 0.0) << "x real time";
  if (isatty(2)) {
    std::cerr << "\r" << line.str() << "    " << std::flush;
  } else {
    std::cerr << line.str() << std::endl;
  }
  shown_ = true;
}

void RunProgress::end_line() const {
  if (shown_ && isatty(2)) std::cerr << std::endl;
}

}  // namespace cs
