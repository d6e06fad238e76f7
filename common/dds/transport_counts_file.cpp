// The counts file: the samples, the JSON written at exit (tmp file, then rename: a reader never sees half
// a file) and its reading back.
#include "dds/transport_counts_file.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <system_error>

#include <nlohmann/json.hpp>

namespace cs::dds {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::int64_t kSamplePeriodNs = 20'000'000;
// 82 s of samples at 20 ms; a longer run halves the samples kept and doubles the period each time.
constexpr std::size_t kSeriesCapacity = 4096;

struct CountsFile {
  std::string path;
  std::string executable;
  std::vector<std::string> command_line;
  std::mutex series_mutex;
  std::vector<CountsSample> series;
  std::atomic<std::int64_t> period_ns{kSamplePeriodNs};
  std::atomic<std::int64_t> next_sample_ns{0};  // steady clock
  std::mutex write_mutex;  // one writer of the file at a time (exit, a transport closing)
};

// Made once and never destroyed: the counting transports and the writers use it until the process is gone.
std::atomic<CountsFile*> g_file{nullptr};
std::once_flag g_started;

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::int64_t system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

CountsSample sample_now() {
  CountsSample s;
  s.counts = summary_of(total_of(transport_counts()));
  s.t_ns = system_now_ns();
  return s;
}

std::string executable_name() {
  std::error_code ec;
  std::string name = fs::read_symlink("/proc/self/exe", ec).filename().string();
  const std::string deleted = " (deleted)";  // the binary was replaced while the process runs
  if (name.size() > deleted.size() &&
      name.compare(name.size() - deleted.size(), deleted.size(), deleted) == 0)
    name.resize(name.size() - deleted.size());
  if (ec || name.empty()) std::ifstream("/proc/self/comm") >> name;
  return name;
}

std::vector<std::string> command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  std::size_t begin = 0;
  while (begin < all.size()) {
    const std::size_t end = std::min(all.find('\0', begin), all.size());
    args.push_back(all.substr(begin, end - begin));
    begin = end + 1;
  }
  return args;
}

json message_counts_json(const MessageCounts& m, bool sent) {
  json user = json::object(), builtin = json::object();
  for (std::size_t k = 0; k < kSubmessageKinds; ++k) {
    const char* name = submessage_kind_name(static_cast<SubmessageKind>(k));
    user[name] = m.user[k];
    builtin[name] = m.builtin[k];
  }
  json j = {{"messages", m.messages}, {"bytes", m.bytes},   {"not_rtps", m.not_rtps},
            {"user", user},           {"builtin", builtin}, {"info", m.info},
            {"secure", m.secure},     {"other", m.other},   {"malformed", m.malformed}};
  if (sent) {
    j["destinations"] = m.destinations;
    j["failures"] = m.failures;
  }
  return j;
}

MessageCounts message_counts_of(const json& j) {
  MessageCounts m;
  m.messages = j.value("messages", std::uint64_t{0});
  m.bytes = j.value("bytes", std::uint64_t{0});
  m.not_rtps = j.value("not_rtps", std::uint64_t{0});
  m.failures = j.value("failures", std::uint64_t{0});
  m.destinations = j.value("destinations", std::uint64_t{0});
  for (std::size_t k = 0; k < kSubmessageKinds; ++k) {
    const char* name = submessage_kind_name(static_cast<SubmessageKind>(k));
    if (j.contains("user")) m.user[k] = j.at("user").value(name, std::uint64_t{0});
    if (j.contains("builtin")) m.builtin[k] = j.at("builtin").value(name, std::uint64_t{0});
  }
  m.info = j.value("info", std::uint64_t{0});
  m.secure = j.value("secure", std::uint64_t{0});
  m.other = j.value("other", std::uint64_t{0});
  m.malformed = j.value("malformed", std::uint64_t{0});
  return m;
}

json transport_counts_json(const TransportCounts& c) {
  return {{"received", message_counts_json(c.received, false)}, {"sent", message_counts_json(c.sent, true)}};
}

TransportCounts transport_counts_of(const json& j) {
  TransportCounts c;
  if (j.contains("received")) c.received = message_counts_of(j.at("received"));
  if (j.contains("sent")) c.sent = message_counts_of(j.at("sent"));
  return c;
}

ProcessTransportCounts process_counts_of(const json& j) {
  ProcessTransportCounts p;
  p.pid = j.value("pid", 0);
  p.executable = j.value("executable", "");
  p.command_line = j.value("command_line", std::vector<std::string>{});
  p.written = j.value("written", "");
  if (j.contains("transports")) {
    for (const auto& [name, t] : j.at("transports").items()) p.transports[name] = transport_counts_of(t);
  }
  p.total = j.contains("total") ? transport_counts_of(j.at("total")) : total_of(p.transports);
  if (j.contains("series")) {
    const json& s = j.at("series");
    const auto fields = s.value("fields", std::vector<std::string>{});
    for (const json& row : s.value("rows", json::array())) {
      CountsSample c;
      for (std::size_t i = 0; i < fields.size() && i < row.size(); ++i) {
        if (fields[i] == "t_ns") {
          c.t_ns = row[i].get<std::int64_t>();
          continue;
        }
        for (std::size_t f = 0; f < kSummaryFields; ++f) {
          if (fields[i] == summary_field_name(static_cast<SummaryField>(f))) {
            c.counts[f] = row[i].get<std::uint64_t>();
          }
        }
      }
      p.series.push_back(c);
    }
  }
  return p;
}

}  // namespace

