// Timing log, its summary and the quantile, against hand-computed values; the number format.
#include "liotrack/report/timing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "liotrack/report/process_stats.hpp"
#include "liotrack/report/report_writer.hpp"

namespace liotrack::report {
namespace {

TEST(Quantile, LinearInterpolationLikeNumpy) {
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};  // sorted 1 2 3 4
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 2.5);       // rank 1.5
  EXPECT_DOUBLE_EQ(quantile(v, 0.95), 3.85);     // rank 2.85: 3 + 0.85
  EXPECT_DOUBLE_EQ(quantile(std::vector<double>{7.0}, 0.95), 7.0);
  // numpy.percentile(range(1, 21), 95) = 19.05
  std::vector<double> r;
  for (int i = 1; i <= 20; ++i) r.push_back(i);
  EXPECT_NEAR(quantile(r, 0.95), 19.05, 1e-12);
}

TEST(Quantile, BadInputThrows) {
  EXPECT_THROW((void)quantile(std::vector<double>{}, 0.5), std::invalid_argument);
  EXPECT_THROW((void)quantile(std::vector<double>{1.0}, 1.5), std::invalid_argument);
  EXPECT_THROW((void)quantile(std::vector<double>{1.0}, std::nan("")), std::invalid_argument);
  EXPECT_THROW((void)quantile(std::vector<double>{1.0, std::numeric_limits<double>::infinity()}, 0.5),
               std::invalid_argument);
}

TEST(TimingLog, StagesFramesAndSums) {
  TimingLog log;
  log.add(0, "a", 0.010);
  log.add(0, "b", 0.002);
  log.add(0, "a", 0.005);  // timed twice in frame 0: summed
  log.add(2, "c", 0.100);  // frame 1 has nothing, stage c only in frame 2
  log.add(2, "a", 0.020);
  ASSERT_EQ(log.frames(), 3u);
  EXPECT_EQ(log.stages(), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_DOUBLE_EQ(log.seconds(0, 0), 0.015);
  EXPECT_TRUE(std::isnan(log.seconds(1, 0)));
  EXPECT_TRUE(std::isnan(log.seconds(0, 2)));
  EXPECT_DOUBLE_EQ(log.seconds(2, 2), 0.100);
  EXPECT_DOUBLE_EQ(log.frame_total(0), 0.017);
  EXPECT_DOUBLE_EQ(log.frame_total(1), 0.0);
  EXPECT_DOUBLE_EQ(log.frame_total(2), 0.120);
  EXPECT_THROW((void)log.seconds(3, 0), std::out_of_range);

  const TimingSummary s = summarize(log);
  ASSERT_EQ(s.stages.size(), 3u);
  EXPECT_EQ(s.stages[0].count, 2u);  // a: 0.015, 0.020
  EXPECT_DOUBLE_EQ(s.stages[0].median, 0.0175);
  EXPECT_DOUBLE_EQ(s.stages[0].p95, 0.015 + 0.95 * 0.005);
  EXPECT_DOUBLE_EQ(s.stages[0].max, 0.020);
  EXPECT_DOUBLE_EQ(s.stages[0].total, 0.035);
  EXPECT_EQ(s.stages[1].count, 1u);
  EXPECT_DOUBLE_EQ(s.stages[1].mean, 0.002);
  EXPECT_EQ(s.per_frame.name, "total");
  EXPECT_EQ(s.per_frame.count, 3u);  // totals 0.017, 0, 0.120
  EXPECT_DOUBLE_EQ(s.per_frame.median, 0.017);
  EXPECT_NEAR(s.per_frame.mean, 0.137 / 3.0, 1e-15);
}

TEST(TimingLog, BadTimesThrow) {
  TimingLog log;
  EXPECT_THROW(log.add(0, "", 0.1), std::invalid_argument);
  EXPECT_THROW(log.add(0, "a", -0.1), std::invalid_argument);
  EXPECT_THROW(log.add(0, "a", std::nan("")), std::invalid_argument);
  EXPECT_THROW(log.add(0, "a", std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_TRUE(log.empty());
}

TEST(FormatNumber, Rules) {
  EXPECT_EQ(format_number(std::nan("")), "n/a");
  EXPECT_EQ(format_number(-std::numeric_limits<double>::infinity()), "n/a");
  EXPECT_EQ(format_number(0.0), "0");
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(123456789.0), "123456789");
  EXPECT_EQ(format_number(-42.0), "-42");
  EXPECT_EQ(format_number(12345.678), "12345.7");
  EXPECT_EQ(format_number(3.14159265), "3.142");
  EXPECT_EQ(format_number(0.012345), "0.01235");  // %.4g rounds half to even on the binary value
  EXPECT_EQ(format_number(0.5), "0.5");
  EXPECT_EQ(format_number(0.00012345), "0.0001234");
  EXPECT_EQ(format_number(1.5e-7), "1.500e-07");
}

TEST(ProcessStats, PeakMemoryIsPlausible) {
  const auto bytes = peak_memory_bytes();
  ASSERT_TRUE(bytes.has_value());
  // A running gtest binary holds at least 1 MiB resident, and this machine has 24 GiB.
  EXPECT_GT(*bytes, 1u << 20);
  EXPECT_LT(*bytes, std::size_t{24} << 30);
  std::vector<char> big(64u << 20, 1);  // touch 64 MiB: the peak must grow past it
  volatile char sink = big[big.size() / 2];
  (void)sink;
  EXPECT_GE(*peak_memory_bytes(), std::size_t{64} << 20);
}

}  // namespace
}  // namespace liotrack::report
