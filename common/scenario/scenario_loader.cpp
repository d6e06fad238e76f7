// Loads and validates scenario YAML (docs/scenario-reference.md) into cs::Scenario.
#include "scenario/scenario_loader.h"

#include <yaml-cpp/yaml.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "adcs/guidance.h"
#include "control/friction_observer.h"
#include "math/time_scales.h"
#include "scenario/formation_loader.h"
#include "scenario/yaml_schema.h"

namespace cs {
namespace {

// A key or message as what() prints it: control characters escaped (\x00: a NUL of the input would end the
// message there), and cut after max_bytes (on a UTF-8 boundary) so that a megabyte of hostile input is not
// echoed whole. key() keeps the key as it was.
std::string printable(const std::string& s, std::size_t max_bytes) {
  std::string out;
  for (const char c : s) {
    if (out.size() >= max_bytes) {
      while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80) out.pop_back();
      if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0) out.pop_back();
      return out + "...";
    }
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", u);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

ScenarioError::ScenarioError(const std::string& file, int line, int column, const std::string& key,
                             const std::string& what)
    : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": key '" +
                         printable(key, 200) + "': " + printable(what, 1500)),
      file_(file),
      key_(key),
      line_(line),
      column_(column) {}

namespace {

using yaml_schema::format_number;
using yaml_schema::join;
using yaml_schema::Map;
using yaml_schema::Range;
using yaml_schema::Value;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kCircularTolerance = 1e-9;  // e, |r·v|/(|r||v|) and |v|²r/μ − 1 of an HCW chief
constexpr double kMultipleTolerance = 1e-9;  // duration_s / step_s, relative
constexpr double kMaxSteps = 1e12;
constexpr const char* kCommandLine = "command line";

// A discovery server's address as written: "auto" or IPV4:PORT. Empty when it is fine, else the problem.
std::string discovery_server_problem(const std::string& s) {
  if (s == "auto") return "";
  unsigned a = 0, b = 0, c = 0, d = 0, port = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%u.%u.%u.%u:%u%c", &a, &b, &c, &d, &port, &tail) != 5 || a > 255 || b > 255 ||
      c > 255 || d > 255 || port == 0 || port > 65535) {
    return "expected auto or an IPv4 address with a port such as 10.0.0.1:11811, got '" + s + "'";
  }
  return "";
}

// Error unless duration is a whole number (>= 1) of steps within kMultipleTolerance relative.
std::optional<std::string> multiple_problem(double duration_s, double step_s) {
  const double n = std::round(duration_s / step_s);
  if (n > kMaxSteps) {
    return "gives " + format_number(n) + " steps of step_s = " + format_number(step_s) +
           " s; at most 1e12 are allowed";
  }
  if (n >= 1 && std::abs(duration_s - n * step_s) <= kMultipleTolerance * duration_s) return std::nullopt;
  char steps[32];
  std::snprintf(steps, sizeof steps, "%.10g", duration_s / step_s);
  return "must be a whole multiple of step_s = " + format_number(step_s) + " s, got " +
         format_number(duration_s) + " s = " + steps + " steps";
}

bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > 32) return false;
  for (const char ch : id) {
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
                    ch == '_' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

Vec3 vec3(const std::vector<double>& v) { return Vec3(v[0], v[1], v[2]); }

// A 3-vector written as 3 numbers, or as one number for all three axes.
Vec3 vec3_or_number(const Value& v, const Range& range = Range::any()) {
  if (v.node().IsSequence()) return vec3(v.numbers(3, range));
  return Vec3::Constant(v.number(range));
}

// A per-wheel value: one number for every wheel or a list of one number per wheel. `at` says where each was
// written (the list item, or the one number), for the cross-checks.
struct PerWheel {
  std::vector<double> x;
  std::vector<Value> at;
};

PerWheel per_wheel(const Value& v, std::size_t n, const Range& range) {
  PerWheel out;
  if (v.node().IsSequence()) {
    if (v.node().size() != n) {
      v.fail("expected one number for all wheels or a list of " + std::to_string(n) +
             " numbers (one per wheel), got " + v.found());
    }
    for (const Value& item : v.list()) {
      out.x.push_back(item.number(range));
      out.at.push_back(item);
    }
    return out;
  }
  const double x = v.number(range);
  out.x.assign(n, x);
  out.at.assign(n, v);
  return out;
}

const std::vector<std::string> kAttitudeHardwareKeys = {"inertia_kg_m2", "wheels", "magnetorquers",
                                                        "sensors",       "adcs",   "flexible_modes"};
const std::vector<std::string> kAdcsKeys = {"period_s",     "magnetic_period_s", "distribution",
                                            "attitude_law", "friction_observer", "unloading",
                                            "guidance",     "failure_detection"};
const std::vector<std::string> kWheelLayoutNames = {"ge-pyramid", "nasa-3-plus-1", "custom"};
const std::vector<std::string> kGuidanceModeNames = {"nadir", "inertial-hold", "scan", "commanded"};
const std::vector<std::string>& kFailureModeNames = wheel_failure_mode_names();  // models/wheel_cluster.h
constexpr double kSymmetryTolerance = 1e-9;  // |J_ij − J_ji| relative to max |J|
constexpr double kRankTolerance = 1e-9;      // smallest / largest eigenvalue of A Aᵀ (unit axes) for rank 3

// Where each satellite's orbit was written, for the cross-checks that run after all satellites are read.
struct SatelliteSource {
  std::string path;            // satellites[i]
  std::optional<Value> id;     // the id's value
  std::optional<Value> chief;  // orbit.hcw.chief, for hcw placements
};

class Loader {
 public:
  explicit Loader(std::string file) : file_(std::move(file)) {}

  Scenario load(const std::string& text) {
    std::vector<YAML::Node> docs;
    try {
      docs = YAML::LoadAll(text);
    } catch (const YAML::Exception& e) {
      yaml_schema::fail(file_, e.mark, "", "YAML syntax error: " + e.msg);
    }
    if (docs.empty()) {
      yaml_schema::fail(file_, YAML::Mark(), "",
                        "the document is empty; a scenario is a mapping with at least name, epoch, step_s, "
                        "duration_s and satellites");
    }
    if (docs.size() > 1) {
      yaml_schema::fail(file_, docs[1].Mark(), "",
                        "a scenario file holds one YAML document; a second one starts here (after '---')");
    }
    Value root(&file_, docs[0], "", docs[0].Mark());
    read_root(root);
    return std::move(sc_);
  }

 private:
  void read_root(const Value& root) {
    const Map m = root.map({"name", "epoch", "step_s", "duration_s", "constants", "environment", "integrator",
                            "run", "security", "recording", "failures", "satellites", "formation"});
    sc_.source_path = file_;
    sc_.name = m.require("name").string();

    const Value epoch = m.require("epoch");
    sc_.epoch_iso = epoch.string();
    const std::optional<double> jd = parse_iso8601_utc_to_jd(sc_.epoch_iso);
    if (!jd) epoch.fail("expected an ISO-8601 UTC time such as 2012-01-01T00:00:00Z, got " + epoch.found());
    sc_.epoch_jd_utc = *jd;

    sc_.step_s = m.require("step_s").number(Range::positive());
    const Value duration = m.require("duration_s");
    sc_.duration_s = duration.number(Range::positive());
    if (const auto problem = multiple_problem(sc_.duration_s, sc_.step_s)) duration.fail(*problem);

    if (const auto v = m.get("constants")) read_constants(*v);
    if (const auto v = m.get("environment")) read_environment(*v);
    if (const auto v = m.get("integrator")) read_integrator(*v);
    if (const auto v = m.get("run")) read_run(*v);
    if (const auto v = m.get("security"))
      sc_.run.security = v->choice({"off", "on", "false", "true"}) % 2 == 1;
    if (const auto v = m.get("recording")) read_recording(*v);

    sc_.environment.epoch_jd_utc = sc_.epoch_jd_utc;
    sc_.environment.earth.angle_at_epoch_rad = gmst_rad(sc_.epoch_jd_utc);

    read_satellites(m.require("satellites"));
    if (const auto v = m.get("failures")) read_failures(*v);
    if (const auto v = m.get("formation")) sc_.formation = read_formation(*v, sc_);
  }

  void read_constants(const Value& v) {
    const Map m = v.map({"mu_m3_s2", "j2", "r_e_m", "earth_rotation_rad_s", "mean_earth_radius_m"});
    GravityModel& g = sc_.environment.gravity;
    if (const auto x = m.get("mu_m3_s2")) g.mu_m3_s2 = x->number(Range::positive());
    if (const auto x = m.get("j2")) g.j2 = x->number(Range::half_open(0, 1));
    if (const auto x = m.get("r_e_m")) g.r_e_m = x->number(Range::positive());
    if (const auto x = m.get("earth_rotation_rad_s"))
      sc_.environment.earth.rate_rad_s = x->number(Range::at_least(0));
    if (const auto x = m.get("mean_earth_radius_m")) sc_.mean_earth_radius_m = x->number(Range::positive());
  }

  void read_environment(const Value& v) {
    const Map m = v.map({"gravity", "atmosphere", "magnetic_field", "space_weather", "shadow", "data_dir"});
    EnvironmentConfig& env = sc_.environment;
    if (const auto x = m.get("data_dir")) {
      env.data_dir = relative_to_scenario(x->string());
      std::error_code ec;  // e.g. a name too long for the file system: not a folder either
      if (!std::filesystem::is_directory(env.data_dir, ec)) x->fail("no such folder: " + env.data_dir);
    }
    if (const auto g = m.get("gravity")) {
      const Map gm = g->map({"j2"});
      if (const auto x = gm.get("j2")) env.gravity.j2_enabled = x->boolean();
    }
    if (const auto a = m.get("atmosphere")) {
      const Map am = a->map({"model", "density_kg_m3", "corotating"});
      if (const auto x = am.get("model")) {
        const AtmosphereKind kinds[] = {AtmosphereKind::kNone, AtmosphereKind::kConstant,
                                        AtmosphereKind::kExponential, AtmosphereKind::kGost};
        env.atmosphere.kind = kinds[x->choice({"none", "constant", "exponential", "gost"})];
        if (env.atmosphere.kind == AtmosphereKind::kGost) {
          require_data_file(*x, env.data_dir + "/gost_atmosphere/table2_low_altitude_coefficients.csv");
        }
      }
      if (const auto x = am.get("density_kg_m3")) {
        if (env.atmosphere.kind != AtmosphereKind::kConstant) {
          x->fail(std::string("only used by model 'constant'; the model here is '") +
                  to_string(env.atmosphere.kind) + "'" + (am.has("model") ? "" : " (the default)"));
        }
        env.atmosphere.constant_density_kg_m3 = x->number(Range::positive());
      }
      if (const auto x = am.get("corotating")) env.atmosphere.corotating = x->boolean();
    }
    if (const auto f = m.get("magnetic_field")) {
      const Map fm = f->map({"model", "degree", "g10_nT", "g11_nT", "h11_nT"});
      if (const auto x = fm.get("model")) {
        const MagneticFieldKind kinds[] = {MagneticFieldKind::kNone, MagneticFieldKind::kTiltedDipole,
                                           MagneticFieldKind::kIgrf};
        env.magnetic = kinds[x->choice({"none", "tilted-dipole", "igrf"})];
        if (env.magnetic == MagneticFieldKind::kIgrf)
          require_data_file(*x, env.data_dir + "/igrf/igrf14coeffs.txt");
      }
      if (const auto x = fm.get("degree")) {
        if (env.magnetic != MagneticFieldKind::kIgrf) x->fail("only used by model 'igrf'");
        env.igrf_degree = static_cast<int>(x->integer(1, 13));
      }
      const std::pair<const char*, double*> coefficients[] = {
          {"g10_nT", &env.dipole.g10_nT}, {"g11_nT", &env.dipole.g11_nT}, {"h11_nT", &env.dipole.h11_nT}};
      for (const auto& [key, target] : coefficients) {
        if (const auto x = fm.get(key)) {
          if (env.magnetic != MagneticFieldKind::kTiltedDipole) {
            x->fail("only used by model 'tilted-dipole'");
          }
          *target = x->number(Range::closed(-1e5, 1e5));
        }
      }
    }
    if (const auto x = m.get("shadow")) {
      env.shadow =
          x->choice({"cylindrical", "conical"}) == 0 ? ShadowModel::kCylindrical : ShadowModel::kConical;
    }
    if (const auto w = m.get("space_weather")) {
      const Map wm = w->map({"f107", "f107_avg", "kp", "kp_3h", "table"});
      SpaceWeatherConfig& sw = env.space_weather;
      if (const auto x = wm.get("f107")) sw.f107 = x->number({0, 1000, true, false});
      if (const auto x = wm.get("f107_avg")) sw.f107_avg = x->number({0, 1000, true, false});
      if (const auto x = wm.get("kp")) sw.kp = x->number(Range::closed(0, 9));
      if (const auto x = wm.get("kp_3h")) sw.kp_3h = x->number(Range::closed(0, 9));
      if (const auto x = wm.get("table")) {
        for (const char* k : {"f107", "f107_avg", "kp", "kp_3h"}) {
          if (wm.has(k))
            x->fail(std::string("give either a table or constant indices, not both ('") + k + "')");
        }
        sw.table_path = relative_to_scenario(x->string());
        require_data_file(*x, sw.table_path);
      }
    }
  }

  // A path of the scenario relative to the scenario file's folder.
  std::string relative_to_scenario(const std::string& p) const {
    const std::filesystem::path path(p);
    if (path.is_absolute() || file_.empty()) return path.string();
    return (std::filesystem::path(file_).parent_path() / path).lexically_normal().string();
  }

  static void require_data_file(const Value& at, const std::string& path) {
    std::error_code ec;  // e.g. a name too long for the file system: no such file either
    if (!std::filesystem::is_regular_file(path, ec))
      at.fail("needs the data file " + path + ", which does not exist");
  }

  void read_integrator(const Value& v) {
    const Map m = v.map({"method", "rtol", "atol_position_m", "atol_velocity_m_s", "max_step_s"});
    IntegratorSettings& s = sc_.integrator;
    if (const auto x = m.get("method")) {
      const IntegratorSettings::Method methods[] = {IntegratorSettings::Method::kVerner65,
                                                    IntegratorSettings::Method::kDormandPrince54,
                                                    IntegratorSettings::Method::kFehlberg78};
      s.method = methods[x->choice({"verner-6-5", "dormand-prince-5-4", "fehlberg-7-8"})];
    }
    if (const auto x = m.get("rtol")) s.rtol = x->number({0, 1, true, true});
    if (const auto x = m.get("atol_position_m")) s.atol_position_m = x->number(Range::positive());
    if (const auto x = m.get("atol_velocity_m_s")) s.atol_velocity_m_s = x->number(Range::positive());
    if (const auto x = m.get("max_step_s")) s.max_step_s = x->number(Range::at_least(0));
  }

  void read_run(const Value& v) {
    const Map m =
        v.map({"domain_id", "transport", "interface", "discovery_server", "shared_memory", "realtime",
               "grant_window_steps", "environment_window_steps", "seed", "debug_publish_jitter_us",
               "restart_on_failure", "checkpoint_every_steps", "max_restarts_per_satellite"});
    RunOptions& r = sc_.run;
    if (const auto x = m.get("domain_id")) r.domain_id = static_cast<int>(x->integer(0, 232));
    if (const auto x = m.get("transport"))
      r.transport.kind = static_cast<Transport>(x->choice(transport_names()));
    if (const auto x = m.get("interface")) r.transport.interface = x->string();
    if (const auto x = m.get("discovery_server")) {
      r.transport.discovery_server = x->string();
      const std::string problem = discovery_server_problem(r.transport.discovery_server);
      if (!problem.empty()) x->fail(problem);
    }
    if (const auto x = m.get("shared_memory")) r.transport.shared_memory = x->boolean();
    if (r.transport.kind == Transport::kLan && r.transport.interface.empty()) {
      m.fail_at_key(m.has("transport") ? "transport" : "interface",
                    "transport lan needs run.interface: the network interface (name or IPv4 address) to use");
    }
    if (const auto x = m.get("realtime")) r.realtime_factor = x->number(Range::at_least(0));
    if (const auto x = m.get("grant_window_steps")) {
      r.grant_window_steps = static_cast<int>(x->integer(1, std::numeric_limits<int>::max()));
    }
    if (const auto x = m.get("environment_window_steps")) {
      r.environment_window_steps = static_cast<int>(x->integer(1, RunOptions::kMaxEnvironmentWindowSteps));
    }
    if (const auto x = m.get("seed")) r.seed = x->unsigned_integer();
    if (const auto x = m.get("restart_on_failure")) r.restart_on_failure = x->boolean();
    if (const auto x = m.get("checkpoint_every_steps")) {
      r.checkpoint_every_steps = static_cast<int>(x->integer(1, RunOptions::kMaxCheckpointSteps));
    }
    if (const auto x = m.get("max_restarts_per_satellite")) {
      r.max_restarts_per_satellite = static_cast<int>(x->integer(1, 100));
    }
    if (const auto x = m.get("debug_publish_jitter_us")) {
      r.debug_publish_jitter_us = static_cast<int>(x->integer(0, 100000));
    }
  }

  void read_recording(const Value& v) {
    const Map m = v.map({"enabled", "compression", "chunk_size_kib", "chunk_max_wall_s"});
    RecordingOptions& r = sc_.recording;
    if (const auto x = m.get("enabled")) r.enabled = x->boolean();
    if (const auto x = m.get("compression")) {
      static const std::vector<std::string> kinds{"zstd", "lz4", "none"};
      r.compression = kinds[x->choice(kinds)];
    }
    if (const auto x = m.get("chunk_size_kib")) r.chunk_size_kib = static_cast<int>(x->integer(1, 1 << 20));
    if (const auto x = m.get("chunk_max_wall_s")) r.chunk_max_wall_s = x->number(Range::closed(0.01, 3600));
  }

  void read_satellites(const Value& v) {
    if (!v.node().IsSequence())
      v.fail("expected a list of satellites (lines starting with '- '), got " + v.found());
    const std::vector<Value> items = v.list();
    if (items.empty()) v.fail("expected at least one satellite, got an empty list");
    std::map<std::string, std::size_t> index_of;
    for (std::size_t i = 0; i < items.size(); ++i) {
      sources_.push_back(SatelliteSource{items[i].path(), std::nullopt, std::nullopt});
      SatelliteSpec sat = read_satellite(items[i], sources_.back());
      const auto [it, inserted] = index_of.emplace(sat.id, i);
      if (!inserted) {
        const SatelliteSource& first = sources_[it->second];
        sources_.back().id->fail("duplicate satellite id '" + sat.id + "'; " + first.path + " (line " +
                                 std::to_string(first.id->mark().line + 1) + ") already has it");
      }
      sc_.satellites.push_back(std::move(sat));
    }
    check_hcw_chiefs();
  }

  SatelliteSpec read_satellite(const Value& v, SatelliteSource& src) {
    std::vector<std::string> keys{"id", "mass_kg", "aero", "attitude", "orbit"};
    keys.insert(keys.end(), kAttitudeHardwareKeys.begin(), kAttitudeHardwareKeys.end());
    const Map m = v.map(keys);
    SatelliteSpec sat;
    src.id = m.require("id");
    sat.id = src.id->string();
    if (!valid_id(sat.id)) {
      src.id->fail("expected an id of 1 to 32 characters from A-Z a-z 0-9 _ -, got " + src.id->found());
    }
    sat.mass_kg = m.require("mass_kg").number(Range::positive());
    if (const auto x = m.get("aero")) read_aero(*x, sat.aero);
    if (const auto x = m.get("attitude")) sat.q_body_to_lvlh = read_attitude(*x);
    read_orbit(m.require("orbit"), sat.orbit, src);
    read_attitude_hardware(m, sat);
    return sat;
  }

  void read_aero(const Value& v, AeroProperties& aero) {
    const Map m = v.map({"epsilon", "eta", "body_cd", "body_area_m2", "body_center_of_pressure_m", "plates"});
    if (const auto x = m.get("epsilon")) aero.epsilon = x->number(Range::closed(0, 1));
    if (const auto x = m.get("eta")) aero.eta = x->number(Range::at_least(0));
    if (const auto x = m.get("body_cd")) aero.body_cd = x->number(Range::at_least(0));
    if (const auto x = m.get("body_area_m2")) aero.body_area_m2 = x->number(Range::at_least(0));
    if (const auto x = m.get("body_center_of_pressure_m"))
      aero.body_center_of_pressure_m = vec3(x->numbers(3));
    if (const auto x = m.get("plates")) {
      for (const Value& item : x->list()) {
        const Map pm = item.map({"normal_body", "area_m2", "center_of_pressure_m"});
        const Value normal = pm.require("normal_body");
        const Vec3 n = vec3(normal.numbers(3));
        if (!(n.norm() > 0)) normal.fail("a plate normal must be a non-zero vector, got [0, 0, 0]");
        AeroPlate plate;
        plate.normal_body = n.normalized();
        plate.area_m2 = pm.require("area_m2").number(Range::positive());
        if (const auto c = pm.get("center_of_pressure_m"))
          plate.center_of_pressure_body_m = vec3(c->numbers(3));
        aero.plates.push_back(plate);
      }
    }
  }

  Quat read_attitude(const Value& v) {
    const Map m = v.map({"euler_lvlh_deg", "q_body_to_lvlh"});
    const std::vector<std::string> given = m.present({"euler_lvlh_deg", "q_body_to_lvlh"});
    if (given.size() > 1) {
      m.fail_at_key(given[1], "give either euler_lvlh_deg or q_body_to_lvlh, not both ('" + given[0] +
                                  "' is already given)");
    }
    if (const auto x = m.get("euler_lvlh_deg")) {
      // [roll, pitch, yaw], the 3-2-1 (z-y-x) sequence: body -> LVLH = Rz(yaw) Ry(pitch) Rx(roll).
      return quat_from_euler_321(vec3(x->numbers(3)) * kDeg);
    }
    if (const auto x = m.get("q_body_to_lvlh")) {
      const std::vector<double> c = x->numbers(4);
      Quat q(c[0], c[1], c[2], c[3]);
      if (!(q.norm() > 1e-12)) x->fail("a rotation quaternion must be non-zero, got [0, 0, 0, 0]");
      return q.normalized();
    }
    return Quat::Identity();
  }

  void read_orbit(const Value& v, InitialOrbit& orbit, SatelliteSource& src) {
    const std::vector<std::string> kinds = {"elements", "eci", "hcw"};
    const Map m = v.map(kinds);
    const std::vector<std::string> given = m.present(kinds);
    if (given.empty()) v.fail("give exactly one of elements, eci, hcw");
    if (given.size() > 1) {
      m.fail_at_key(given[1], "give exactly one of elements, eci, hcw ('" + given[0] + "' is already given)");
    }
    if (const auto x = m.get("elements")) {
      orbit.kind = InitialOrbit::Kind::kElements;
      read_elements(*x, orbit.elements);
    } else if (const auto x = m.get("eci")) {
      orbit.kind = InitialOrbit::Kind::kEci;
      const Map em = x->map({"r_m", "v_m_s"});
      const Value r = em.require("r_m");
      orbit.eci.r_m = vec3(r.numbers(3));
      orbit.eci.v_m_s = vec3(em.require("v_m_s").numbers(3));
      if (!(orbit.eci.r_m.norm() > sc_.mean_earth_radius_m)) {
        r.fail("|r| = " + format_number(orbit.eci.r_m.norm()) + " m is inside the Earth (mean radius " +
               format_number(sc_.mean_earth_radius_m) + " m)");
      }
    } else if (const auto x = m.get("hcw")) {
      orbit.kind = InitialOrbit::Kind::kHcw;
      const Map hm = x->map({"chief", "c_m"});
      src.chief = hm.require("chief");
      orbit.hcw_chief = src.chief->string();
      const std::vector<double> c = hm.require("c_m").numbers(6);
      std::copy(c.begin(), c.end(), orbit.hcw_c.begin());
    }
  }

  void read_elements(const Value& v, KeplerElements& el) {
    const Map m = v.map({"a_m", "altitude_m", "e", "i_deg", "raan_deg", "argp_deg", "true_anomaly_deg"});
    const std::vector<std::string> size_keys = m.present({"a_m", "altitude_m"});
    if (size_keys.empty()) {
      v.fail(
          "missing the orbit size: give a_m (semi-major axis) or altitude_m (above the mean Earth radius)");
    }
    if (size_keys.size() > 1) m.fail_at_key(size_keys[1], "give either a_m or altitude_m, not both");
    const Value size = *m.get(size_keys[0]);
    if (size_keys[0] == "a_m") {
      el.a_m = size.number(Range::positive());
    } else {
      el.a_m = sc_.mean_earth_radius_m + size.number(Range::positive());
    }
    if (const auto x = m.get("e")) el.e = x->number(Range::half_open(0, 1));
    if (const auto x = m.get("i_deg")) el.i_rad = x->number(Range::closed(0, 180)) * kDeg;
    if (const auto x = m.get("raan_deg")) el.raan_rad = x->number() * kDeg;
    if (const auto x = m.get("argp_deg")) el.argp_rad = x->number() * kDeg;
    if (const auto x = m.get("true_anomaly_deg")) el.true_anomaly_rad = x->number() * kDeg;
    const double perigee = el.a_m * (1 - el.e);
    if (!(perigee > sc_.mean_earth_radius_m)) {
      size.fail("perigee radius a(1 - e) = " + format_number(perigee) +
                " m is inside the Earth (mean radius " + format_number(sc_.mean_earth_radius_m) + " m)");
    }
  }

  // ---- Attitude hardware and ADCS (docs/scenario-reference.md "Attitude hardware and ADCS")
  // -------------------
  void read_attitude_hardware(const Map& m, SatelliteSpec& sat) {
    if (const auto x = m.get("inertia_kg_m2")) sat.inertia_kg_m2 = read_inertia(*x);
    for (const char* key : {"wheels", "magnetorquers", "adcs", "flexible_modes"}) {
      if (m.has(key) && !sat.inertia_kg_m2) {
        m.fail_at_key(key,
                      "needs inertia_kg_m2 (the body inertia of the attitude dynamics) in this satellite");
      }
    }
    if (const auto x = m.get("wheels")) {
      sat.wheels = read_wheels(*x);
      check_inertia_with_rotors(*m.get("inertia_kg_m2"), *sat.inertia_kg_m2, *sat.wheels);
    }
    if (const auto x = m.get("flexible_modes")) read_flexible_modes(*x, sat);
    if (const auto x = m.get("magnetorquers")) {
      const Map mm = x->map({"max_dipole_Am2"});
      MagnetorquersSpec t;
      if (const auto d = mm.get("max_dipole_Am2")) t.max_dipole_Am2 = d->number(Range::positive());
      sat.magnetorquers = t;
    }
    std::optional<Value> star_period, wheel_period;
    if (const auto x = m.get("sensors")) read_sensors(*x, sat.sensors, star_period, wheel_period);
    if (const auto x = m.get("adcs")) {
      if (!sat.wheels) {
        m.fail_at_key("adcs", "needs wheels: the ADCS controls the attitude with a reaction-wheel cluster");
      }
      sat.adcs = read_adcs(*x, sat);
      const Map am = x->map(kAdcsKeys);
      // The sensors must sample at least once per control period T_u (docs/models.md §8: T_u >> T_q).
      const std::pair<const std::optional<Value>*, double> periods[] = {
          {&star_period, sat.sensors.star_tracker_period_s},
          {&wheel_period, sat.sensors.wheel_speed_period_s}};
      for (const auto& [where, period] : periods) {
        if (period <= sat.adcs->period_s * (1 + kMultipleTolerance)) continue;
        const std::string what =
            "a sensor period of " + format_number(period) +
            " s is longer than the control period adcs.period_s = " + format_number(sat.adcs->period_s) +
            " s; sensors must sample at least once per T_u";
        if (*where) (*where)->fail(what);
        if (const auto p = am.get("period_s")) p->fail(what);
        m.fail_at_key("adcs", what);
      }
    }
  }

  // [Jxx, Jyy, Jzz] or a 3×3 list of rows; symmetric, positive definite, principal moments of a rigid body.
  static Mat3 read_inertia(const Value& v) {
    const YAML::Node& n = v.node();
    Mat3 j = Mat3::Zero();
    if (n.IsSequence() && n.size() == 3 && n[0].IsSequence()) {
      const std::vector<Value> rows = v.list();
      for (int i = 0; i < 3; ++i) j.row(i) = vec3(rows[static_cast<std::size_t>(i)].numbers(3)).transpose();
      const double scale = j.cwiseAbs().maxCoeff();
      for (int r = 0; r < 3; ++r) {
        for (int c = r + 1; c < 3; ++c) {
          if (std::abs(j(r, c) - j(c, r)) > kSymmetryTolerance * scale) {
            v.fail("an inertia matrix must be symmetric: row " + std::to_string(r + 1) + ", column " +
                   std::to_string(c + 1) + " is " + format_number(j(r, c)) + " but row " +
                   std::to_string(c + 1) + ", column " + std::to_string(r + 1) + " is " +
                   format_number(j(c, r)));
          }
        }
      }
      j = 0.5 * (j + j.transpose()).eval();
    } else if (n.IsSequence() && n.size() == 3) {
      j = vec3(v.numbers(3, Range::positive())).asDiagonal();
    } else {
      v.fail(
          "expected the principal moments [Jxx, Jyy, Jzz] or a 3x3 list of rows [[Jxx, Jxy, Jxz], ...], "
          "got " +
          v.found());
    }
    const Vec3 l = Eigen::SelfAdjointEigenSolver<Mat3>(j).eigenvalues();  // ascending
    const std::string moments =
        "principal moments " + format_number(l[0]) + ", " + format_number(l[1]) + ", " + format_number(l[2]);
    if (!(l[0] > 0)) v.fail("an inertia matrix must be positive definite; its " + moments + " kg m^2");
    if (l[2] > (l[0] + l[1]) * (1 + kSymmetryTolerance)) {
      v.fail("not the inertia of a rigid body: its " + moments +
             " kg m^2 break the triangle inequality (the largest must not exceed the sum of the other two)");
    }
    return j;
  }

  // Eq. 3's panel modes: {modal_inertia_kg_m2, frequency_hz, damping_ratio, coupling_kg_m2}. The attitude
  // integrator's 50 ms RK4 step needs ω_j h ≤ 1 (frequency_hz ≤ 3.18); J − Σ J_r a aᵀ − Σ d dᵀ/μ must stay
  // positive definite (the panels' coupling smaller than the body).
  void read_flexible_modes(const Value& v, SatelliteSpec& sat) {
    const std::vector<Value> items = v.list();
    if (items.size() > static_cast<std::size_t>(kMaxFlexibleModes))
      v.fail("at most " + std::to_string(kMaxFlexibleModes) + " flexible modes, got " +
             std::to_string(items.size()));
    Mat3 platform = *sat.inertia_kg_m2;
    if (sat.wheels)
      for (const WheelProperties& p : sat.wheels->wheels)
        platform -= p.rotor_inertia_kgm2 * p.axis_body * p.axis_body.transpose();
    for (const Value& item : items) {
      const Map fm = item.map({"modal_inertia_kg_m2", "frequency_hz", "damping_ratio", "coupling_kg_m2"});
      FlexibleMode f;
      f.modal_inertia_kgm2 = fm.require("modal_inertia_kg_m2").number(Range::positive());
      const Value freq = fm.require("frequency_hz");
      const double hz = freq.number(Range::positive());
      if (hz > 1.0 / (2 * M_PI * 0.05))
        freq.fail("at most " + format_number(1.0 / (2 * M_PI * 0.05)) +
                  " Hz: the attitude is integrated with 50 ms RK4 steps (omega h <= 1)");
      f.frequency_rad_s = 2 * M_PI * hz;
      if (const auto d = fm.get("damping_ratio")) f.damping_ratio = d->number(Range::closed(0, 1));
      f.coupling_body_kgm2 = vec3(fm.require("coupling_kg_m2").numbers(3));
      platform -= f.coupling_body_kgm2 * f.coupling_body_kgm2.transpose() / f.modal_inertia_kgm2;
      sat.flexible_modes.push_back(f);
    }
    const double smallest = Eigen::SelfAdjointEigenSolver<Mat3>(platform).eigenvalues()[0];
    if (!(smallest > 0))
      v.fail("J - sum J_r a a^T - sum d d^T / mu is not positive definite (smallest eigenvalue " +
             format_number(smallest) + " kg m^2): the panels' coupling_kg_m2 is too large for this inertia");
  }

  static void check_inertia_with_rotors(const Value& at, const Mat3& j, const WheelsSpec& w) {
    Mat3 body = j;
    for (const WheelProperties& p : w.wheels)
      body -= p.rotor_inertia_kgm2 * p.axis_body * p.axis_body.transpose();
    const double smallest = Eigen::SelfAdjointEigenSolver<Mat3>(body).eigenvalues()[0];
    if (!(smallest > 0)) {
      at.fail(
          "J - sum J_r a a^T (the inertia without the rotors' spin inertia) is not positive definite "
          "(smallest eigenvalue " +
          format_number(smallest) +
          " kg m^2): the wheels' rotor_inertia_kg_m2 is too large for this inertia");
    }
  }

  WheelsSpec read_wheels(const Value& v) {
    const Map m =
        v.map({"layout", "gamma_deg", "axes_body", "rotor_inertia_kg_m2", "max_torque_Nm", "max_momentum_Nms",
               "dry_friction_Nm", "viscous_friction_Nms", "initial_speed_rad_s"});
    WheelsSpec w;
    std::size_t layout = 0;
    if (const auto x = m.get("layout")) layout = x->choice(kWheelLayoutNames);
    w.layout = static_cast<WheelLayout>(layout);
    const std::string layout_here =
        "the layout here is '" + kWheelLayoutNames[layout] + "'" + (m.has("layout") ? "" : " (the default)");
    if (const auto x = m.get("gamma_deg")) {
      if (w.layout != WheelLayout::kGePyramid) x->fail("only used by layout 'ge-pyramid'; " + layout_here);
      w.gamma_rad = x->number({0, 90, true, true}) * kDeg;
    }
    WheelAxes axes;
    switch (w.layout) {
      case WheelLayout::kGePyramid:
        axes = WheelCluster::ge_pyramid(w.gamma_rad).axes_body();
        break;
      case WheelLayout::kNasa3Plus1:
        axes = WheelCluster::nasa_3_plus_1().axes_body();
        break;
      case WheelLayout::kCustom:
        break;
    }
    if (w.layout == WheelLayout::kCustom) {
      const Value list = m.require("axes_body");
      const std::vector<Value> items = list.list();
      if (items.size() < 3) {
        list.fail("expected at least 3 wheel axes (3 numbers each), got " + list.found());
      }
      if (items.size() > static_cast<std::size_t>(kMaxWheels)) {
        list.fail("at most " + std::to_string(kMaxWheels) +
                  " wheels are supported (the telemetry carries 8), got " + std::to_string(items.size()));
      }
      axes.resize(3, static_cast<Eigen::Index>(items.size()));
      for (std::size_t i = 0; i < items.size(); ++i) {
        const Vec3 a = vec3(items[i].numbers(3));
        if (!(a.norm() > 0)) items[i].fail("a wheel axis must be a non-zero vector, got [0, 0, 0]");
        axes.col(static_cast<Eigen::Index>(i)) = a.normalized();
      }
      const Mat3 gram = axes * axes.transpose();
      const Vec3 l = Eigen::SelfAdjointEigenSolver<Mat3>(gram).eigenvalues();
      if (!(l[0] > kRankTolerance * l[2])) {
        const int rank = l[1] > kRankTolerance * l[2] ? 2 : 1;
        list.fail("the wheel axes span only a " + std::string(rank == 2 ? "plane" : "line") + " (rank " +
                  std::to_string(rank) + "); they must span all three body axes (rank 3)");
      }
    } else if (const auto x = m.get("axes_body")) {
      x->fail("only used by layout 'custom'; " + layout_here);
    }
    const std::size_t n = static_cast<std::size_t>(axes.cols());
    const WheelProperties nominal;
    const auto read = [&](const char* key, double fallback, const Range& range) {
      if (const auto x = m.get(key)) return per_wheel(*x, n, range);
      return PerWheel{std::vector<double>(n, fallback), std::vector<Value>(n, v)};
    };
    const PerWheel rotor = read("rotor_inertia_kg_m2", nominal.rotor_inertia_kgm2, Range::positive());
    const PerWheel torque = read("max_torque_Nm", nominal.max_torque_Nm, Range::positive());
    const PerWheel momentum = read("max_momentum_Nms", nominal.max_momentum_Nms, Range::positive());
    const PerWheel dry = read("dry_friction_Nm", nominal.dry_friction_Nm, Range::at_least(0));
    const PerWheel viscous = read("viscous_friction_Nms", nominal.viscous_friction_Nms, Range::at_least(0));
    const PerWheel speed = read("initial_speed_rad_s", 0.0, Range::any());
    for (std::size_t i = 0; i < n; ++i) {
      const std::string wheel = "wheel " + std::to_string(i + 1) + ": ";
      if (!(dry.x[i] < torque.x[i])) {
        dry.at[i].fail(wheel + "dry friction " + format_number(dry.x[i]) +
                       " N m is not below max_torque_Nm = " + format_number(torque.x[i]) +
                       " N m (the motor could not overcome it)");
      }
      const double h = rotor.x[i] * std::abs(speed.x[i]);
      if (h > momentum.x[i]) {
        speed.at[i].fail(wheel + "|J_r Omega| = " + format_number(h) +
                         " N m s exceeds max_momentum_Nms = " + format_number(momentum.x[i]) + " N m s");
      }
      WheelProperties p;
      p.axis_body = axes.col(static_cast<Eigen::Index>(i));
      p.rotor_inertia_kgm2 = rotor.x[i];
      p.max_torque_Nm = torque.x[i];
      p.max_momentum_Nms = momentum.x[i];
      p.dry_friction_Nm = dry.x[i];
      p.viscous_friction_Nms = viscous.x[i];
      w.wheels.push_back(p);
    }
    w.initial_speed_rad_s = speed.x;
    return w;
  }

  static void read_sensors(const Value& v, SensorsSpec& s, std::optional<Value>& star_period,
                           std::optional<Value>& wheel_period) {
    const Map m = v.map({"star_tracker", "gyro", "wheel_speed", "magnetometer"});
    if (const auto x = m.get("star_tracker")) {
      const Map sm = x->map({"period_s", "noise_rad", "bias_rad"});
      if ((star_period = sm.get("period_s")))
        s.star_tracker_period_s = star_period->number(Range::positive());
      if (const auto y = sm.get("noise_rad")) s.star_tracker_noise_rad = y->number(Range::at_least(0));
      if (const auto y = sm.get("bias_rad")) s.star_tracker_bias_rad = vec3_or_number(*y);
    }
    if (const auto x = m.get("gyro")) {
      const Map gm = x->map({"noise_rad_s", "bias_rad_s"});
      if (const auto y = gm.get("noise_rad_s")) s.gyro_noise_rad_s = y->number(Range::at_least(0));
      if (const auto y = gm.get("bias_rad_s")) s.gyro_bias_rad_s = vec3_or_number(*y);
    }
    if (const auto x = m.get("wheel_speed")) {
      const Map wm = x->map({"period_s", "noise_rad_s"});
      if ((wheel_period = wm.get("period_s")))
        s.wheel_speed_period_s = wheel_period->number(Range::positive());
      if (const auto y = wm.get("noise_rad_s")) s.wheel_speed_noise_rad_s = y->number(Range::at_least(0));
    }
    if (const auto x = m.get("magnetometer")) {
      const Map mm = x->map({"noise_T"});
      if (const auto y = mm.get("noise_T")) s.magnetometer_noise_T = y->number(Range::at_least(0));
    }
  }

  AdcsSpec read_adcs(const Value& v, const SatelliteSpec& sat) {
    const Map m = v.map(kAdcsKeys);
    AdcsSpec a;
    if (const auto x = m.get("period_s")) a.period_s = x->number(Range::positive());
    a.magnetic_period_s = a.period_s;
    if (const auto x = m.get("magnetic_period_s")) {
      a.magnetic_period_s = x->number(Range::positive());
      const double k = std::round(a.magnetic_period_s / a.period_s);
      if (!(k >= 1) ||
          std::abs(a.magnetic_period_s - k * a.period_s) > kMultipleTolerance * a.magnetic_period_s) {
        char periods[32];
        std::snprintf(periods, sizeof periods, "%.10g", a.magnetic_period_s / a.period_s);
        x->fail("must be a whole multiple (>= 1) of period_s = " + format_number(a.period_s) +
                " s (T_u^m >= T_u), got " + format_number(a.magnetic_period_s) + " s = " + periods +
                " periods");
      }
    }
    if (const auto x = m.get("distribution")) {
      const Map dm = x->map({"rho", "phi_rho_1_s", "mu_rho_1_s"});
      if (const auto y = dm.get("rho")) a.distribution.rho = y->number({0, 1, true, true});
      if (const auto y = dm.get("phi_rho_1_s")) a.distribution.phi_rho_1_s = y->number(Range::positive());
      if (const auto y = dm.get("mu_rho_1_s")) a.distribution.mu_rho_1_s = y->number(Range::positive());
    }
    if (const auto x = m.get("attitude_law")) {
      const Map lm =
          x->map({"b", "c", "k_1_s2", "p", "filter_time_constant_s", "rate_damping_1_s", "integral_limit"});
      AttitudeLawGains& g = a.attitude_law;
      if (const auto y = lm.get("b")) g.b = vec3_or_number(*y, Range::closed(0, 1));
      if (const auto y = lm.get("c")) g.c = vec3_or_number(*y);
      if (const auto y = lm.get("k_1_s2")) g.k_1_s2 = vec3_or_number(*y, Range::at_least(0));
      if (const auto y = lm.get("p")) g.p = vec3_or_number(*y);
      if (const auto y = lm.get("filter_time_constant_s"))
        g.filter_time_constant_s = y->number(Range::at_least(0));
      if (const auto y = lm.get("rate_damping_1_s"))
        g.rate_damping_1_s = vec3_or_number(*y, Range::at_least(0));
      if (const auto y = lm.get("integral_limit")) g.integral_limit = vec3_or_number(*y, Range::at_least(0));
    }
    read_friction_observer(m.get("friction_observer"), sat.sensors.wheel_speed_period_s, a.friction_observer);
    if (!sat.magnetorquers) a.dump_impulse_Nms = 0;
    if (const auto x = m.get("unloading")) {
      const Map um = x->map({"dump_impulse_Nms"});
      if (const auto y = um.get("dump_impulse_Nms")) {
        a.dump_impulse_Nms = y->number(Range::at_least(0));
        if (a.dump_impulse_Nms > 0 && !sat.magnetorquers) {
          y->fail("magnetic unloading needs magnetorquers in this satellite (or dump_impulse_Nms: 0)");
        }
      }
    }
    if (const auto x = m.get("guidance")) read_guidance(*x, a.guidance);
    if (const auto x = m.get("failure_detection")) {
      a.failure_detection = static_cast<FailureDetection>(x->choice({"command-only", "observer"}));
    }
    return a;
  }

  // {time_constant_s} (critically damped, docs/models.md §9) or {g1, g2_1_s}; the error dynamics must be
  // stable.
  static void read_friction_observer(const std::optional<Value>& v, double period_s,
                                     FrictionObserverSpec& f) {
    const auto critically_damped = [&](double tau) {
      const FrictionObserverGains g = critically_damped_friction_gains(tau, period_s);
      f.time_constant_s = tau;
      f.g1 = g.g1;
      f.g2_1_s = g.g2_1_s;
    };
    if (!v) {
      critically_damped(f.time_constant_s);
      return;
    }
    const Map m = v->map({"time_constant_s", "g1", "g2_1_s"});
    const std::vector<std::string> given = m.present({"time_constant_s", "g1", "g2_1_s"});
    if (m.has("time_constant_s") && given.size() > 1) {
      m.fail_at_key(given[1], "give either time_constant_s or the gains g1 and g2_1_s, not both ('" +
                                  given[0] + "' is already given)");
    }
    if (const auto x = m.get("time_constant_s")) {
      critically_damped(x->number(Range::positive()));
      return;
    }
    if (given.empty()) {
      critically_damped(f.time_constant_s);
      return;
    }
    f.time_constant_s = 0;
    f.g1 = m.require("g1").number();
    f.g2_1_s = m.require("g2_1_s").number();
    // e_{s+1} = [[1 − g1, −T_q], [−g2, 1]] e_s: z² + a1 z + a0 with a1 = g1 − 2, a0 = 1 − g1 − g2 T_q (Jury).
    const double a0 = 1 - f.g1 - f.g2_1_s * period_s;
    const double a1 = f.g1 - 2;
    if (!(std::abs(a0) < 1 && 1 + a1 + a0 > 0 && 1 - a1 + a0 > 0)) {
      v->fail("the observer's error dynamics (eq. 9) are unstable with g1 = " + format_number(f.g1) +
              ", g2_1_s = " + format_number(f.g2_1_s) +
              " at T_q = sensors.wheel_speed.period_s = " + format_number(period_s) +
              " s: they need g2_1_s < 0, |1 - g1 - g2 T_q| < 1 and 4 - 2 g1 - g2 T_q > 0");
    }
  }

  void read_guidance(const Value& v, GuidanceSpec& g) {
    const Map m = v.map({"mode", "max_rate_deg_s", "max_accel_deg_s2", "segments"});
    if (const auto x = m.get("mode")) g.mode = static_cast<GuidanceMode>(x->choice(kGuidanceModeNames));
    if (const auto x = m.get("max_rate_deg_s")) g.max_rate_rad_s = x->number(Range::positive()) * kDeg;
    if (const auto x = m.get("max_accel_deg_s2")) g.max_accel_rad_s2 = x->number(Range::positive()) * kDeg;
    if (g.mode != GuidanceMode::kScan) {
      if (const auto x = m.get("segments")) {
        x->fail("only used by mode 'scan'; the mode here is '" +
                kGuidanceModeNames[static_cast<std::size_t>(g.mode)] + "'" +
                (m.has("mode") ? "" : " (the default)"));
      }
      return;
    }
    const Value list = m.require("segments");
    const std::vector<Value> items = list.list();
    if (items.empty()) list.fail("expected at least one scanning segment, got an empty list");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const Map sm = items[i].map({"start_s", "duration_s", "euler_lvlh_deg", "rate_deg_s"});
      ScanSegment s;
      const Value start = sm.require("start_s");
      s.start_s = start.number(Range::at_least(0));
      if (s.start_s >= sc_.duration_s) {
        start.fail("starts at " + format_number(s.start_s) +
                   " s, not before the end of the run (duration_s = " + format_number(sc_.duration_s) +
                   " s)");
      }
      if (i > 0) {
        const ScanSegment& prev = g.segments.back();
        const double end = prev.start_s + prev.duration_s;
        if (s.start_s < end) {
          start.fail("overlaps " + items[i - 1].path() + ", which lasts until " + format_number(end) +
                     " s; segments must be in time order and must not overlap");
        }
      }
      s.duration_s = sm.require("duration_s").number(Range::positive());
      s.euler_lvlh_rad = vec3(sm.require("euler_lvlh_deg").numbers(3)) * kDeg;
      if (const auto x = sm.get("rate_deg_s")) {
        s.rate_rad_s = vec3(x->numbers(3)) * kDeg;
        if (s.rate_rad_s.cwiseAbs().maxCoeff() > g.max_rate_rad_s * (1 + kMultipleTolerance)) {
          x->fail("a scanning rate of " + format_number(s.rate_rad_s.cwiseAbs().maxCoeff() / kDeg) +
                  " deg/s exceeds max_rate_deg_s = " + format_number(g.max_rate_rad_s / kDeg) + " deg/s");
        }
      }
      g.segments.push_back(s);
    }
  }

  // ---- failures: validated against the satellites (read before)
  // ----------------------------------------------
  void read_failures(const Value& v) {
    if (!v.node().IsSequence())
      v.fail("expected a list of failures (lines starting with '- '), got " + v.found());
    std::vector<std::string> ids;
    for (const auto& s : sc_.satellites) ids.push_back(s.id);
    const std::vector<Value> items = v.list();
    for (std::size_t i = 0; i < items.size(); ++i) {
      const Map m = items[i].map({"at_s", "satellite", "wheel", "mode", "magnitude_Nm"});
      FailureSpec f;
      const Value at = m.require("at_s");
      f.at_s = at.number(Range::at_least(0));
      if (!(f.at_s < sc_.duration_s)) {
        at.fail("at " + format_number(f.at_s) + " s is not inside the run: times must be >= 0 and before " +
                "duration_s = " + format_number(sc_.duration_s) + " s");
      }
      const Value sat_value = m.require("satellite");
      f.satellite = sat_value.string();
      const auto it = std::find(ids.begin(), ids.end(), f.satellite);
      if (it == ids.end()) {
        std::string msg = "unknown satellite '" + f.satellite + "': no satellite has this id";
        if (const auto c = yaml_schema::closest(f.satellite, ids)) msg += ", did you mean '" + *c + "'?";
        sat_value.fail(msg + " (ids: " + join(ids) + ")");
      }
      const std::size_t j = static_cast<std::size_t>(it - ids.begin());
      const SatelliteSpec& sat = sc_.satellites[j];
      if (!sat.wheels) {
        sat_value.fail("satellite '" + f.satellite + "' has no wheels (" + sources_[j].path + ", line " +
                       std::to_string(sources_[j].id->mark().line + 1) + ", has no 'wheels' key)");
      }
      const Value wheel = m.require("wheel");
      f.wheel = static_cast<int>(wheel.integer(1, std::numeric_limits<int>::max()));
      if (f.wheel > sat.wheels->size()) {
        wheel.fail("satellite '" + f.satellite + "' has " + std::to_string(sat.wheels->size()) +
                   " wheels (1.." + std::to_string(sat.wheels->size()) + "), got wheel " +
                   std::to_string(f.wheel));
      }
      const std::size_t mode = m.require("mode").choice(kFailureModeNames);
      f.mode = kWheelFailureModeNames[mode].mode;
      const bool needs_magnitude =
          f.mode == WheelFailureMode::kFrictionIncrease || f.mode == WheelFailureMode::kTorqueLimitReduction;
      if (!needs_magnitude) {
        if (const auto x = m.get("magnitude_Nm")) {
          x->fail("only used by modes friction and torque-limit; the mode here is '" +
                  kFailureModeNames[mode] + "'");
        }
      } else {
        const Value magnitude = m.require("magnitude_Nm");
        f.magnitude_Nm = magnitude.number(Range::positive());
        const double nominal = sat.wheels->wheels[static_cast<std::size_t>(f.wheel - 1)].max_torque_Nm;
        if (f.mode == WheelFailureMode::kTorqueLimitReduction && f.magnitude_Nm > nominal) {
          magnitude.fail("a reduced torque limit of " + format_number(f.magnitude_Nm) +
                         " N m exceeds the wheel's max_torque_Nm = " + format_number(nominal) + " N m");
        }
      }
      for (std::size_t k = 0; k < sc_.failures.size(); ++k) {
        const FailureSpec& e = sc_.failures[k];
        if (e.satellite == f.satellite && e.wheel == f.wheel && e.at_s == f.at_s) {
          at.fail("failures[" + std::to_string(k) + "] (line " + std::to_string(failure_lines_[k]) +
                  ") already changes wheel " + std::to_string(f.wheel) + " of '" + f.satellite + "' at " +
                  format_number(f.at_s) + " s; give one failure per wheel and time");
        }
      }
      failure_lines_.push_back(items[i].mark().line + 1);
      sc_.failures.push_back(f);
    }
  }

  void check_hcw_chiefs() {
    std::vector<std::string> ids;
    for (const auto& s : sc_.satellites) ids.push_back(s.id);
    for (std::size_t i = 0; i < sc_.satellites.size(); ++i) {
      const SatelliteSpec& sat = sc_.satellites[i];
      if (sat.orbit.kind != InitialOrbit::Kind::kHcw) continue;
      const Value& chief_value = *sources_[i].chief;
      const std::string& chief_id = sat.orbit.hcw_chief;
      if (chief_id == sat.id) chief_value.fail("a satellite cannot be its own chief");
      const auto it = std::find(ids.begin(), ids.end(), chief_id);
      if (it == ids.end()) {
        std::string msg = "unknown chief '" + chief_id + "': no satellite has this id";
        if (const auto c = yaml_schema::closest(chief_id, ids)) msg += ", did you mean '" + *c + "'?";
        chief_value.fail(msg + " (ids: " + join(ids) + ")");
      }
      const std::size_t j = static_cast<std::size_t>(it - ids.begin());
      const SatelliteSpec& chief = sc_.satellites[j];
      const std::string where =
          " (" + sources_[j].path + ", line " + std::to_string(sources_[j].id->mark().line + 1) + ")";
      switch (chief.orbit.kind) {
        case InitialOrbit::Kind::kHcw:
          chief_value.fail("chief '" + chief_id + "' is itself placed by hcw" + where +
                           "; a chief's orbit must be given by elements or eci");
        case InitialOrbit::Kind::kElements:
          if (!(chief.orbit.elements.e < kCircularTolerance)) {
            chief_value.fail("chief '" + chief_id + "' is not on a circular orbit: e = " +
                             format_number(chief.orbit.elements.e) + where + "; HCW constants need e < 1e-9");
          }
          break;
        case InitialOrbit::Kind::kEci: {
          const Vec3& r = chief.orbit.eci.r_m;
          const Vec3& vel = chief.orbit.eci.v_m_s;
          const double flight = std::abs(r.dot(vel)) / (r.norm() * vel.norm());
          const double energy = vel.squaredNorm() * r.norm() / sc_.environment.gravity.mu_m3_s2;
          if (!(flight < kCircularTolerance) || !(std::abs(energy - 1) < kCircularTolerance)) {
            chief_value.fail("chief '" + chief_id +
                             "' is not on a circular orbit: its ECI state has |r.v|/(|r||v|) = " +
                             format_number(flight) + " and |v|^2 r/mu = " + format_number(energy) + where +
                             "; HCW constants need them within 1e-9 of 0 and 1");
          }
          break;
        }
      }
    }
  }

  std::string file_;
  Scenario sc_;
  std::vector<SatelliteSource> sources_;
  std::vector<int> failure_lines_;  // line of each failure read, for the duplicate check
};

