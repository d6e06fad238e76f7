// A scenario as plain data: everything a run needs, after loading and validation
// (docs/scenario-reference.md). The loader (scenario_loader.h) fills it from YAML; services and tests read
// it. It composes the parameters the model folders own — a satellite's attitude parameters
// (adcs/satellite_attitude_parameters.h), the formation's (formation/formation_parameters.h), the
// environment's and the integrator's (models/) — with what only a run has: the initial orbits, time,
// failures, transport. The initial ECI states are resolved from the orbits by sim/initial_states.h.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "adcs/satellite_attitude_parameters.h"
#include "formation/formation_parameters.h"
#include "math/kepler.h"
#include "math/vector_types.h"
#include "models/environment_models.h"
#include "models/orbit_propagator.h"
#include "models/satellite_orbit_model.h"
#include "models/wheel_cluster.h"

namespace cs {

// How a satellite's initial orbit is given (exactly one of them).
struct InitialOrbit {
  enum class Kind { kElements, kEci, kHcw };
  Kind kind = Kind::kElements;
  KeplerElements elements;        // kElements (a from a_m or altitude_m + R_mean)
  StateVector eci;                // kEci
  std::string hcw_chief;          // kHcw: id of the chief (its orbit must be circular)
  std::array<double, 6> hcw_c{};  // kHcw: c1..c6 (m)
};

// One satellite: its attitude parameters (nominal attitude, plates, inertia, attitude hardware and ADCS —
// adcs/satellite_attitude_parameters.h; docs/scenario-reference.md "Attitude hardware and ADCS"), its mass
// and its initial orbit. A SatelliteSpec is the SatelliteAttitudeParameters that SatelliteAttitude takes.
struct SatelliteSpec : SatelliteAttitudeParameters {
  // Inherited: id (unique; [A-Za-z0-9_-]{1,32}), aero, q_body_to_lvlh, inertia_kg_m2, flexible_modes, wheels,
  // magnetorquers, sensors (defaults unless `sensors` is given), adcs.
  double mass_kg = 1;
  InitialOrbit orbit;
};

// The satellite as its orbit model and the formation's controller see it: id, mass, plates, nominal attitude.
SpacecraftConfig spacecraft_config(const SatelliteSpec& sat);

// One scheduled wheel failure (top-level `failures`), validated against the satellites.
struct FailureSpec {
  double at_s = 0;        // simulated time, in [0, duration_s)
  std::string satellite;  // id of a satellite with wheels
  int wheel = 1;          // 1..n of that satellite, as in the paper
  WheelFailureMode mode = WheelFailureMode::kOff;
  double magnitude_Nm = 0;  // friction: added dry friction > 0; torque-limit: the new limit in (0, m^m]
};

// DDS transport profiles (docs/deployment.md; deploy/profiles/*.xml are the same as Fast DDS XML):
// kLocal: SHM + UDPv4 on 127.0.0.1, unicast only; kShm: shared memory only; kUdpLocalhost: UDPv4 on
// 127.0.0.1, unicast only; kLan: UDPv4 (+ SHM) on one named interface with multicast discovery;
// kDiscoveryServer: no multicast, discovery through fast-discovery-server; kUdp: Fast DDS's defaults or the
// XML profile in FASTRTPS_DEFAULT_PROFILES_FILE.
enum class Transport { kShm, kUdpLocalhost, kUdp, kLocal, kLan, kDiscoveryServer };

// The transport a run really uses. shm alone is not enough in two cases, measured with Fast DDS 2.9.1, and
// local (UDP unicast discovery on 127.0.0.1 beside SHM; the data still goes through SHM) is taken instead:
// - security on: secure participants on the SHM transport alone never complete their handshakes across
//   processes (in one process they match, through intra-process delivery);
// - restart_on_failure: after satellites were killed with -9 and restarted on shm, a later restart's
//   participant was at times heard by nobody — the killed listeners stay registered in the domain's shared
//   multicast discovery port; on local each participant discovers on its own port and a restart takes an id
//   nobody had.
inline Transport effective_transport(Transport kind, bool secure, bool restarts) {
  return (secure || restarts) && kind == Transport::kShm ? Transport::kLocal : kind;
}

struct TransportOptions {
  Transport kind = Transport::kShm;
  // lan, discovery-server: the interface DDS binds to, by name (eth0) or IPv4 address. Empty: 127.0.0.1.
  std::string interface;
  // discovery-server: "auto" (the launcher starts fast-discovery-server on the interface's address) or
  // IPV4:PORT of a server the user runs.
  std::string discovery_server = "auto";
  // lan, discovery-server: processes on one host also use shared memory (off: every byte crosses the
  // network).
  bool shared_memory = true;

