// Export of a recording to CSV: one file per topic (topic name with '/' as '_'), first column log_time_ns,
// then every IDL field flattened ("r_eci_m[0] (m)", "failures[1].sat_id"), units from the field names. A
// message that carries several steps (a window of environment samples) gives a row per step, each with the
// window message's log time.
#pragma once
#include <cstdint>
#include <map>
#include <set>
#include <string>

#include "recording/recording_file.h"

namespace cs::recording {

struct CsvExportResult {
  std::map<std::string, std::string> file_of_topic;
  std::map<std::string, std::uint64_t> rows_of_topic;
  std::map<std::string, std::string> skipped_topics;  // topic -> why (no decodable schema)
  McapReadReport report;
};

std::string csv_file_name(const std::string& topic);

// Writes DIR/<topic>.csv for every topic (or only those named). Two passes: the first finds the columns
// (sequences have as many as their longest message), the second writes the rows.
CsvExportResult export_csv(const std::string& recording, const std::string& dir,
                           const std::set<std::string>& topics = {});

}  // namespace cs::recording
