// summary.json writer (nlohmann::json); the digest is combine_satellite_digests of state_digest.h.
#include "run_summary.h"

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "digest/state_digest.h"

namespace cs {

std::string write_run_summary(const Scenario& sc, const RunOutcome& out, const std::string& dir) {
  nlohmann::json j;
  j["scenario"] = sc.name;
  j["scenario_file"] = sc.source_path;
  j["run_id"] = out.run_id;
  j["status"] = out.status;
  if (!out.reason.empty()) j["reason"] = out.reason;
  j["satellites"] = sc.satellites.size();
  j["step_s"] = sc.step_s;
  j["steps"] = out.steps_done;
  j["sim_seconds"] = static_cast<double>(out.steps_done) * sc.step_s;
  j["wall_seconds"] = out.wall_s;
  j["startup_wall_seconds"] = out.startup_wall_s;
  j["sim_seconds_per_wall_second"] =
      out.wall_s > 0 ? static_cast<double>(out.steps_done) * sc.step_s / out.wall_s : 0.0;
  j["transport"] = to_string(sc.run.transport.kind);
  j["security"] = sc.run.security;
  j["realtime_factor"] = sc.run.realtime_factor;
  j["integrator"] = to_string(sc.integrator.method);
  std::map<std::string, Digest32> digests;
  nlohmann::json finals = nlohmann::json::array();
  unsigned long long rhs = 0;
  for (const auto& s : sc.satellites) {
    auto it = out.satellites.find(s.id);
    if (it == out.satellites.end()) continue;
    const auto& st = it->second;
    nlohmann::json f;
    f["id"] = s.id;
    f["step"] = st.step();
    f["t_s"] = st.t_s();
    f["r_eci_m"] = st.r_eci_m();
    f["v_eci_m_s"] = st.v_eci_m_s();
    f["q_body_to_eci"] = st.q_body_to_eci();
    f["omega_body_rad_s"] = st.omega_body_rad_s();
    f["rhs_evaluations"] = st.rhs_evaluations();
    rhs += st.rhs_evaluations();
    if (st.phase() == constellation::PROC_FINISHED) {
      Digest32 d;
      std::copy(st.state_digest().begin(), st.state_digest().end(), d.begin());
      digests[s.id] = d;
      f["state_digest"] = to_hex(d);
    }
    finals.push_back(f);
  }
  j["final_states"] = finals;
  j["rhs_evaluations"] = rhs;
  std::string run_digest;
  if (digests.size() == sc.satellites.size()) run_digest = to_hex(combine_satellite_digests(digests));
  j["state_digest"] = run_digest;
  const std::string path = dir + "/summary.json";
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write " + path);
  o << j.dump(2) << "\n";
  return run_digest;
}

}  // namespace cs
