// MCAP sink of the recorder: schemas from the embedded IDL, channels per topic, simulated log times.
#include "recording_sink.h"

#include <cmath>

#include "embedded_idl.h"

namespace cs {

RecordingSink::RecordingSink(RecordingSinkOptions o) : o_(std::move(o)) {
  writer_ = std::make_unique<recording::McapWriter>(o_.path, o_.mcap);
  for (const auto& s : o_.satellites) {
    if (last_state_step_.emplace(s, -1).second) held_through_.insert(-1);
  }
}

int RecordingSink::add_topic(const TappedTopic& t) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint16_t schema_id = 0;
  const recording::IdlStruct* type = nullptr;
  auto it = schema_of_type_.find(t.type_name);
  const auto text = idl_text_for_type(t.type_name);
  if (it != schema_of_type_.end()) {
    schema_id = it->second;
  } else if (text) {
    schema_id = writer_->add_schema(t.type_name, "omgidl", *text);
    schema_of_type_[t.type_name] = schema_id;
  }
  if (text) {
    try {
      schemas_.push_back(std::make_unique<recording::IdlSchema>(recording::IdlSchema::parse(*text)));
      type = schemas_.back()->find_struct(t.type_name);
    } catch (const std::exception&) {
      type = nullptr;  // recorded all the same; times fall back to the latest known
    }
  }
  Channel c;
  c.id = writer_->add_channel(schema_id, t.topic, "cdr", t.qos);
  c.topic = t.topic;
  c.type = type;
  c.is_state = t.topic == o_.state_topic;
  c.must_be_complete = !(type != nullptr && schemas_.back()->digest_excluded());
  channels_.push_back(c);
  return static_cast<int>(channels_.size() - 1);
}

std::uint64_t RecordingSink::inspect(Channel& c, const std::vector<std::uint8_t>& bytes,
                                     std::string* instance, std::uint64_t* step) {
  if (c.type == nullptr) return latest_time_ns_;
  const recording::DecodedMessage m = recording::decode_cdr(*c.type, bytes.data(), bytes.size());
  std::uint64_t t_ns = latest_time_ns_;
  const recording::FieldValue* st = m.find("step");
  if (st != nullptr) {
    *step = st->u;
    t_ns = static_cast<std::uint64_t>(std::llround(static_cast<double>(st->u) * o_.step_s * 1e9));
  }
  if (const auto* t = m.find("t_s"); t != nullptr && std::isfinite(t->d) && t->d >= 0) {
    t_ns = static_cast<std::uint64_t>(std::llround(t->d * 1e9));
  }
  if (st != nullptr && c.must_be_complete) {
    for (const auto& f : m.fields) {
      if (f.key) *instance += (instance->empty() ? "" : "/") + f.to_text();
    }
  }
  return t_ns;
}

void RecordingSink::track(const Channel& c, const std::string& instance, std::uint64_t step) {
  std::int64_t* last = nullptr;
  bool new_stream = false;
  std::int64_t stride = 1;
  if (c.is_state) {
    auto it = last_state_step_.find(instance);
    if (it == last_state_step_.end()) return;  // not a satellite of this run
    last = &it->second;
  } else {
    const std::string key = c.topic + " [" + instance + "]";
    const auto [it, inserted] = last_stream_step_.emplace(key, -1);
    last = &it->second;
    new_stream = inserted;
    if (const auto st = o_.stride_steps.find(c.topic); st != o_.stride_steps.end())
      stride = static_cast<std::int64_t>(st->second);
  }
  // What the stream holds through: a state its step, another stream's sample of step k its steps up to
  // k + stride − 1 (held_locked).
  auto held_through = [&](std::int64_t k) { return c.is_state ? k : k + stride; };
  const std::int64_t expected = *last < 0 ? 0 : *last + (c.is_state ? 1 : stride);
  if (*last >= 0 && static_cast<std::int64_t>(step) <= *last) {
    ++repeated_samples_;  // a restarted satellite sends the steps since its checkpoint again
    return;
  }
  if (static_cast<std::int64_t>(step) != expected && error_.empty()) {
    error_ = "recording gap: " + c.topic + " [" + instance + "] went from step " + std::to_string(*last) +
             " to " + std::to_string(step);
  }
  if (!new_stream) held_through_.erase(held_through_.find(held_through(*last)));
  *last = static_cast<std::int64_t>(step);
  held_through_.insert(held_through(*last));
}

