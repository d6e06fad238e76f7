// The run's state digest: SHA-256 over every satellite's state at every step in a canonical byte format, so
// that determinism can be checked without any other tool.
//
// Canonical format. Per satellite, a SHA-256 over its records for steps 0..K in order, each record
//   u64 step | f64 t_s | f64 r_eci_m[3] | f64 v_eci_m_s[3] | f64 q_body_to_eci[w,x,y,z] | f64
//   omega_body_rad_s[3]
// all little-endian IEEE-754 (120 bytes). The run digest is the SHA-256 over, for each satellite in ascending
// byte order of its id, the id's bytes, one 0x00 byte and its 32-byte digest.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

namespace cs {

using Digest32 = std::array<std::uint8_t, 32>;

class StateDigest {
 public:
  StateDigest();
  ~StateDigest();
  StateDigest(StateDigest&&) noexcept;
  StateDigest& operator=(StateDigest&&) noexcept;

  void add(std::uint64_t step, double t_s, const double r[3], const double v[3], const double q_wxyz[4],
           const double omega[3]);
  Digest32 finish();  // once
  std::uint64_t records() const { return records_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t records_ = 0;
};

std::string to_hex(const Digest32& d);
bool from_hex(const std::string& hex, Digest32* out);
// Run digest from per-satellite digests (the map orders ids by bytes).
Digest32 combine_satellite_digests(const std::map<std::string, Digest32>& per_satellite);

}  // namespace cs
