#include "liotrack/io/timestamps.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "liotrack/core/errors.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace {

// Days from 1970-01-01 to the civil date y-m-d (proleptic Gregorian calendar), the classic
// era/year-of-era computation (400-year cycles of 146097 days).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);                    // [0, 399]
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;    // [0, 365]
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;              // [0, 146096]
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

bool leap(std::int64_t y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

unsigned days_in_month(std::int64_t y, unsigned m) {
  static constexpr unsigned kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && leap(y) ? 29 : kDays[m - 1];
}

// Reads exactly `digits` decimal digits at s[pos].
int read_digits(std::string_view s, std::size_t pos, std::size_t digits, const char* what) {
  if (pos + digits > s.size()) throw std::invalid_argument(std::string("too short: no ") + what);
  int v = 0;
  for (std::size_t i = pos; i < pos + digits; ++i) {
    if (s[i] < '0' || s[i] > '9') throw std::invalid_argument(std::string("non-digit in ") + what);
    v = v * 10 + (s[i] - '0');
  }
  return v;
}

void expect(std::string_view s, std::size_t pos, char c) {
  if (pos >= s.size() || s[pos] != c) {
    throw std::invalid_argument(std::string("expected '") + c + "' at character " + std::to_string(pos + 1));
  }
}

}  // namespace

KittiTime parse_kitti_time(std::string_view text) {
  const std::string_view s = io_detail::trim(text);
  // YYYY-MM-DD hh:mm:ss[.f...]
  const int year = read_digits(s, 0, 4, "year");
  expect(s, 4, '-');
  const int month = read_digits(s, 5, 2, "month");
  expect(s, 7, '-');
  const int day = read_digits(s, 8, 2, "day");
  expect(s, 10, ' ');
  const int hour = read_digits(s, 11, 2, "hour");
  expect(s, 13, ':');
  const int minute = read_digits(s, 14, 2, "minute");
  expect(s, 16, ':');
  const int second = read_digits(s, 17, 2, "second");
  if (month < 1 || month > 12) throw std::invalid_argument("month out of range");
  if (day < 1 || static_cast<unsigned>(day) > days_in_month(year, static_cast<unsigned>(month))) {
    throw std::invalid_argument("day out of range");
  }
  if (hour > 23 || minute > 59 || second > 60) throw std::invalid_argument("time of day out of range");
  std::int32_t ns = 0;
  if (s.size() > 19) {
    expect(s, 19, '.');
    const std::size_t digits = s.size() - 20;
    if (digits == 0 || digits > 9) throw std::invalid_argument("fraction must have 1 to 9 digits");
    ns = read_digits(s, 20, digits, "fraction");
    for (std::size_t i = digits; i < 9; ++i) ns *= 10;
  }
  KittiTime t;
  t.seconds = days_from_civil(year, static_cast<unsigned>(month), static_cast<unsigned>(day)) * 86400 +
              hour * 3600 + minute * 60 + second;
  t.nanoseconds = ns;
  return t;
}

std::vector<KittiTime> read_kitti_timestamps(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  const auto lines = io_detail::split_lines(text);
  std::vector<KittiTime> stamps;
  stamps.reserve(lines.size());
  for (std::size_t li = 0; li < lines.size(); ++li) {
    if (io_detail::trim(lines[li]).empty()) continue;
    KittiTime t;
    try {
      t = parse_kitti_time(lines[li]);
    } catch (const std::invalid_argument& e) {
      throw InputError(p, li + 1, "field 'timestamp': '" + std::string(io_detail::trim(lines[li])) +
                                      "' is not YYYY-MM-DD hh:mm:ss.fffffffff (" + e.what() + ")");
    }
    if (!stamps.empty() && !(t > stamps.back())) {
      throw InputError(p, li + 1, "field 'timestamp': " + format_kitti_time(t) + " is not after the previous stamp " +
                                      format_kitti_time(stamps.back()) + " (non-monotonic time)");
    }
    stamps.push_back(t);
  }
  return stamps;
}

std::vector<double> relative_seconds(const std::vector<KittiTime>& stamps) {
  std::vector<double> out;
  out.reserve(stamps.size());
  for (const KittiTime& t : stamps) out.push_back(t.seconds_since(stamps.front()));
  return out;
}

std::string format_kitti_time(const KittiTime& t) {
  // Civil date from days since 1970 (inverse of days_from_civil).
  std::int64_t days = t.seconds >= 0 ? t.seconds / 86400 : (t.seconds - 86399) / 86400;
  std::int64_t sod = t.seconds - days * 86400;
  days += 719468;
  const std::int64_t era = (days >= 0 ? days : days - 146096) / 146097;
  const auto doe = static_cast<unsigned>(days - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  const std::int64_t y = static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2 ? 1 : 0);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04lld-%02u-%02u %02lld:%02lld:%02lld.%09d", static_cast<long long>(y), m, d,
                static_cast<long long>(sod / 3600), static_cast<long long>(sod / 60 % 60),
                static_cast<long long>(sod % 60), static_cast<int>(t.nanoseconds));
  return buf;
}

void write_kitti_timestamps(const std::filesystem::path& path, const std::vector<KittiTime>& stamps) {
  std::string out;
  for (const KittiTime& t : stamps) out += format_kitti_time(t) + '\n';
  io_detail::write_file(path, out);
}

}  // namespace liotrack