bool RecordingSink::add_sample(int channel, const std::vector<std::uint8_t>& bytes, bool from_run) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) return false;
  Channel& c = channels_.at(static_cast<std::size_t>(channel));
  std::string instance;
  std::uint64_t step = 0;
  std::uint64_t t_ns = latest_time_ns_;
  if (!from_run) {
    // Recorded as it crossed the wire, at the current log time; never decoded into the completeness checks.
    ++foreign_samples_;
  } else {
    try {
      t_ns = inspect(c, bytes, &instance, &step);
    } catch (const std::exception& e) {
      if (error_.empty()) error_ = "undecodable sample on " + c.topic + ": " + e.what();
    }
  }
  if (!chunk_open_) {
    chunk_started_ = std::chrono::steady_clock::now();
    chunk_open_ = true;
  }
  writer_->write_message(c.id, c.sequence++, t_ns, t_ns, bytes.data(), bytes.size());
  ++c.count;
  if (t_ns > latest_time_ns_) latest_time_ns_ = t_ns;
  if (instance.empty()) return false;
  track(c, instance, step);
  const std::int64_t held = held_locked();
  const bool at_end =
      o_.last_step != UINT64_MAX && held >= static_cast<std::int64_t>(o_.last_step) && notified_step_ < held;
  if (at_end || held >= notified_step_ + static_cast<std::int64_t>(o_.notify_every_steps)) {
    notified_step_ = held;
    return true;
  }
  return false;
}

std::int64_t RecordingSink::held_locked() const {
  return held_through_.empty() ? -1 : *held_through_.begin();
}

void RecordingSink::add_loss(int channel, int count) {
  std::lock_guard<std::mutex> lock(mutex_);
  Channel& c = channels_.at(static_cast<std::size_t>(channel));
  c.lost += static_cast<std::uint64_t>(std::max(count, 0));
  if (c.must_be_complete && error_.empty()) {
    error_ =
        std::to_string(count) + " sample(s) of " + c.topic + " lost (the recorder fell behind its writers)";
  }
}

std::map<std::string, std::uint64_t> RecordingSink::tolerated_losses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::uint64_t> m;
  for (const auto& c : channels_) {
    if (c.lost > 0 && !c.must_be_complete) m[c.topic] += c.lost;
  }
  return m;
}

void RecordingSink::add_metadata(const std::string& name, const std::map<std::string, std::string>& entries) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) return;
  writer_->add_metadata(name, entries);
  chunk_open_ = false;
}

void RecordingSink::flush_if_older_than_limit() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_ || !chunk_open_) return;
  if (std::chrono::duration<double>(std::chrono::steady_clock::now() - chunk_started_).count() <
      o_.chunk_max_wall_s) {
    return;
  }
  writer_->flush_chunk();
  chunk_open_ = false;
}

void RecordingSink::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) return;
  writer_->close();
  closed_ = true;
}

std::uint64_t RecordingSink::held_state_step() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t lo = held_locked();
  return lo < 0 ? 0 : static_cast<std::uint64_t>(lo);
}

std::string RecordingSink::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

std::uint64_t RecordingSink::message_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t n = 0;
  for (const auto& c : channels_) n += c.count;
  return n;
}

std::map<std::string, std::uint64_t> RecordingSink::counts_by_topic() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::uint64_t> m;
  for (const auto& c : channels_) m[c.topic] += c.count;
  return m;
}

}  // namespace cs