[[noreturn]] void command_line_error(const std::string& key, const std::string& message) {
  throw ScenarioError(kCommandLine, 0, 0, key, message);
}

void apply_overrides(Scenario& sc, const ScenarioOverrides& o) {
  if (o.duration_s) {
    const double d = *o.duration_s;
    if (!(std::isfinite(d) && d > 0))
      command_line_error("duration_s", "out of range: must be > 0, got " + format_number(d));
    if (const auto problem = multiple_problem(d, sc.step_s)) {
      command_line_error("duration_s", *problem + " (step_s comes from " + sc.source_path + ")");
    }
    sc.duration_s = d;
  }
  if (o.realtime_factor) {
    const double x = *o.realtime_factor;
    if (!(std::isfinite(x) && x >= 0)) {
      command_line_error("run.realtime", "out of range: must be >= 0 (0 = batch), got " + format_number(x));
    }
    sc.run.realtime_factor = x;
  }
  if (o.domain_id) {
    if (*o.domain_id < 0 || *o.domain_id > 232) {
      command_line_error("run.domain_id",
                         "out of range: must be in 0..232, got " + std::to_string(*o.domain_id));
    }
    sc.run.domain_id = *o.domain_id;
  }
  if (o.debug_publish_jitter_us) {
    if (*o.debug_publish_jitter_us < 0 || *o.debug_publish_jitter_us > 100000) {
      command_line_error("run.debug_publish_jitter_us", "out of range: must be in 0..100000, got " +
                                                            std::to_string(*o.debug_publish_jitter_us));
    }
    sc.run.debug_publish_jitter_us = *o.debug_publish_jitter_us;
  }
  if (o.transport) sc.run.transport.kind = *o.transport;
  if (o.interface) sc.run.transport.interface = *o.interface;
  if (o.discovery_server) {
    const std::string problem = discovery_server_problem(*o.discovery_server);
    if (!problem.empty()) command_line_error("run.discovery_server", problem);
    sc.run.transport.discovery_server = *o.discovery_server;
  }
  if (o.shared_memory) sc.run.transport.shared_memory = *o.shared_memory;
  if (sc.run.transport.kind == Transport::kLan && sc.run.transport.interface.empty()) {
    command_line_error(
        "run.interface",
        "transport lan needs an interface (--interface NAME or run.interface in the scenario)");
  }
  if (o.security) sc.run.security = *o.security;
  if (o.restart_on_failure) sc.run.restart_on_failure = *o.restart_on_failure;
  if (o.security_dir) {
    sc.run.security = true;
    sc.run.security_dir = *o.security_dir;
  }
  sc.run.transport.kind =
      effective_transport(sc.run.transport.kind, sc.run.security, sc.run.restart_on_failure);
}

}  // namespace

Scenario load_scenario_text(const std::string& yaml_text, const std::string& display_name,
                            const ScenarioOverrides& overrides) {
  Scenario sc = Loader(display_name).load(yaml_text);
  apply_overrides(sc, overrides);
  return sc;
}

Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path, 0, 0, "", "is a directory, not a scenario file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, 0, "", std::string("cannot open the file: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
    throw ScenarioError(path, 0, 0, "", std::string("cannot read the file: ") + std::strerror(errno));
  return load_scenario_text(text.str(), path, overrides);
}

}  // namespace cs
