#include "liotrack/eval/flat_metrics.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace liotrack {
namespace {

TEST(FlatMetrics, NamesAndJson) {
  MapCleaningResult m;
  m.static_total = 4;
  m.static_kept = 3;
  m.preservation_rate = 0.75;  // rejection_rate stays NaN (no dynamic points)
  FlatMetrics out;
  flatten(m, "map", out);
  ASSERT_GE(out.size(), 2u);
  EXPECT_EQ(out[0].name, "map.preservation_rate");
  EXPECT_DOUBLE_EQ(out[0].value, 0.75);
  const std::string json = to_json({out[0], out[1]});
  EXPECT_EQ(json, "{\"map.preservation_rate\": 0.75, \"map.rejection_rate\": null}");
  EXPECT_EQ(to_json({{"x", 0.1}, {"y", -std::numeric_limits<double>::infinity()}}), "{\"x\": 0.1, \"y\": null}");
  EXPECT_EQ(to_json({}), "{}");
}

TEST(FlatMetrics, MotNamesPerClass) {
  MotResult r;
  ClassMotResult c;
  c.cls = ObjectClass::Pedestrian;
  c.clear.mota = 0.5;
  c.trackeval.hota.hota = 0.25;
  r.classes.push_back(c);
  FlatMetrics out;
  flatten(r, "", out);
  bool mota = false;
  bool hota = false;
  for (const auto& v : out) {
    mota = mota || (v.name == "pedestrian.clear.mota" && v.value == 0.5);
    hota = hota || (v.name == "pedestrian.hota.hota" && v.value == 0.25);
  }
  EXPECT_TRUE(mota);
  EXPECT_TRUE(hota);
}

}  // namespace
}  // namespace liotrack
