// The summary of a run as the launcher ends it — see run_summary.h.
#include "run_summary.h"

#include <cmath>
#include <filesystem>
#include <iostream>

#include "process/exit_codes.h"
#include "recording/mcap_reader.h"
#include "recording_commands.h"

namespace cs {

// A closed recording's counts come from its summary section (the recorder writes a Statistics record);
// reading the whole file back cost every run's end 0.2 s at 10 satellites with full models, more at 50. A
// file without one (the recorder killed) is read through.
RecordingSummary describe_recording(const std::string& path) {
  recording::McapReader reader(path);
  RecordingSummary s;
  const std::optional<recording::McapReadReport> summary = reader.read_summary();  // with its statistics
  if (summary) {
    for (const auto& [id, n] : summary->statistics->channel_message_counts) {
      const auto ch = reader.channels().find(id);
      if (ch != reader.channels().end()) s.messages_per_topic[ch->second.topic] += n;
    }
  }
  const recording::McapReadReport r =
      summary ? *summary : reader.read([&](const recording::McapMessageView& m) {
        ++s.messages_per_topic[reader.channels().at(m.channel_id).topic];
      });
  for (const auto& [id, ch] : reader.channels()) s.messages_per_topic.emplace(ch.topic, 0);
  s.file = path;
  s.bytes = std::filesystem::file_size(path);
  s.messages = r.messages;
  s.chunks = r.chunks;
  s.complete = r.has_summary && r.has_footer && !r.truncated;
  return s;
}

int summarise_completed_run(const RunPlan& plan, const std::vector<SatelliteRestart>& restarts) {
  const RunCommandOptions& o = plan.options;
  const bool recording = plan.sc.recording.enabled;
  if (!restarts.empty()) add_restarts_to_run_summary(plan.out_dir, restarts);
  std::optional<nlohmann::json> j = read_run_summary(plan.out_dir);
  if (!j) {
    std::cerr << "constellation: the supervisor wrote no " << plan.out_dir << "/summary.json" << std::endl;
    return kExitFailure;
  }
  if (j->value("status", "") != "completed") {
    std::cerr << "constellation: run " << j->value("status", "?") << ": " << j->value("reason", "")
              << std::endl;
    return kExitFailure;
  }
  RecordingSummary rec;
  if (recording) {
    try {
      rec = describe_recording(plan.recording_path());
    } catch (const std::exception& e) {
      std::cerr << "constellation: the recording " << plan.recording_path() << " does not read: " << e.what()
                << std::endl;
      return kExitFailure;
    }
    add_recording_to_run_summary(plan.out_dir, rec);
  }
  if (o.plot && recording) {
    RecordingCommandOptions p;
    p.file = plan.recording_path();
    p.out_dir = plan.out_dir + "/report";
    if (plot_command(p) != kExitOk) return kExitFailure;
  }
  if (!o.quiet) {
    std::cout << "constellation: completed " << (*j)["steps"] << " steps ("
              << (*j)["sim_seconds"].get<double>() << " s simulated) in "
              << (*j)["wall_seconds"].get<double>()
              << " s wall: " << std::llround((*j)["sim_seconds_per_wall_second"].get<double>())
              << "x real time\n"
              << "constellation: state_digest " << (*j)["state_digest"].get<std::string>() << "\n"
              << "constellation: results in " << plan.out_dir << " (summary.json, logs/)" << std::endl;
    if (recording) {
      std::cout << "constellation: recording " << plan.recording_path() << " (" << rec.messages
                << " messages)" << std::endl;
    }
    if (o.plot && recording) {
      std::cout << "constellation: report " << plan.out_dir << "/report/index.html" << std::endl;
    }
  }
  return kExitOk;
}

void summarise_failed_run(const RunPlan& plan, const std::vector<ChildProcess>& failed) {
  record_run_failure(plan.out_dir, plan.run_id, plan.sc.name, failed.empty() ? nullptr : &failed.front());
  if (!plan.sc.recording.enabled || !std::filesystem::exists(plan.recording_path())) return;
  try {
    const RecordingSummary rec = describe_recording(plan.recording_path());
    std::cerr << "constellation: the recording holds " << rec.messages << " messages up to the failure"
              << (rec.complete ? "" : " (file not closed)") << ": " << plan.recording_path() << std::endl;
    add_recording_to_run_summary(plan.out_dir, rec);
  } catch (const std::exception& e) {
    std::cerr << "constellation: the recording does not read: " << e.what() << std::endl;
  }
}

}  // namespace cs
