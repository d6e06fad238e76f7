// Best-effort reader of a run's satellite states (the probe child) and its parent-side control.
// Best effort: the probe costs each writer one more push per sample, and no acknowledgements or repairs.
#include "step_probe.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "SatelliteStatePubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/run_participant.h"
#include "dds/topic_names.h"

namespace cs::bench {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kReadyFd = 3;  // the probe child tells its parent on this descriptor that its reader exists

// Logs (to the probe's log) every participant that leaves the domain or is dropped by lease expiry, with the
// time since the probe started: evidence when a run fails during start-up.
class PeerLog : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const char* what = info.status == Info::DISCOVERED_PARTICIPANT ? "discovered"
                       : info.status == Info::REMOVED_PARTICIPANT  ? "removed (left the domain)"
                       : info.status == Info::DROPPED_PARTICIPANT  ? "DROPPED (lease expired)"
                                                                   : nullptr;
    if (what == nullptr) return;
    std::lock_guard<std::mutex> lock(m_);
    std::cout << "probe: t = " << std::chrono::duration<double>(Clock::now() - start_).count()
              << " s: participant " << info.info.m_participantName.to_string() << " " << what << std::endl;
  }

 private:
  std::mutex m_;
  const Clock::time_point start_ = Clock::now();
};

class StateReader : public fdds::DataReaderListener {
 public:
  StateReader(const ProbeOptions& o) : records_(o.steps + 1) {
    dds::ParticipantOptions po;
    po.domain_id = o.domain_id;
    po.transport = Transport::kShm;
    po.name = "constellation_bench/step-probe";  // no "@<run id>": the run's processes ignore it as a peer
    po.expected_participants = o.satellites + 8;
    po.lease_duration_s = 30;  // the run's processes keep matching the probe even when it lags under load
    dds_ = std::make_unique<dds::RunParticipant>(po, "bench-probe", &peers_, fdds::StatusMask::none());
    fdds::DataReaderQos q = dds::stream_reader_qos(o.satellites);
    q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    reader_ = dds_->reader(dds_->topic<constellation::SatelliteStatePubSubType>(dds::kSatelliteStateTopic), q,
                           o.partition, this);
  }
  ~StateReader() override { dds_.reset(); }  // entities go before the listener does

  void on_data_available(fdds::DataReader* reader) override {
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
      if (st.step() >= records_.size()) continue;
      StepRecord& r = records_[st.step()];
      ++r.count;
      r.latest_source_ns = std::max(r.latest_source_ns, source);
      r.latest_arrival_ns = std::max(r.latest_arrival_ns, arrival);
    }
  }

  void write(const std::string& path) {
    fdds::SubscriptionMatchedStatus sm;
    reader_->get_subscription_matched_status(sm);
    std::lock_guard<std::mutex> lock(m_);
    std::ofstream out(path);
    out << "samples " << samples_ << " matched " << sm.total_count << " steps " << records_.size() << "\n";
    for (const auto& r : records_)
      out << r.count << " " << r.latest_source_ns << " " << r.latest_arrival_ns << "\n";
    if (!out) throw std::runtime_error("cannot write " + path);
  }

 private:
  PeerLog peers_;
  std::unique_ptr<dds::RunParticipant> dds_;
  fdds::DataReader* reader_ = nullptr;
  std::mutex m_;
  std::vector<StepRecord> records_;
  std::uint64_t samples_ = 0;
};

StepTimes analyze(const std::vector<StepRecord>& rec, int satellites) {
  StepTimes t;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const bool full = rec[k].count == static_cast<std::uint32_t>(satellites);
    if (full) ++t.complete_steps;
    if (k == 0 || !full || rec[k - 1].count != static_cast<std::uint32_t>(satellites)) continue;
    t.source_dt_s.push_back(1e-9 *
                            static_cast<double>(rec[k].latest_source_ns - rec[k - 1].latest_source_ns));
    t.arrival_dt_s.push_back(1e-9 *
                             static_cast<double>(rec[k].latest_arrival_ns - rec[k - 1].latest_arrival_ns));
  }
  return t;
}

}  // namespace

int run_probe_child(const ProbeOptions& o) {
  // Fast DDS's log (stdout) and the peer log go to a file next to the records; "ready" goes to fd 3.
  const int log = ::open((o.out_path + ".log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log >= 0) ::dup2(log, STDOUT_FILENO);
  eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Warning);
  StateReader reader(o);
  if (::write(kReadyFd, "ready\n", 6) != 6) return 1;
  ::close(kReadyFd);
  char buf[64];
  while (::read(STDIN_FILENO, buf, sizeof buf) > 0) {
  }
  reader.write(o.out_path);
  return 0;
}

ProbeProcess::ProbeProcess(const std::string& self_exe, const ProbeOptions& o) : o_(o) {
  std::vector<std::string> args{self_exe,
                                "--probe",
                                "--probe-domain",
                                std::to_string(o.domain_id),
                                "--probe-partition",
                                o.partition,
                                "--probe-satellites",
                                std::to_string(o.satellites),
                                "--probe-steps",
                                std::to_string(o.steps),
                                "--probe-out",
                                o.out_path};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int ctl[2], ready[2];
  if (::pipe2(ctl, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  if (::pipe2(ready, O_CLOEXEC) != 0) {
    ::close(ctl[0]);
    ::close(ctl[1]);
    throw std::runtime_error("pipe failed");
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) _exit(127);
    ::dup2(ctl[0], STDIN_FILENO);
    if (ready[1] == kReadyFd) {
      ::fcntl(kReadyFd, F_SETFD, 0);
    } else {
      ::dup2(ready[1], kReadyFd);
    }
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  ::close(ctl[0]);
  ::close(ready[1]);
  ctl_fd_ = ctl[1];
  // Wait for "ready" (the reader exists), at most 20 s.
  std::string got;
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (got.find('\n') == std::string::npos && Clock::now() < deadline) {
    pollfd p{ready[0], POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      char buf[64];
      const ssize_t n = ::read(ready[0], buf, sizeof buf);
      if (n <= 0) break;
      got.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(ready[0]);
  if (got.rfind("ready", 0) != 0) {
    ::close(ctl_fd_);
    ctl_fd_ = -1;
    wait_child(0);
    throw std::runtime_error("the step probe did not start");
  }
}

ProbeProcess::~ProbeProcess() {
  if (ctl_fd_ >= 0) ::close(ctl_fd_);
  if (!reaped_) wait_child(0);
}

int ProbeProcess::wait_child(double seconds) {
  int status = 0;
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    if (::waitpid(pid_, &status, WNOHANG) == pid_) break;
    if (Clock::now() >= deadline) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  reaped_ = true;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

StepTimes ProbeProcess::finish() {
  ::close(ctl_fd_);
  ctl_fd_ = -1;
  const int code = wait_child(10);
  StepTimes t;
  if (code != 0) {
    t.error = "the step probe process failed (exit code " + std::to_string(code) + ")";
    return t;
  }
  std::ifstream in(o_.out_path);
  std::string w1, w2, w3;
  std::size_t n = 0;
  int matched = 0;
  std::uint64_t samples = 0;
  in >> w1 >> samples >> w2 >> matched >> w3 >> n;
  std::vector<StepRecord> rec(n);
  for (auto& r : rec) in >> r.count >> r.latest_source_ns >> r.latest_arrival_ns;
  if (!in || w1 != "samples") {
    t.error = "cannot read the step probe's records " + o_.out_path;
    return t;
  }
  t = analyze(rec, o_.satellites);
  t.samples = samples;
  t.matched_writers = matched;
  t.ok = true;
  return t;
}

}  // namespace cs::bench
