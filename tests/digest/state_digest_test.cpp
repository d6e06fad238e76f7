// Tests of the state digest: records vs hand-packed little-endian bytes, hex round trip, run-digest order.
#include "digest/state_digest.h"

#include <gtest/gtest.h>
#include <openssl/evp.h>

#include "digest/sha256_text.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cs {
namespace {

Digest32 sha256(const std::vector<std::uint8_t>& bytes) {
  Digest32 d{};
  unsigned int len = 0;
  EVP_Digest(bytes.data(), bytes.size(), d.data(), &len, EVP_sha256(), nullptr);
  EXPECT_EQ(len, 32u);
  return d;
}

void append_le(std::vector<std::uint8_t>* out, std::uint64_t bits) {
  for (int k = 0; k < 8; ++k) out->push_back(static_cast<std::uint8_t>((bits >> (8 * k)) & 0xff));
}

void append_f64(std::vector<std::uint8_t>* out, double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, 8);
  append_le(out, bits);
}

TEST(Sha256, KnownVectorsThroughTheReference) {
  const std::vector<std::uint8_t> abc = {'a', 'b', 'c'};
  EXPECT_EQ(to_hex(sha256(abc)), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(to_hex(sha256({})), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, KnownVectorsThroughTheLibraryHelper) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(StateDigest, EmptyDigestIsSha256OfNothing) {
  StateDigest d;
  EXPECT_EQ(to_hex(d.finish()), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_THROW(d.finish(), std::logic_error);
}

TEST(StateDigest, RecordsArePackedLittleEndian) {
  const double r[3] = {6711e3, -1.5, 1e-300}, v[3] = {7.7e3, -0.0, 3.25};
  const double q[4] = {0.5, -0.5, 0.5, -0.5}, w[3] = {0, 1.1e-3, -2e-9};
  std::vector<std::uint8_t> bytes;
  StateDigest d;
  for (std::uint64_t step = 0; step < 3; ++step) {
    const double t = 1.0 * step + 0.125;
    d.add(step, t, r, v, q, w);
    const std::size_t before = bytes.size();
    append_le(&bytes, step);
    append_f64(&bytes, t);
    for (double x : r) append_f64(&bytes, x);
    for (double x : v) append_f64(&bytes, x);
    for (double x : q) append_f64(&bytes, x);
    for (double x : w) append_f64(&bytes, x);
    // u64 + f64 + 3 + 3 + 4 + 3 f64 = 15 × 8 bytes. (state_digest.h says "112 bytes"; its own field list is
    // 120.)
    EXPECT_EQ(bytes.size() - before, 120u);
  }
  EXPECT_EQ(d.records(), 3u);
  EXPECT_EQ(d.finish(), sha256(bytes));
  // The first bytes are the step, least significant first: spot-check the byte order of a known value.
  std::vector<std::uint8_t> one;
  append_le(&one, 0x0102030405060708ull);
  EXPECT_EQ(one[0], 0x08);
  EXPECT_EQ(one[7], 0x01);
  std::vector<std::uint8_t> f;
  append_f64(&f, 1.0);  // 0x3FF0000000000000
  EXPECT_EQ(f[7], 0x3f);
  EXPECT_EQ(f[6], 0xf0);
  EXPECT_EQ(f[0], 0x00);
}

TEST(StateDigest, SensitiveToEveryBitAndMovable) {
  const double r[3] = {1, 2, 3}, v[3] = {4, 5, 6}, q[4] = {1, 0, 0, 0}, w[3] = {0, 0, 0};
  StateDigest a, b;
  a.add(7, 1.0, r, v, q, w);
  double r2[3] = {1, 2, 3};
  r2[2] = std::nextafter(3.0, 4.0);
  b.add(7, 1.0, r2, v, q, w);
  StateDigest moved(std::move(a));
  EXPECT_EQ(moved.records(), 1u);
  EXPECT_NE(moved.finish(), b.finish());
}

TEST(Hex, RoundTrip) {
  Digest32 d{};
  for (int k = 0; k < 32; ++k) d[k] = static_cast<std::uint8_t>(k * 37 + 5);
  const std::string h = to_hex(d);
  EXPECT_EQ(h.size(), 64u);
  Digest32 back{};
  ASSERT_TRUE(from_hex(h, &back));
  EXPECT_EQ(back, d);
  std::string upper = h;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  ASSERT_TRUE(from_hex(upper, &back));
  EXPECT_EQ(back, d);
  EXPECT_FALSE(from_hex(h.substr(1), &back));
  EXPECT_FALSE(from_hex(h + "0", &back));
  EXPECT_FALSE(from_hex(std::string(63, '0') + "g", &back));
  EXPECT_FALSE(from_hex(h, nullptr));
}

TEST(CombineSatelliteDigests, CanonicalOrderAndBytes) {
  Digest32 d1{}, d2{}, d3{};
  d1.fill(0x11);
  d2.fill(0x22);
  d3.fill(0x33);
  std::map<std::string, Digest32> a, b;
  a["sat2"] = d2;
  a["sat10"] = d3;
  a["Chief"] = d1;
  b["Chief"] = d1;
  b["sat10"] = d3;
  b["sat2"] = d2;
  EXPECT_EQ(combine_satellite_digests(a), combine_satellite_digests(b));
  // Ascending byte order: "Chief" (0x43) < "sat10" < "sat2" ('1' < '2').
  std::vector<std::uint8_t> bytes;
  for (const auto& [id, dg] :
       std::vector<std::pair<std::string, Digest32>>{{"Chief", d1}, {"sat10", d3}, {"sat2", d2}}) {
    bytes.insert(bytes.end(), id.begin(), id.end());
    bytes.push_back(0);
    bytes.insert(bytes.end(), dg.begin(), dg.end());
  }
  EXPECT_EQ(combine_satellite_digests(a), sha256(bytes));
  // Bytes ≥ 0x80 sort after ASCII (unsigned comparison).
  std::map<std::string, Digest32> c = {{"\xc3\xa9t", d1}, {"z", d2}};
  EXPECT_EQ(c.begin()->first, "z");
  EXPECT_EQ(to_hex(combine_satellite_digests({})),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

}  // namespace
}  // namespace cs
