// Tests of the space-weather inputs of GOST R 25645.166-2004: Table A.1 (Kp -> Ap), the F81 weights of
// data/gost_atmosphere/README.md, constant indices, a daily table written here, and the table's errors.
#include "models/space_weather.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "math/time_scales.h"

namespace cs {
namespace {

const std::string kDataDir = std::string(CS_SOURCE_DIR) + "/common/models/data/gost_atmosphere";
const KpApTable& kp_ap() {
  static const KpApTable t = KpApTable::load(kDataDir + "/tableA1_Kp_to_Ap.csv");
  return t;
}

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string table_error(const std::string& text) {
  const std::string path = temp_file("bad_sw.csv", text);
  try {
    SpaceWeather::load_table(path, kp_ap());
  } catch (const std::runtime_error& e) {
    std::filesystem::remove(path);
    const std::string msg = e.what();
    return msg.substr(msg.find("bad_sw.csv"));  // from the file name on
  }
  std::filesystem::remove(path);
  return "";
}

TEST(SpaceWeather, KpToApTableA1) {
  // The standard Kp/ap equivalence (Bartels), independent of the shipped file.
  const double ap[28] = {0,  2,  3,  4,  5,  6,  7,   9,   12,  15,  18,  22,  27,  32,
                         39, 48, 56, 67, 80, 94, 111, 132, 154, 179, 207, 236, 300, 400};
  ASSERT_EQ(kp_ap().kp_values().size(), 28u);
  for (int k = 0; k < 28; ++k) {
    EXPECT_NEAR(kp_ap().kp_values()[k], k / 3.0, 1e-6);
    EXPECT_NEAR(kp_ap().ap(k / 3.0), ap[k], 1e-4) << "Kp = " << k << "/3";
  }
  EXPECT_NEAR(kp_ap().ap(2.5), (9 + 12) / 2.0, 1e-4);  // between 2+ and 3-: linear
  EXPECT_EQ(kp_ap().ap(9.0), 400);
  EXPECT_THROW(kp_ap().ap(-0.1), std::invalid_argument);
  EXPECT_THROW(kp_ap().ap(9.1), std::invalid_argument);
}

TEST(SpaceWeather, F81Weights) {
  std::array<double, 81> f{};
  f.fill(125);
  EXPECT_NEAR(f81_weighted_mean_sfu(f), 125, 1e-12);
  // Ramp F = 100 + i, i = −80..0: Σ W = 60.75, Σ W i = −2153.25, so F81 = 100 − 319/9.
  for (int i = -80; i <= 0; ++i) f[i + 80] = 100 + i;
  EXPECT_NEAR(f81_weighted_mean_sfu(f), 100 - 319.0 / 9.0, 1e-12);
  // One day alone: its weight over Σ W; the current day weighs 1, the oldest 0.5.
  f.fill(0);
  f[80] = 60.75;
  EXPECT_NEAR(f81_weighted_mean_sfu(f), 1.0, 1e-12);
  f.fill(0);
  f[0] = 60.75;
  EXPECT_NEAR(f81_weighted_mean_sfu(f), 0.5, 1e-12);
}

TEST(SpaceWeather, ConstantValues) {
  const SpaceWeather w = SpaceWeather::constant(130, 125, 2, -1, kp_ap());
  EXPECT_TRUE(w.is_constant());
  for (double jd : {2451545.0, 2455927.5, 2460000.3}) {
    const SpaceWeatherSample s = w.at(jd);
    EXPECT_EQ(s.f107_sfu, 130);
    EXPECT_EQ(s.f81_sfu, 125);
    EXPECT_EQ(s.kp_daily, 2);
    EXPECT_EQ(s.kp_3h, 2);  // < 0: same as the daily mean
    EXPECT_NEAR(s.ap_daily, 7, 1e-9);
    EXPECT_NEAR(s.ap_3h, 7, 1e-9);
  }
  EXPECT_EQ(SpaceWeather::constant(130, 125, 2, 4, kp_ap()).at(0).ap_3h, 27);
  EXPECT_THROW(SpaceWeather::constant(0, 125, 2, 2, kp_ap()), std::invalid_argument);
  EXPECT_THROW(SpaceWeather::constant(130, -1, 2, 2, kp_ap()), std::invalid_argument);
  EXPECT_THROW(SpaceWeather::constant(130, 125, 9.5, 2, kp_ap()), std::invalid_argument);
}

// 100 days from 2011-10-01 with F10.7 = 100 + day, Kp = 1 + (day % 5) / 3; 3-hour Kp on the last day only,
// F81 given on the last day only.
std::string daily_table() {
  std::string text =
      "# a test table\ndate,f107_sfu,kp_daily,f81_sfu,kp3h_00,kp3h_03,kp3h_06,kp3h_09,kp3h_12,"
      "kp3h_15,kp3h_18,kp3h_21\n";
  const double jd0 = julian_date(2011, 10, 1, 0, 0, 0);
  for (int d = 0; d < 100; ++d) {
    const CalendarDate c = calendar_from_jd(jd0 + d);
    char buf[200];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02d,%d,%.4f", c.year, c.month, c.day, 100 + d,
                  1 + (d % 5) / 3.0);
    text += buf;
    text += d == 99 ? ",150.5,0,0.333333,1,2,3,4,5,9\n" : ",,,,,,,,,\n";
    if (d == 50) text += "\n# a comment inside\n";
  }
  return text;
}

TEST(SpaceWeather, DailyTable) {
  const std::string path = temp_file("sw_table.csv", daily_table());
  const SpaceWeather w = SpaceWeather::load_table(path, kp_ap());
  std::filesystem::remove(path);
  ASSERT_EQ(w.days().size(), 100u);
  const double jd0 = julian_date(2011, 10, 1, 0, 0, 0);
  // Day 85 at 13:30 UTC: F10.7 = 185, Kp = 1 + 0/3, no 3-hour Kp -> the daily mean; F81 from days 5..85.
  const SpaceWeatherSample s = w.at(jd0 + 85 + 13.5 / 24);
  std::array<double, 81> f{};
  for (int j = 0; j < 81; ++j) f[j] = 100 + 5 + j;
  EXPECT_EQ(s.f107_sfu, 185);
  EXPECT_NEAR(s.f81_sfu, f81_weighted_mean_sfu(f), 1e-12);
  EXPECT_NEAR(s.f81_sfu, 185 - 319.0 / 9.0, 1e-9);
  EXPECT_NEAR(s.kp_daily, 1.0, 1e-12);
  EXPECT_EQ(s.kp_3h, s.kp_daily);
  EXPECT_NEAR(s.ap_daily, 4, 1e-9);
  // The last day: F81 given, 3-hour Kp from its slot (04:30 -> 03-06 UT, 23:59 -> 21-24 UT).
  const SpaceWeatherSample e = w.at(jd0 + 99 + 4.5 / 24);
  EXPECT_EQ(e.f81_sfu, 150.5);
  EXPECT_NEAR(e.kp_3h, 0.333333, 1e-12);
  EXPECT_NEAR(e.ap_3h, 2, 1e-4);
  EXPECT_EQ(w.at(jd0 + 99 + 23.99 / 24).kp_3h, 9);
  EXPECT_EQ(w.at(jd0 + 99).kp_3h, 0);
  // Midnight belongs to the new day.
  EXPECT_EQ(w.at(jd0 + 90).f107_sfu, 190);
  EXPECT_EQ(w.at(jd0 + 90 - 1e-6).f107_sfu, 189);
  // Outside the table, or without the 80 previous days: clear errors.
  EXPECT_THROW(w.at(jd0 - 0.01), std::out_of_range);
  EXPECT_THROW(w.at(jd0 + 100), std::out_of_range);
  try {
    w.at(jd0 + 79.5);
    ADD_FAILURE() << "no error for a day without 80 previous rows";
  } catch (const std::out_of_range& err) {
    EXPECT_NE(std::string(err.what()).find("80 previous days"), std::string::npos) << err.what();
  }
  EXPECT_NO_THROW(w.at(jd0 + 80));
}

TEST(SpaceWeather, MinimalTableWithGivenF81) {
  const std::string path =
      temp_file("sw_min.csv", "kp_daily,date,f107_sfu,f81_sfu\n2,2012-01-01,125,125\n3,2012-01-02,130,126\n");
  const SpaceWeather w = SpaceWeather::load_table(path, kp_ap());
  std::filesystem::remove(path);
  const SpaceWeatherSample s = w.at(julian_date(2012, 1, 2, 12, 0, 0));
  EXPECT_EQ(s.f107_sfu, 130);
  EXPECT_EQ(s.f81_sfu, 126);
  EXPECT_EQ(s.kp_daily, 3);
  EXPECT_EQ(s.kp_3h, 3);
  EXPECT_NEAR(s.ap_daily, 15, 1e-9);
}

TEST(SpaceWeather, TableErrorsNameFileAndLine) {
  const std::string h = "date,f107_sfu,kp_daily\n";
  EXPECT_EQ(table_error(h + "2012-01-01,125,2\n2012-01-02,12x,2\n"),
            "bad_sw.csv:3: column 'f107_sfu': '12x' is not a number");
  EXPECT_EQ(table_error(h + "2012-01-01,125,2\n2012-01-03,125,2\n"),
            "bad_sw.csv:3: date 2012-01-03 does not follow the previous row's day (one row per day)");
  EXPECT_EQ(table_error(h + "2012-01-01,125\n"), "bad_sw.csv:2: expected 3 fields, found 2");
  EXPECT_EQ(table_error(h + "2012-02-30,125,2\n"), "bad_sw.csv:2: date '2012-02-30' is not YYYY-MM-DD");
  EXPECT_EQ(table_error(h + "2012-01-01,125,9.5\n"), "bad_sw.csv:2: kp_daily outside [0, 9]");
  EXPECT_EQ(table_error(h + "2012-01-01,-3,2\n"), "bad_sw.csv:2: f107_sfu must be > 0");
  EXPECT_EQ(table_error("# c\ndate,f107_sfu,kp\n"), "bad_sw.csv:2: unknown column 'kp'");
  EXPECT_EQ(table_error("date,f107_sfu\n"), "bad_sw.csv:1: the header lacks the column 'kp_daily'");
  EXPECT_EQ(table_error("date,f107_sfu,kp_daily,kp3h_00\n"),
            "bad_sw.csv:1: give all eight kp3h_00..kp3h_21 columns or none");
  EXPECT_EQ(table_error(h), "bad_sw.csv:1: no data rows");
  EXPECT_EQ(table_error(h + "2012-01-01,125,2,\n"), "bad_sw.csv:2: expected 3 fields, found 4");
  try {
    SpaceWeather::load_table("/nonexistent/sw.csv", kp_ap());
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/sw.csv: cannot open the space-weather table");
  }
  EXPECT_THROW(KpApTable::load("/nonexistent/ap.csv"), std::runtime_error);
  const std::string bad_ap =
      temp_file("bad_ap.csv", "Kp_label,Kp_value,Ap\n0o,0,0\n0+,0.333333,2\n1-,0.2,3\n");
  try {
    KpApTable::load(bad_ap);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_ap.csv:4: Kp and Ap must increase"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(bad_ap);
}

}  // namespace
}  // namespace cs
