// Calendar epochs and Earth rotation: ISO-8601 UTC parsing, Julian dates, GMST (IAU 1982) — MODELS.md §1.
// UT1 = UTC and TT = UTC + 69.184 s are assumed (documented approximation; sub-second effects are ignored).
#pragma once
#include <optional>
#include <string>

namespace cs {

// "2012-01-01T00:00:00Z" (also without 'Z', with fractional seconds, or a plain date "2012-01-01").
std::optional<double> parse_iso8601_utc_to_jd(const std::string& text);

// Julian date of a calendar date/time in UTC.
double julian_date(int year, int month, int day, int hour, int minute, double second);

// Greenwich mean sidereal time (rad, in [0, 2π)) at a UT1 Julian date.
double gmst_rad(double jd_ut1);

}  // namespace cs
