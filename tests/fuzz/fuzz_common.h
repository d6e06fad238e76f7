// Shared by the fuzz tests (tests/fuzz/*_test.cpp): the seed and case-count policy, a small portable RNG, a
// per-test temporary folder, and a guard that reports the seed, case and input of a case that crashes or
// hangs before the process dies.
//
// Policy (see the top of scenario_fuzz_test.cpp):
//   CS_FUZZ_SEED=S   base seed (decimal or 0x-hex); default kDefaultSeed, so CI runs are reproducible.
//                    "random" picks one from std::random_device (printed, so a failure can be replayed).
//   CS_FUZZ_CASES=N  cases of every fuzz test (default: the test's own, ~10 000 over all of them).
//   CS_FUZZ_CASE=I   run case I only (each case has its own seed derived from S, the test and I).
#pragma once
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace cs::fuzz {

inline constexpr std::uint64_t kDefaultSeed = 0x5eed2025;
// A case that takes more CPU time than this fails (and is reported). CPU time of the thread, not wall time,
// so that a loaded CI machine does not fail cases; a case blocked without using CPU is caught by the guard,
// which aborts a case still running after kHangLimitS of wall time.
inline constexpr double kCaseLimitS = 2.0;
inline constexpr int kHangLimitS = 20;

inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

inline std::optional<std::uint64_t> env_number(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  const unsigned long long x = std::strtoull(text, &end, 0);
  if (end == text || *end != '\0') {
    ADD_FAILURE() << name << "=" << text << " is not a number";
    return std::nullopt;
  }
  return x;
}

inline std::uint64_t base_seed() {
  const char* text = std::getenv("CS_FUZZ_SEED");
  if (text != nullptr && std::string(text) == "random") {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  }
  return env_number("CS_FUZZ_SEED").value_or(kDefaultSeed);
}

inline std::uint64_t case_count(std::uint64_t default_cases) {
  return env_number("CS_FUZZ_CASES").value_or(default_cases);
}

inline std::optional<std::uint64_t> only_case() { return env_number("CS_FUZZ_CASE"); }

// splitmix64: tiny, fast and the same on every platform (std distributions are not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
  bool chance(double p) { return unit() < p; }
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[below(v.size())];
  }

 private:
  std::uint64_t state_;
};

// The seed of case `index` of the test with this salt: independent of the other cases, so one can be rerun.
inline std::uint64_t case_seed(std::uint64_t base, std::uint64_t salt, std::uint64_t index) {
  Rng r(base ^ (salt * 0x9e3779b97f4a7c15ULL));
  r.next();
  return r.next() ^ (index * 0xd1b54a32d192ed03ULL);
}

// The indices to run: 0..count-1, or the one of CS_FUZZ_CASE.
inline std::vector<std::uint64_t> case_indices(std::uint64_t default_cases) {
  if (const auto one = only_case()) return {*one};
  std::vector<std::uint64_t> out(case_count(default_cases));
  for (std::uint64_t i = 0; i < out.size(); ++i) out[i] = i;
  return out;
}

// A fresh folder for one test's inputs; kept when a case failed (it holds the reproducer), else removed.
class TempDir {
 public:
  explicit TempDir(const std::string& name) {
    path_ =
        std::filesystem::path(::testing::TempDir()) / ("cs-fuzz-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    if (!keep_) {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
    }
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  void keep() { keep_ = true; }

 private:
  std::filesystem::path path_;
  bool keep_ = false;
};

inline void write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Says which case was running when the process gets a fatal signal or a case runs for kHangLimitS: the
// message (seed, case, where its input is) is formatted before the case starts and written from the signal
// handler / watchdog with write(2) only.
class CaseGuard {
 public:
  CaseGuard() {
    for (const int sig : kSignals) previous_[index_of(sig)] = std::signal(sig, &CaseGuard::on_signal);
    watchdog_ = std::thread([this] {
      while (!stop_.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const std::int64_t started = started_ns().load();
        if (started != 0 && now_ns() - started > std::int64_t{kHangLimitS} * 1000000000) {
          report("HANG (no answer for " + std::to_string(kHangLimitS) + " s)");
          std::_Exit(3);
        }
      }
    });
  }
  ~CaseGuard() {
    stop_.store(true);
    watchdog_.join();
    end_case();
    for (const int sig : kSignals) std::signal(sig, previous_[index_of(sig)]);
  }
  CaseGuard(const CaseGuard&) = delete;
  CaseGuard& operator=(const CaseGuard&) = delete;

  void begin_case(const std::string& note) {
    std::snprintf(note_buffer(), kNoteSize, "%s\n", note.c_str());
    started_ns().store(now_ns());
  }
  void end_case() { started_ns().store(0); }

 private:
  static constexpr int kSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
  static constexpr std::size_t kNoteSize = 2048;
  static std::size_t index_of(int sig) {
    for (std::size_t i = 0; i < std::size(kSignals); ++i)
      if (kSignals[i] == sig) return i;
    return 0;
  }
  static char* note_buffer() {
    static char buffer[kNoteSize] = "";
    return buffer;
  }
  static std::atomic<std::int64_t>& started_ns() {
    static std::atomic<std::int64_t> t{0};
    return t;
  }
  static std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  static void write_all(const char* s) {
    std::size_t n = std::strlen(s);
    while (n > 0) {
      const ssize_t w = ::write(2, s, n);
      if (w <= 0) return;
      s += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  static void report(const std::string& what) {
    write_all(("\n*** fuzz case failed: " + what + "\n").c_str());
    write_all(note_buffer());
  }
  static void on_signal(int sig) {
    if (started_ns().load() != 0) {
      write_all("\n*** fuzz case failed: fatal signal ");
      write_all(strsignal(sig));
      write_all("\n");
      write_all(note_buffer());
    }
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }

  using Handler = void (*)(int);
  Handler previous_[std::size(kSignals)] = {};
  std::atomic<bool> stop_{false};
  std::thread watchdog_;
};

}  // namespace cs::fuzz
