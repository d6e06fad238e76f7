// environment_bench: what the environment service's models cost per step, a measurement and not a test (see
// docs/benchmark.md, "Environment cost"). For N satellites on circular LEO orbits it times, step after step,
// EnvironmentModels::sample() for every satellite, as the service's reader listener does for every state it
// receives. Two configurations: the cheap set (exponential + tilted dipole + cylindrical shadow, what
// constellation_bench runs) and the full set (GOST R 25645.166-2004 with F10.7 = F81 = 125 and Kp = 2,
// IGRF-14 to degree 13, conical shadow, corotating wind; epoch 2012-01-01). The full set is also timed one
// component at a time, and with 2 std::threads over batches of satellites (each with its own
// EnvironmentModels), whose samples must be bit-identical to the single-threaded ones. The figures are set
// against the cost of the distributed run per satellite-step measured by constellation_bench.
//
//   environment_bench [--steps K] [--sizes 1,16,64] [--repeats R]
//
// Exit code 0 whatever the figures are; 1 on an error (bad option, data not found, threaded results differ).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "math/time_scales.h"
#include "models/environment_models.h"
#include "models/igrf_field.h"
#include "models/sun_model.h"

namespace {

using Clock = std::chrono::steady_clock;

// Wall time the distributed run adds per satellite and step: "Cost grows by ≈ 99 µs of wall time per added
// satellite per step" (README.md, "Performance", from constellation_bench's measured figures; two DDS
// deliveries per satellite per step on 2 cores). docs/benchmark.md "Figures measured" gives, for its own run,
// a least-squares fit of 125.9 µs and marginal costs of 51.0-142.8 µs per added satellite per step.
constexpr double kDdsWallPerSatelliteStepUs = 99.0;
// The smallest marginal cost of docs/benchmark.md "Figures measured" (N 2 -> 4): the least favourable
// yardstick.
constexpr double kDdsWallPerSatelliteStepMinUs = 51.0;

constexpr double kStepS = 1.0;
constexpr double kDeg = M_PI / 180.0;
constexpr double kMu = 3.986004418e14;  // m³/s², GravityModel's default
constexpr double kAltitudeM = 500e3;    // as constellation_bench's scenarios
constexpr double kInclinationDeg = 53;
constexpr int kThreads = 2;  // the machine has 2 cores

struct Options {
  int steps = 5400;
  std::vector<int> sizes{1, 16, 64};
  int repeats = 3;
};

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  if (!(f >> a >> b >> c)) return "unknown";
  return a + " " + b + " " + c;
}

// --- Orbits
// -------------------------------------------------------------------------------------------------

// P = the largest divisor of N not above √N planes, N/P satellites per plane, 360°/N phase between planes
// (the Walker-like layout of constellation_bench).
int plane_count(int n) {
  int p = 1;
  for (int d = 1; d * d <= n; ++d) {
    if (n % d == 0) p = d;
  }
  return p;
}

// states[k * n + i]: satellite i at step k. Each circular orbit is advanced by a fixed rotation of n·dt about
// its normal (Kepler motion of a circular orbit): the point is the environment's cost, not the orbit.
std::vector<cs::StateVector> constellation_states(int n, int steps) {
  const double a = cs::kWgs84A_m + kAltitudeM, mean_motion = std::sqrt(kMu / (a * a * a));
  const int planes = plane_count(n), per_plane = n / planes;
  std::vector<cs::StateVector> states(static_cast<std::size_t>(n) * static_cast<std::size_t>(steps));
  for (int plane = 0; plane < planes; ++plane) {
    for (int j = 0; j < per_plane; ++j) {
      const int idx = plane * per_plane + j;
      const double raan = 2 * M_PI * plane / planes, inc = kInclinationDeg * kDeg;
      const double u = 2 * M_PI * j / per_plane + 2 * M_PI * plane / n;
      const cs::Vec3 p(std::cos(raan), std::sin(raan), 0);  // ascending node
      const cs::Vec3 q(-std::sin(raan) * std::cos(inc), std::cos(raan) * std::cos(inc), std::sin(inc));
      cs::StateVector s{a * (std::cos(u) * p + std::sin(u) * q),
                        mean_motion * a * (-std::sin(u) * p + std::cos(u) * q)};
      const cs::Mat3 rot = Eigen::AngleAxisd(mean_motion * kStepS, p.cross(q)).toRotationMatrix();
      for (int k = 0; k < steps; ++k) {
        states[static_cast<std::size_t>(k) * n + idx] = s;
        s.r_m = rot * s.r_m;
        s.v_m_s = rot * s.v_m_s;
      }
    }
  }
  return states;
}

