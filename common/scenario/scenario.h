// A scenario as plain data: everything a run needs, after loading and validation
// (docs/scenario-reference.md). The loader (scenario_loader.h) fills it from YAML; services and tests read
// it; models get plain parameters from its fields.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "math/kepler.h"
#include "math/vector_types.h"
#include "models/aero_plates.h"
#include "models/environment_models.h"
#include "models/orbit_propagator.h"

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

struct SatelliteSpec {
  std::string id;  // unique; [A-Za-z0-9_-]{1,32}
  double mass_kg = 1;
  AeroProperties aero;                     // epsilon, eta, body drag, plates
  Quat q_body_to_lvlh = Quat::Identity();  // attitude held relative to LVLH (until attitude dynamics exist)
  InitialOrbit orbit;
};

enum class Transport { kShm, kUdpLocalhost, kUdp };

struct RunOptions {
  int domain_id = 0;
  Transport transport = Transport::kShm;
  double realtime_factor = 0;   // 0: batch (as fast as possible); X: X times real time
  int grant_window_steps = 10;  // window of steps per grant in paced mode
  // Debug: random delay (0..max µs, seeded) before every state publication, to prove determinism.
  int debug_publish_jitter_us = 0;
  std::uint64_t seed = 1;
};

// The recorder (MCAP file of every DDS sample of the run, ARCHITECTURE.md "Recording").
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

  const SatelliteSpec* find(const std::string& id) const;
};

const char* to_string(Transport t);

}  // namespace cs
