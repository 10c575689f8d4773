// KITTI timestamps.txt: parsing against a hand-computed Unix time, bad input, monotonicity.

#include <gtest/gtest.h>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/timestamps.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

TEST(KittiTime, ParsesToUnixSecondsByHand) {
  // 1970-01-01 .. 2011-01-01: 41 years with 10 leap days (1972 .. 2008) = 14975 days; then
  // Jan..Aug 2011 = 243 days and 25 more to Sep 26: day 15243. 15243 * 86400 = 1316995200 s,
  // plus 13:02:25 = 46945 s: 1317042145 s.
  const KittiTime t = parse_kitti_time("2011-09-26 13:02:25.964389445");
  EXPECT_EQ(t.seconds, 1317042145);
  EXPECT_EQ(t.nanoseconds, 964389445);
  EXPECT_NEAR(t.to_seconds(), 1317042145.964389445, 1e-6);
  EXPECT_EQ(parse_kitti_time("1970-01-01 00:00:00").seconds, 0);
  EXPECT_EQ(parse_kitti_time("2000-03-01 00:00:00.5").seconds, 951868800);  // after a century leap day
  EXPECT_EQ(parse_kitti_time("2000-03-01 00:00:00.5").nanoseconds, 500000000);
  EXPECT_EQ(format_kitti_time(t), "2011-09-26 13:02:25.964389445");
}

TEST(KittiTime, DifferencesAreExactToTheNanosecond) {
  const KittiTime a = parse_kitti_time("2011-09-26 13:02:59.999999999");
  const KittiTime b = parse_kitti_time("2011-09-26 13:03:00.000000001");
  EXPECT_NEAR(b.seconds_since(a), 2e-9, 1e-15);
  EXPECT_LT(a, b);
}

TEST(KittiTime, MalformedStamps) {
  for (const char* bad : {"2011-09-26", "2011-13-01 00:00:00", "2011-02-29 00:00:00", "2011-09-26T13:02:25",
                          "2011-09-26 25:00:00", "2011-09-26 13:02:25.", "2011-09-26 13:02:25.1234567890",
                          "2011-09-26 13:02:2x.1", "yesterday"}) {
    EXPECT_THROW((void)parse_kitti_time(bad), std::invalid_argument) << bad;
  }
  EXPECT_NO_THROW((void)parse_kitti_time("2012-02-29 00:00:00"));
}

TEST(KittiTimestamps, FileReadAndBadLines) {
  const auto dir = testing::temp_dir();
  const auto ok = testing::write_file(dir / "t.txt", "2011-09-26 13:02:25.964389445\n\n2011-09-26 13:02:26.064\n");
  const auto stamps = read_kitti_timestamps(ok);
  ASSERT_EQ(stamps.size(), 2u);
  const auto rel = relative_seconds(stamps);
  EXPECT_EQ(rel[0], 0.0);
  EXPECT_NEAR(rel[1], 0.099610555, 1e-12);
  write_kitti_timestamps(dir / "w.txt", stamps);
  EXPECT_EQ(read_kitti_timestamps(dir / "w.txt"), stamps);

  const auto bad = testing::write_file(dir / "b.txt", "2011-09-26 13:02:25.9\n2011-09-26 13:02:x5.9\n");
  try {
    (void)read_kitti_timestamps(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(e.reason().find("field 'timestamp'"), std::string::npos) << e.what();
  }
  const auto back = testing::write_file(dir / "n.txt", "2011-09-26 13:02:25.9\n2011-09-26 13:02:26.0\n"
                                                       "2011-09-26 13:02:26.0\n");
  try {
    (void)read_kitti_timestamps(back);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_NE(e.reason().find("non-monotonic"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)read_kitti_timestamps(dir / "none.txt"), InputError);
}

}  // namespace
}  // namespace liotrack