// --- Configurations
// -----------------------------------------------------------------------------------------

cs::EnvironmentConfig base_config() {
  cs::EnvironmentConfig c;
  c.epoch_jd_utc = *cs::parse_iso8601_utc_to_jd("2012-01-01T00:00:00Z");
  c.earth.angle_at_epoch_rad = cs::gmst_rad(c.epoch_jd_utc);  // as the scenario loader does
  return c;
}

cs::EnvironmentConfig cheap_config() {
  cs::EnvironmentConfig c = base_config();
  c.atmosphere.kind = cs::AtmosphereKind::kExponential;
  c.atmosphere.corotating = true;  // as constellation_bench's scenarios
  c.magnetic = cs::MagneticFieldKind::kTiltedDipole;
  c.shadow = cs::ShadowModel::kCylindrical;
  return c;
}

cs::EnvironmentConfig full_config() {
  cs::EnvironmentConfig c = base_config();
  c.atmosphere.kind = cs::AtmosphereKind::kGost;
  c.atmosphere.corotating = true;
  c.space_weather.f107 = 125;
  c.space_weather.f107_avg = 125;
  c.space_weather.kp = 2;
  c.space_weather.kp_3h = -1;
  c.magnetic = cs::MagneticFieldKind::kIgrf;
  c.igrf_degree = 13;
  c.shadow = cs::ShadowModel::kConical;
  return c;
}

// --- Timing
// -------------------------------------------------------------------------------------------------

struct Timing {
  double total_s = 0;           // wall time of the timed work over all steps
  std::vector<double> step_us;  // per step (empty when only the total is known)
  double percentile(double p) const {
    if (step_us.empty()) return NAN;
    std::vector<double> v = step_us;
    const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
    return v[i];
  }
};

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The best (smallest total) of `repeats` runs of f, which returns a Timing.
template <typename F>
Timing best_of(int repeats, F&& f) {
  Timing best;
  for (int r = 0; r < repeats; ++r) {
    Timing t = f();
    if (r == 0 || t.total_s < best.total_s) best = std::move(t);
  }
  return best;
}

// Sinks that keep the optimiser from dropping what is timed.
volatile double g_sink = 0;

// sample() for every satellite of every step, one thread, each step timed apart: the service's work.
Timing time_sample_single(cs::EnvironmentModels& models, const std::vector<cs::StateVector>& states, int n,
                          int steps, std::vector<cs::EnvironmentSampleData>* out) {
  Timing t;
  t.step_us.resize(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    const double t_s = k * kStepS;
    const cs::StateVector* s = &states[static_cast<std::size_t>(k) * n];
    cs::EnvironmentSampleData* o = &(*out)[static_cast<std::size_t>(k) * n];
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) o[i] = models.sample(s[i], t_s);
    const auto t1 = Clock::now();
    t.step_us[static_cast<std::size_t>(k)] = seconds(t0, t1) * 1e6;
    t.total_s += seconds(t0, t1);
  }
  return t;
}

// Satellites [begin, end) of a batch split into kThreads contiguous parts.
std::pair<int, int> batch(int n, int b) { return {n * b / kThreads, n * (b + 1) / kThreads}; }

// kThreads threads, each with its own copy of the models, each running every step for its batch with no
// synchronisation between steps: the throughput bound. Wall time from the first thread's start to the join.
Timing time_sample_threads_free(const cs::EnvironmentModels& proto,
                                const std::vector<cs::StateVector>& states, int n, int steps,
                                std::vector<cs::EnvironmentSampleData>* out) {
  std::vector<cs::EnvironmentModels> models(kThreads, proto);
  const auto t0 = Clock::now();
  std::vector<std::thread> threads;
  for (int b = 0; b < kThreads; ++b) {
    threads.emplace_back([&, b] {
      const auto [lo, hi] = batch(n, b);
      for (int k = 0; k < steps; ++k) {
        const std::size_t base = static_cast<std::size_t>(k) * n;
        for (int i = lo; i < hi; ++i) (*out)[base + i] = models[b].sample(states[base + i], k * kStepS);
      }
    });
  }
  for (auto& th : threads) th.join();
  Timing t;
  t.total_s = seconds(t0, Clock::now());
  return t;
}