CountsSummary ProcessTransportCounts::at(std::int64_t t_ns) const {
  if (series.empty()) return summary_of(total);
  if (t_ns <= series.front().t_ns) return series.front().counts;
  if (t_ns >= series.back().t_ns) return series.back().counts;
  const auto after = std::upper_bound(series.begin(), series.end(), t_ns,
                                      [](std::int64_t t, const CountsSample& s) { return t < s.t_ns; });
  const auto before = std::prev(after);
  const double span = static_cast<double>(after->t_ns - before->t_ns);
  const double w = span > 0 ? static_cast<double>(t_ns - before->t_ns) / span : 0.0;
  CountsSummary out{};
  for (std::size_t f = 0; f < kSummaryFields; ++f) {
    const double a = static_cast<double>(before->counts[f]);
    const double b = static_cast<double>(after->counts[f]);
    out[f] = static_cast<std::uint64_t>(std::llround(a + w * (b - a)));
  }
  return out;
}

void start_transport_counts_file(const std::string& dir) {
  std::call_once(g_started, [&dir] {
    std::error_code ec;
    fs::create_directories(dir, ec);
    auto* f = new CountsFile;
    f->path = (fs::path(dir) / (std::to_string(::getpid()) + ".json")).string();
    f->executable = executable_name();
    f->command_line = command_line();
    f->series.reserve(kSeriesCapacity);
    f->series.push_back(sample_now());
    f->next_sample_ns.store(steady_now_ns() + kSamplePeriodNs);
    g_file.store(f);
    std::atexit([] { write_transport_counts_file("exit"); });
  });
}

void sample_transport_counts_if_due() {
  CountsFile* f = g_file.load();
  if (f == nullptr) return;
  const std::int64_t now = steady_now_ns();
  std::int64_t due = f->next_sample_ns.load(std::memory_order_relaxed);
  // One thread takes the sample that is due; the others go on.
  if (now < due || !f->next_sample_ns.compare_exchange_strong(due, now + f->period_ns.load())) return;
  std::lock_guard<std::mutex> lock(f->series_mutex);
  if (f->series.size() == kSeriesCapacity) {
    for (std::size_t i = 0; 2 * i < f->series.size(); ++i) f->series[i] = f->series[2 * i];
    f->series.resize((f->series.size() + 1) / 2);
    f->period_ns.store(2 * f->period_ns.load());
  }
  f->series.push_back(sample_now());  // the time taken under the lock: the series stays in order
}

void write_transport_counts_file(const char* reason) {
  CountsFile* f = g_file.load();
  if (f == nullptr) return;
  std::lock_guard<std::mutex> write_lock(f->write_mutex);
  std::vector<CountsSample> series;
  {
    std::lock_guard<std::mutex> lock(f->series_mutex);
    series = f->series;
    series.push_back(sample_now());
  }
  const auto per_transport = transport_counts();
  json transports = json::object();
  for (const auto& [name, c] : per_transport) transports[name] = transport_counts_json(c);
  json fields = json::array({"t_ns"});
  for (std::size_t k = 0; k < kSummaryFields; ++k)
    fields.push_back(summary_field_name(static_cast<SummaryField>(k)));
  json rows = json::array();
  for (const CountsSample& s : series) {
    json row = json::array({s.t_ns});
    for (std::uint64_t v : s.counts) row.push_back(v);
    rows.push_back(std::move(row));
  }
  const json j = {{"pid", ::getpid()},
                  {"executable", f->executable},
                  {"command_line", f->command_line},
                  {"written", reason},
                  {"time_ns", system_now_ns()},
                  {"transports", transports},
                  {"total", transport_counts_json(total_of(per_transport))},
                  {"series",
                   {{"clock", "system, ns since the epoch"},
                    {"period_ms", 1e-6 * static_cast<double>(f->period_ns.load())},
                    {"fields", fields},
                    {"rows", rows}}}};
  const std::string tmp = f->path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return;
    out << j.dump() << "\n";
    if (!out) return;
  }
  std::error_code ec;
  fs::rename(tmp, f->path, ec);
}

std::vector<ProcessTransportCounts> read_transport_counts(const std::string& dir) {
  std::vector<ProcessTransportCounts> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() != ".json") continue;
    try {
      std::ifstream in(entry.path());
      out.push_back(process_counts_of(json::parse(in)));
    } catch (const std::exception&) {
      // Not a counts file (or a broken one): left out.
    }
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.pid < b.pid; });
  return out;
}

}  // namespace cs::dds
