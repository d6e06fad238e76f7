// Where the recorder's samples go: one MCAP file (docs/architecture.md "Recording"). One schema per type (the
// type's IDL text, "omgidl"), one channel per topic ("cdr", the writer's QoS as metadata), log and publish
// time = simulated time from the scenario epoch (read from the sample's own t_s or step field through its
// IDL), chunks closed by size or age so that a crash loses at most the open chunk. It also tracks the last
// step of every instance of every reproducible keyed stream (satellite states, environment samples, later
// telemetry) and checks that none skips a step; the lowest of them is what the recorder confirms to the
// supervisor.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "recording/cdr_decoder.h"
#include "recording/idl_schema.h"
#include "recording/mcap_writer.h"
#include "run_tap.h"

namespace cs {

struct RecordingSinkOptions {
  std::string path;
  recording::McapWriterOptions mcap;
  double step_s = 1;
  double chunk_max_wall_s = 1.0;
  std::vector<std::string> satellites;    // whose state steps are tracked
  std::string state_topic;                // the topic of satellite states
  std::uint64_t notify_every_steps = 50;  // add_sample says so each time the held step advanced this much
  // The run's last step: add_sample says so at once when the held step reaches it (the supervisor ends the
  // run on that confirmation; waiting for the recorder's next poll cost every run up to 250 ms).
  std::uint64_t last_step = UINT64_MAX;
  // Stepped topics published every N steps, not every step (the formation's, at its controller period):
  // their gap check expects steps 0, N, 2N, ...
  std::map<std::string, std::uint64_t> stride_steps;
};

class RecordingSink {
 public:
  explicit RecordingSink(RecordingSinkOptions o);

  int add_topic(const TappedTopic& t);  // returns the channel id
  // Any thread. True when the held state step advanced by notify_every_steps (or reached the end) with it.
  // from_run false (a writer outside the run, an impostor): written, but not part of the gap checks.
  bool add_sample(int channel, const std::vector<std::uint8_t>& bytes, bool from_run = true);
  std::uint64_t notify_every_steps() const { return o_.notify_every_steps; }
  std::uint64_t foreign_samples() const { return foreign_samples_; }
  // Samples of steps already held (a restarted satellite's steps since its checkpoint): recorded, not gaps.
  std::uint64_t repeated_samples() const { return repeated_samples_; }
  // Samples the middleware says are gone: an error on reproducible topics (a hole in the recording); on
  // keep-last state topics marked not reproducible (process status) only counted.
  void add_loss(int channel, int count);
  std::map<std::string, std::uint64_t> tolerated_losses() const;
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& entries);
  void flush_if_older_than_limit();  // closes a chunk older than the limit
  void close();

  // The step up to which the recording is complete: the lowest last state step over every satellite, and
  // over every other stream instance (keyed, with a step field) its last step + 1 (sample k leads to state
  // k + 1). 0 until every satellite has a state. A step skipped by any instance is an error.
  std::uint64_t held_state_step() const;
  std::string error() const;
  std::uint64_t message_count() const;
  std::map<std::string, std::uint64_t> counts_by_topic() const;
  const std::string& path() const { return o_.path; }

 private:
  struct Channel {
    std::uint16_t id = 0;
    std::string topic;
    const recording::IdlStruct* type = nullptr;  // null when the type's IDL is unknown: no decoding
    std::uint32_t sequence = 0;
    std::uint64_t count = 0;
    bool is_state = false;
    bool must_be_complete = true;
    std::uint64_t lost = 0;
  };
  std::int64_t held_locked() const;
  // Decodes what is needed: log time, and (step, instance key) for keyed streams (instance empty otherwise).
  std::uint64_t inspect(Channel& c, const std::vector<std::uint8_t>& bytes, std::string* instance,
                        std::uint64_t* step);
  void track(const Channel& c, const std::string& instance, std::uint64_t step);

  RecordingSinkOptions o_;
  mutable std::mutex mutex_;
  std::unique_ptr<recording::McapWriter> writer_;
  std::map<std::string, std::uint16_t> schema_of_type_;
  std::vector<std::unique_ptr<recording::IdlSchema>> schemas_;
  std::vector<Channel> channels_;
  std::map<std::string, std::int64_t> last_state_step_;   // satellite -> last state step (-1 none)
  std::map<std::string, std::int64_t> last_stream_step_;  // "topic [key]" -> last step of other streams
  // The step each tracked stream holds through (a state: its last step; another stream: its last step +
  // stride − 1 + 1), all of them: the held step is the smallest, found in O(log N) per sample.
  std::multiset<std::int64_t> held_through_;
  std::uint64_t latest_time_ns_ = 0;
  std::atomic<std::uint64_t> foreign_samples_{0};  // from writers outside the run
  std::atomic<std::uint64_t> repeated_samples_{0};
  std::int64_t notified_step_ = -1;
  std::chrono::steady_clock::time_point chunk_started_;
  bool chunk_open_ = false;
  std::string error_;
  bool closed_ = false;
};

}  // namespace cs