// The lock-step form a parallel service would take: for each step the main thread hands batch 1 to a worker
// (mutex + condition variable), does batch 0 itself and waits for the worker. Each step timed apart.
Timing time_sample_threads_lockstep(const cs::EnvironmentModels& proto,
                                    const std::vector<cs::StateVector>& states, int n, int steps,
                                    std::vector<cs::EnvironmentSampleData>* out) {
  static_assert(kThreads == 2, "one worker beside the main thread");
  std::vector<cs::EnvironmentModels> models(kThreads, proto);
  std::mutex m;
  std::condition_variable cv;
  int posted = -1, done = -1;  // the step handed to the worker, and the last one it finished
  bool quit = false;
  auto run_batch = [&](int b, int k) {
    const auto [lo, hi] = batch(n, b);
    const std::size_t base = static_cast<std::size_t>(k) * n;
    for (int i = lo; i < hi; ++i) (*out)[base + i] = models[b].sample(states[base + i], k * kStepS);
  };
  std::thread worker([&] {
    int seen = -1;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return quit || posted != seen; });
        if (quit) return;
        seen = posted;
      }
      run_batch(1, seen);
      {
        std::lock_guard<std::mutex> lock(m);
        done = seen;
      }
      cv.notify_all();
    }
  });
  Timing t;
  t.step_us.resize(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    const auto t0 = Clock::now();
    {
      std::lock_guard<std::mutex> lock(m);
      posted = k;
    }
    cv.notify_all();
    run_batch(0, k);
    {
      std::unique_lock<std::mutex> lock(m);
      cv.wait(lock, [&] { return done == k; });
    }
    const auto t1 = Clock::now();
    t.step_us[static_cast<std::size_t>(k)] = seconds(t0, t1) * 1e6;
    t.total_s += seconds(t0, t1);
  }
  {
    std::lock_guard<std::mutex> lock(m);
    quit = true;
  }
  cv.notify_all();
  worker.join();
  return t;
}

// One component for every satellite of every step; per_step(k, t_s) runs untimed before each step's loop
// (inputs that are one per step), per_sat(k, i, t_s) is what is timed, with the per-step part if
// `time_per_step` (the IGRF re-timing, done once per distinct t by sample()).
template <typename PerStep, typename PerSat>
Timing time_component(int n, int steps, bool time_per_step, PerStep&& per_step, PerSat&& per_sat) {
  Timing t;
  t.step_us.resize(static_cast<std::size_t>(steps));
  double acc = 0;
  for (int k = 0; k < steps; ++k) {
    const double t_s = k * kStepS;
    if (!time_per_step) per_step(k, t_s);
    const auto t0 = Clock::now();
    if (time_per_step) per_step(k, t_s);
    for (int i = 0; i < n; ++i) acc += per_sat(k, i, t_s);
    const auto t1 = Clock::now();
    t.step_us[static_cast<std::size_t>(k)] = seconds(t0, t1) * 1e6;
    t.total_s += seconds(t0, t1);
  }
  g_sink = g_sink + acc;
  return t;
}

// --- Bit-identity
// -------------------------------------------------------------------------------------------