  TransportOptions() = default;
  TransportOptions(Transport k) : kind(k) {}  // NOLINT(google-explicit-constructor): a kind is an option set
};

struct RunOptions {
  int domain_id = 0;
  TransportOptions transport;
  bool security = false;     // DDS Security: authentication, access control, encryption (docs/deployment.md)
  std::string security_dir;  // the run's PKI folder, made by the launcher (--security-dir; never in a file)
  double realtime_factor = 0;   // 0: batch (as fast as possible); X: X times real time
  int grant_window_steps = 10;  // window of steps per grant in paced mode
  // Windowed environment sampling (docs/architecture.md "Coupling"): the environment answers a satellite's
  // state of step k = m·W with the samples of steps k .. k+W−1 at once, evaluated along that satellite's
  // predicted trajectory — one exchange per W steps instead of one per step. 1: a sample per step from the
  // state of that step.
  int environment_window_steps = 10;
  static constexpr int kMaxEnvironmentWindowSteps = 100;
  // Restart on failure: the launcher restarts a satellite that died (signal or non-zero exit) from its
  // checkpoint journal (docs/deployment.md "Restart on failure"); every satellite then journals its step
  // inputs and marks a checkpoint every checkpoint_every_steps steps (at most kMaxCheckpointSteps: the steps
  // after the last checkpoint are read again from the partners' DDS histories, which are that deep).
  bool restart_on_failure = false;
  int checkpoint_every_steps = 50;
  static constexpr int kMaxCheckpointSteps = 500;
  int max_restarts_per_satellite = 3;
  // Debug: random delay (0..max µs, seeded) before every state publication, to prove determinism.
  int debug_publish_jitter_us = 0;
  std::uint64_t seed = 1;
};

// The recorder (MCAP file of every DDS sample of the run, docs/architecture.md "Recording").
struct RecordingOptions {
  bool enabled = true;
  std::string compression = "zstd";  // zstd | lz4 | none
  int chunk_size_kib = 1024;         // a chunk is written (and survives a crash) once this much is collected
  double chunk_max_wall_s = 1.0;     // ... or once it is this old in wall time
};

struct Scenario {
  std::string source_path;  // file it was loaded from
  std::string name;
  std::string epoch_iso;  // as written
  double epoch_jd_utc = 0;
  double step_s = 1;
  double duration_s = 0;
  std::uint64_t steps() const { return static_cast<std::uint64_t>(duration_s / step_s + 0.5); }
  double mean_earth_radius_m = 6371e3;  // for "altitude" in orbit elements ([AERO] §3.1)
  EnvironmentConfig environment;  // gravity constants, atmosphere, field, space weather (epoch filled in)
  IntegratorSettings integrator;
  RunOptions run;
  RecordingOptions recording;
  std::vector<SatelliteSpec> satellites;
  std::vector<FailureSpec> failures;  // in the file's order
  std::optional<FormationSpec> formation;

  const SatelliteSpec* find(const std::string& id) const;
};

const char* to_string(Transport t);
// The profile of a name as written in scenarios and on command lines; nullopt for an unknown name.
std::optional<Transport> parse_transport(const std::string& name);
const std::vector<std::string>& transport_names();

// The first step k with k · step_s ≥ t_s (the step at whose start a failure at t_s takes effect; 0 for t_s ≤
// 0, saturating at UINT64_MAX). The supervisor and the single-process reference use this one rule.
std::uint64_t step_at_or_after(double t_s, double step_s);
inline std::uint64_t failure_step(const Scenario& sc, const FailureSpec& f) {
  return step_at_or_after(f.at_s, sc.step_s);
}

}  // namespace cs
