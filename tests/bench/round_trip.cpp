// Ping/pong of the round-trip measurement over Fast DDS, with the simulator's state message as the payload.
#include "round_trip.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "SatelliteStatePubSubTypes.h"
#include "bench_stats.h"
#include "dds/run_participant.h"

namespace cs::bench {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kPingTopic = "bench/ping";
constexpr const char* kPongTopic = "bench/pong";
constexpr std::uint64_t kStopSeq = std::numeric_limits<std::uint64_t>::max();

fdds::DataWriterQos rtt_writer_qos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 8;
  q.data_sharing().off();  // as the run's topics (and a keyed type never uses it anyway)
  return q;
}

fdds::DataReaderQos rtt_reader_qos() {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 8;
  q.data_sharing().off();
  return q;
}

dds::ParticipantOptions rtt_participant(int domain_id, const char* name) {
  dds::ParticipantOptions po;
  po.domain_id = domain_id;
  po.transport = Transport::kShm;
  po.name = name;
  po.expected_participants = 4;
  return po;
}

class Echo : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    constellation::SatelliteState s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (s.step() == kStopSeq) {
        std::lock_guard<std::mutex> lock(m);
        stop = true;
        cv.notify_all();
        continue;
      }
      writer->write(&s);
    }
  }
  fdds::DataWriter* writer = nullptr;
  std::mutex m;
  std::condition_variable cv;
  bool stop = false;
};

}  // namespace

int run_pong(int domain_id) {
  Echo echo;
  {
    dds::RunParticipant p(rtt_participant(domain_id, "constellation_bench/pong"), "bench-rtt");
    auto* state = p.topic<constellation::SatelliteStatePubSubType>(kPingTopic);
    auto* back = p.topic<constellation::SatelliteStatePubSubType>(kPongTopic);
    echo.writer = p.writer(back, rtt_writer_qos());
    p.reader(state, rtt_reader_qos(), "", &echo);
    std::unique_lock<std::mutex> lock(echo.m);
    // Bounded: the ping side stops us, and PR_SET_PDEATHSIG covers its death.
    if (!echo.cv.wait_for(lock, std::chrono::minutes(5), [&] { return echo.stop; })) return 3;
  }
  return 0;
}

RoundTripResult measure_round_trip(const std::string& self_exe, int domain_id, int warmup, int measured) {
  const std::string domain = std::to_string(domain_id);
  std::vector<std::string> argv_s{self_exe, "--pong", "--rtt-domain", domain};
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error("fork failed");
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) _exit(127);
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  bool reaped = false;
  int exit_code = -1;
  auto try_reap = [&] {
    int status = 0;
    if (!reaped && ::waitpid(child, &status, WNOHANG) == child) {
      reaped = true;
      exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return reaped;
  };
  // Waits up to `seconds` for the child, then kills it; the pid stays ours until it is reaped here.
  auto reap = [&](double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (!try_reap() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!reaped) {
      ::kill(child, SIGKILL);
      int status = 0;
      ::waitpid(child, &status, 0);
      reaped = true;
    }
  };

  RoundTripResult r;
  try {
    dds::RunParticipant p(rtt_participant(domain_id, "constellation_bench/ping"), "bench-rtt");
    auto* writer = p.writer(p.topic<constellation::SatelliteStatePubSubType>(kPingTopic), rtt_writer_qos());
    auto* reader = p.reader(p.topic<constellation::SatelliteStatePubSubType>(kPongTopic), rtt_reader_qos());
    fdds::WaitSet ws;
    auto& cond = reader->get_statuscondition();
    cond.set_enabled_statuses(fdds::StatusMask::data_available());
    ws.attach_condition(cond);

    const auto match_deadline = Clock::now() + std::chrono::seconds(20);
    for (;;) {
      fdds::PublicationMatchedStatus pm;
      fdds::SubscriptionMatchedStatus sm;
      writer->get_publication_matched_status(pm);
      reader->get_subscription_matched_status(sm);
      if (pm.current_count >= 1 && sm.current_count >= 1) break;
      if (try_reap()) throw std::runtime_error("the pong process ended early");
      if (Clock::now() > match_deadline) {
        reap(0);
        throw std::runtime_error("ping and pong did not match within 20 s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }

    constellation::SatelliteState out, in;
    out.sat_id("ping");
    fdds::SampleInfo info;
    std::uint64_t seq = 0;
    // Sends one ping and waits for its echo; false after 1 s without it (a lost echo while matching settles).
    auto one = [&](double& us) {
      out.step(++seq);
      const auto t0 = Clock::now();
      writer->write(&out);
      const auto deadline = t0 + std::chrono::seconds(1);
      for (;;) {
        while (reader->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK) {
          if (info.valid_data && in.step() == seq) {
            us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
            return true;
          }
        }
        const auto now = Clock::now();
        if (now >= deadline) return false;
        fdds::ConditionSeq active;
        const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now).count();
        ws.wait(active, eprosima::fastrtps::Duration_t(static_cast<int32_t>(left / 1000000000),
                                                       static_cast<uint32_t>(left % 1000000000)));
      }
    };
    double us = 0;
    int warm_ok = 0;
    for (int tries = 0; warm_ok < warmup && tries < warmup + 30; ++tries) {
      if (one(us)) ++warm_ok;
    }
    if (warm_ok < warmup) {
      reap(0);
      throw std::runtime_error("no stable echo from the pong process during warm-up");
    }
    for (int i = 0; i < measured; ++i) {
      if (one(us)) {
        r.rtt_us.push_back(us);
      } else {
        ++r.timeouts;
      }
    }
    out.step(kStopSeq);
    writer->write(&out);
    // Let the stop sample be delivered before the participant goes away.
    fdds::PublicationMatchedStatus pm;
    const auto stop_deadline = Clock::now() + std::chrono::seconds(2);
    while (Clock::now() < stop_deadline) {
      if (try_reap()) break;
      writer->get_publication_matched_status(pm);
      if (pm.current_count == 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } catch (...) {
    reap(0);
    throw;
  }
  reap(3.0);
  if (exit_code != 0)
    throw std::runtime_error("the pong process failed (exit code " + std::to_string(exit_code) + ")");
  r.median_us = percentile(r.rtt_us, 50);
  r.p99_us = percentile(r.rtt_us, 99);
  r.max_us = r.rtt_us.empty() ? 0 : *std::max_element(r.rtt_us.begin(), r.rtt_us.end());
  return r;
}

}  // namespace cs::bench