bool same_bits(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}
bool same_bits(const cs::Vec3& a, const cs::Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
bool same_bits(const cs::EnvironmentSampleData& a, const cs::EnvironmentSampleData& b) {
  const cs::SpaceWeatherSample &w = a.space_weather, &v = b.space_weather;
  return same_bits(a.density_kg_m3, b.density_kg_m3) &&
         same_bits(a.density_scale_height_m, b.density_scale_height_m) &&
         same_bits(a.altitude_m, b.altitude_m) && same_bits(a.b_eci_T, b.b_eci_T) &&
         same_bits(a.sun_dir_eci, b.sun_dir_eci) && a.in_eclipse == b.in_eclipse &&
         same_bits(a.illumination, b.illumination) && same_bits(a.wind_eci_m_s, b.wind_eci_m_s) &&
         same_bits(w.f107_sfu, v.f107_sfu) && same_bits(w.f81_sfu, v.f81_sfu) &&
         same_bits(w.kp_daily, v.kp_daily) && same_bits(w.kp_3h, v.kp_3h) &&
         same_bits(w.ap_daily, v.ap_daily) && same_bits(w.ap_3h, v.ap_3h);
}
// The number of samples that differ in any bit.
std::size_t count_differences(const std::vector<cs::EnvironmentSampleData>& a,
                              const std::vector<cs::EnvironmentSampleData>& b) {
  std::size_t d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d += same_bits(a[i], b[i]) ? 0 : 1;
  return d;
}

// --- Options
// ------------------------------------------------------------------------------------------------

void usage(std::FILE* f) {
  std::fprintf(f,
               "usage: environment_bench [--steps K] [--sizes 1,16,64] [--repeats R]\n"
               "  --steps K     steps of 1 s per measurement (default 5400)\n"
               "  --sizes LIST  numbers of satellites (default 1,16,64)\n"
               "  --repeats R   passes per measurement, the best is reported (default 3)\n");
}

int positive_int(const std::string& s, const char* what) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != 0 || v < 1 || v > 100000000)
    throw std::invalid_argument(std::string(what) + ": " + s);
  return static_cast<int>(v);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage(stdout);
      std::exit(0);
    }
    if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
    const std::string v = argv[++i];
    if (a == "--steps") {
      o.steps = positive_int(v, "--steps");
    } else if (a == "--repeats") {
      o.repeats = positive_int(v, "--repeats");
    } else if (a == "--sizes") {
      o.sizes.clear();
      std::stringstream ss(v);
      for (std::string item; std::getline(ss, item, ',');) o.sizes.push_back(positive_int(item, "--sizes"));
      if (o.sizes.empty()) throw std::invalid_argument("--sizes: empty");
    } else {
      throw std::invalid_argument("unknown option " + a);
    }
  }
  return o;
}

// --- Report
// -------------------------------------------------------------------------------------------------

struct SizeResult {
  int n = 0;
  Timing cheap, full, density, field, sun, shadow, free_threads, lockstep_threads;
  std::size_t free_diff = 0, lockstep_diff = 0;
};

double per_sat_step_us(const Timing& t, int n, int steps) { return t.total_s * 1e6 / (double(n) * steps); }
double per_step_us(const Timing& t, int steps) { return t.total_s * 1e6 / steps; }

