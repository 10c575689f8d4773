#include "liotrack/eval/error_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace liotrack {
namespace {

TEST(ErrorStats, HandComputedEvenCount) {
  const std::vector<double> e = {4.0, 1.0, 3.0, 2.0};
  const ErrorStats s = compute_error_stats(e);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);           // (2 + 3) / 2
  EXPECT_DOUBLE_EQ(s.sse, 30.0);             // 1 + 4 + 9 + 16
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));  // sqrt(30 / 4)
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // (2.25 + 0.25 + 0.25 + 2.25) / 4, ddof = 0
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(ErrorStats, HandComputedOddCount) {
  const std::vector<double> e = {0.5, 10.0, 0.0};
  const ErrorStats s = compute_error_stats(e);
  EXPECT_DOUBLE_EQ(s.median, 0.5);
  EXPECT_DOUBLE_EQ(s.mean, 3.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt((9.0 + 42.25 + 12.25) / 3.0));
}

TEST(ErrorStats, EmptyHasNoValue) {
  const ErrorStats s = compute_error_stats({});
  EXPECT_TRUE(s.empty());
  EXPECT_TRUE(std::isnan(s.rmse));
  EXPECT_TRUE(std::isnan(s.median));
}

TEST(ErrorStats, NonFiniteThrows) {
  const std::vector<double> e = {1.0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_THROW((void)compute_error_stats(e), std::invalid_argument);
  const std::vector<double> f = {std::numeric_limits<double>::infinity()};
  EXPECT_THROW((void)compute_error_stats(f), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
