// Names of the run's DDS topics and partitions (one place, so that every process and tool agrees).
#pragma once
#include <string>

namespace cs::dds {

inline constexpr const char* kRunControlTopic = "cs/run_control";
inline constexpr const char* kSatelliteStateTopic = "cs/satellite_state";
// A satellite's state of the first step of each environment window (run.environment_window_steps): what the
// environment answers with the window's samples. The same type as the state stream, which the environment
// does not read (docs/architecture.md "Topics").
inline constexpr const char* kEnvironmentRequestTopic = "cs/environment_request";
inline constexpr const char* kEnvironmentModelTopic = "cs/environment_model";
inline constexpr const char* kEnvironmentSampleTopic = "cs/environment_sample";
inline constexpr const char* kProcessStatusTopic = "cs/process_status";
inline constexpr const char* kEventTopic = "cs/event";
inline constexpr const char* kRelativeStateTopic = "cs/relative_state";
inline constexpr const char* kAttitudeCommandTopic = "cs/attitude_command";
inline constexpr const char* kFailureRequestTopic = "cs/failure_request";
inline constexpr const char* kFailureDecisionTopic = "cs/failure_decision";
inline constexpr const char* kAdcsTelemetryTopic = "cs/adcs_telemetry";
inline constexpr const char* kFormationTelemetryTopic = "cs/formation_telemetry";

// Every entity of a run lives in the run's partition, so that two runs on one domain never mix.
inline std::string run_partition(const std::string& run_id) { return "cs." + run_id; }
// A satellite's own partition: the environment samples for it travel there only.
inline std::string satellite_partition(const std::string& run_id, const std::string& sat_id) {
  return "cs." + run_id + ".sat." + sat_id;
}

inline std::string satellite_process_name(const std::string& sat_id) { return "satellite/" + sat_id; }
inline bool is_satellite_process(const std::string& process_name) {
  return process_name.rfind(satellite_process_name(""), 0) == 0;
}
// The satellite id of a satellite process's name ("satellite/sat-001" -> "sat-001"; "" for any other name).
inline std::string satellite_id_of_process(const std::string& process_name) {
  return is_satellite_process(process_name) ? process_name.substr(satellite_process_name("").size()) : "";
}

}  // namespace cs::dds