SizeResult measure(int n, const Options& o, const cs::EnvironmentConfig& cheap_cfg,
                   const cs::EnvironmentConfig& full_cfg, const cs::IgrfCoefficients& igrf_coeffs) {
  SizeResult r;
  r.n = n;
  const int k = o.steps;
  const std::vector<cs::StateVector> states = constellation_states(n, k);
  std::vector<cs::EnvironmentSampleData> ref(states.size()), other(states.size());

  cs::EnvironmentModels cheap(cheap_cfg);
  cs::EnvironmentModels full(full_cfg);
  // Warm-up (caches, lazy pages of the result buffers): a few steps of each, untimed.
  const int warm = std::min(k, 50);
  time_sample_single(cheap, states, n, warm, &ref);
  time_sample_single(full, states, n, warm, &ref);

  r.cheap = best_of(o.repeats, [&] { return time_sample_single(cheap, states, n, k, &other); });
  r.full = best_of(o.repeats, [&] { return time_sample_single(full, states, n, k, &ref); });

  // Components of the full set, each alone, with the same inputs as sample() gives them.
  const cs::EnvironmentConfig& c = full_cfg;
  auto state = [&](int step, int i) -> const cs::StateVector& {
    return states[static_cast<std::size_t>(step) * n + i];
  };
  auto jd = [&](double t_s) { return c.epoch_jd_utc + t_s / 86400.0; };
  auto nothing = [](int, double) {};
  r.density = best_of(o.repeats, [&] {
    return time_component(n, k, false, nothing, [&](int step, int i, double t_s) {
      return full.density_at(state(step, i).r_m, t_s).density_kg_m3;
    });
  });
  cs::IgrfField igrf(igrf_coeffs, c.igrf_degree, cs::decimal_year_from_jd_utc(c.epoch_jd_utc));
  double theta = 0;
  r.field = best_of(o.repeats, [&] {
    return time_component(
        n, k, true,
        [&](int, double t_s) {
          igrf.set_time_jd_utc(jd(t_s));  // once per step, as sample() re-times it once per distinct t
          theta = c.earth.angle_rad(t_s);
        },
        [&](int step, int i, double) { return igrf.field_eci_T(state(step, i).r_m, theta).x(); });
  });
  r.sun = best_of(o.repeats, [&] {
    return time_component(n, k, false, nothing,
                          [&](int, int, double t_s) { return cs::sun_position(jd(t_s)).r_eci_m.x(); });
  });
  cs::Vec3 sun_r = cs::Vec3::Zero();
  r.shadow = best_of(o.repeats, [&] {
    return time_component(
        n, k, false, [&](int, double t_s) { sun_r = cs::sun_position(jd(t_s)).r_eci_m; },
        [&](int step, int i, double) {
          return cs::illuminated_fraction(c.shadow, state(step, i).r_m, sun_r, c.gravity.r_e_m);
        });
  });

  // Two threads over batches of satellites, each with its own models; checked bit for bit against `ref`.
  if (n >= kThreads) {
    r.free_threads = best_of(o.repeats, [&] {
      std::fill(other.begin(), other.end(), cs::EnvironmentSampleData{});
      return time_sample_threads_free(full, states, n, k, &other);
    });
    r.free_diff = count_differences(ref, other);
    r.lockstep_threads = best_of(o.repeats, [&] {
      std::fill(other.begin(), other.end(), cs::EnvironmentSampleData{});
      return time_sample_threads_lockstep(full, states, n, k, &other);
    });
    r.lockstep_diff = count_differences(ref, other);
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "environment_bench: %s\n", e.what());
    usage(stderr);
    return 1;
  }
  try {
    const std::string load_start = load_average();
    std::printf("environment_bench: load average %s (/proc/loadavg at the start), %u hardware threads\n",
                load_start.c_str(), std::thread::hardware_concurrency());
    const cs::EnvironmentConfig cheap_cfg = cheap_config(), full_cfg = full_config();
    const cs::IgrfCoefficients igrf_coeffs =
        cs::load_igrf_coefficients(full_cfg.data_dir + "/igrf/igrf14coeffs.txt");
    std::printf(
        "  orbits: circular, %.0f km, i = %.0f deg, Walker-like N/P/1; %d steps of %.0f s; best of %d "
        "passes; one thread unless said\n",
        kAltitudeM / 1e3, kInclinationDeg, o.steps, kStepS, o.repeats);
    std::printf("  cheap set: %s\n", cs::EnvironmentModels(cheap_cfg).description().c_str());
    std::printf("  full set:  %s; F10.7 = F81 = 125, Kp = 2\n",
                cs::EnvironmentModels(full_cfg).description().c_str());
    std::printf(
        "  DDS yardstick: %.0f us of wall per satellite-step (README.md Performance; docs/benchmark.md "
        "marginal costs 51-143 us)\n\n",
        kDdsWallPerSatelliteStepUs);

    std::vector<SizeResult> results;
    for (const int n : o.sizes) {
      std::fflush(stdout);
      results.push_back(measure(n, o, cheap_cfg, full_cfg, igrf_coeffs));
    }
    const int k = o.steps;

    std::printf("sample() for every satellite, one thread (the service's work):\n");
    std::printf("  %4s  %-5s %12s %11s %11s %11s %14s %9s %10s\n", "N", "set", "us/sat-step", "us/step",
                "p50 step", "p99 step", "sat-steps/s", "vs cheap", "env/DDS");
    for (const SizeResult& r : results) {
      for (const auto& [name, t] :
           {std::pair<const char*, const Timing*>{"cheap", &r.cheap}, {"full", &r.full}}) {
        const double us = per_sat_step_us(*t, r.n, k);
        std::printf("  %4d  %-5s %12.3f %11.1f %11.1f %11.1f %14.0f %8.2fx %9.1f%%\n", r.n, name, us,
                    per_step_us(*t, k), t->percentile(0.5), t->percentile(0.99), 1e6 / us,
                    t->total_s / r.cheap.total_s, 100 * us / kDdsWallPerSatelliteStepUs);
      }
    }

    std::printf("\nfull set by component, each timed alone (us per satellite-step):\n");
    std::printf("  %4s %10s %14s %12s %12s %12s %18s\n", "N", "sample()", "density_at", "IGRF-13", "sun_pos",
                "illum_frac", "rest of sample()");
    for (const SizeResult& r : results) {
      const double s = per_sat_step_us(r.full, r.n, k), d = per_sat_step_us(r.density, r.n, k),
                   f = per_sat_step_us(r.field, r.n, k), p = per_sat_step_us(r.sun, r.n, k),
                   i = per_sat_step_us(r.shadow, r.n, k);
      std::printf(
          "  %4d %10.3f %7.3f (%3.0f%%) %5.3f (%3.0f%%) %5.3f (%3.0f%%) %5.3f (%3.0f%%) %11.3f (%3.0f%%)\n",
          r.n, s, d, 100 * d / s, f, 100 * f / s, p, 100 * p / s, i, 100 * i / s, s - d - f - p - i,
          100 * (s - d - f - p - i) / s);
    }
    std::printf(
        "  (density_at = GOST with its own Sun direction and Earth rotation; IGRF-13 = IgrfField re-timed "
        "once per step + field_eci_T;\n   rest = the second geodetic altitude, weather_at, wind, the "
        "sample's copy)\n");

    bool identical = true;
    std::printf("\nfull set on %d threads (own EnvironmentModels each, batches of satellites):\n", kThreads);
    std::printf("  %4s %14s %14s %9s %14s %9s %9s  %s\n", "N", "1 thread us/st", "free us/step", "speed-up",
                "lockstep us/st", "speed-up", "p99 step", "bit-identical to 1 thread");
    for (const SizeResult& r : results) {
      if (r.n < kThreads) {
        std::printf("  %4d %14.1f %14s %9s %14s %9s %9s  n/a (one satellite: nothing to split)\n", r.n,
                    per_step_us(r.full, k), "-", "-", "-", "-", "-");
        continue;
      }
      const bool same = r.free_diff == 0 && r.lockstep_diff == 0;
      identical = identical && same;
      std::printf("  %4d %14.1f %14.1f %8.2fx %14.1f %8.2fx %9.1f  %s", r.n, per_step_us(r.full, k),
                  per_step_us(r.free_threads, k), r.full.total_s / r.free_threads.total_s,
                  per_step_us(r.lockstep_threads, k), r.full.total_s / r.lockstep_threads.total_s,
                  r.lockstep_threads.percentile(0.99), same ? "yes" : "NO");
      if (same) {
        std::printf(" (%zu samples, every field)\n", static_cast<std::size_t>(r.n) * k);
      } else {
        std::printf(" (%zu free, %zu lockstep samples of %zu differ)\n", r.free_diff, r.lockstep_diff,
                    static_cast<std::size_t>(r.n) * k);
      }
    }
    std::printf(
        "  (free: each thread runs all steps of its batch, no sync; lockstep: a hand-off and a join "
        "per step, as a parallel service would)\n");

    // Verdict on the largest N (the environment's share of a step does not shrink with N).
    const SizeResult& big = *std::max_element(
        results.begin(), results.end(), [](const SizeResult& a, const SizeResult& b) { return a.n < b.n; });
    const double x = per_sat_step_us(big.full, big.n, k), xc = per_sat_step_us(big.cheap, big.n, k);
    const bool bottleneck = x >= kDdsWallPerSatelliteStepUs;
    std::printf(
        "\nenvironment %s the bottleneck: %.2f us per satellite-step of %.0f us (full set, N = %d; "
        "ratio %.3f; %.3f against the lowest measured marginal %.0f us; cheap set %.2f us, ratio %.3f)\n",
        bottleneck ? "is" : "is not", x, kDdsWallPerSatelliteStepUs, big.n, x / kDdsWallPerSatelliteStepUs,
        x / kDdsWallPerSatelliteStepMinUs, kDdsWallPerSatelliteStepMinUs, xc,
        xc / kDdsWallPerSatelliteStepUs);
    std::printf(
        "  N = %d on one core: %.0f us per step full set (%.0f us cheap) vs ~%.0f us of distributed "
        "step (%d x %.0f us)\n",
        big.n, per_step_us(big.full, k), per_step_us(big.cheap, k), big.n * kDdsWallPerSatelliteStepUs, big.n,
        kDdsWallPerSatelliteStepUs);
    std::printf("environment_bench: load average %s at the end; threaded results %s\n",
                load_average().c_str(), identical ? "bit-identical" : "DIFFER");
    return identical ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "environment_bench: %s\n", e.what());
    return 1;
  }
}
