#pragma once
// Brute-force overlap check of a world's road users for the sim tests, at times between the
// builder's own 0.02 s samples: no two active footprints overlap by more than 0.1 m (the
// builder keeps 0.3 m between them at its samples). Corner containment both ways, boxes made
// tall so that only the footprints count (overlaps of boxes of very different sizes may show
// only one way).

#include <gtest/gtest.h>

#include <vector>

#include "liotrack/sim/world_builder.hpp"

namespace liotrack::testing {

/// Checks t = t0, t0 + step, ... <= t1.
inline void expect_no_overlaps(const World& w, double t0, double t1, double step) {
  for (double t = t0; t <= t1; t += step) {
    std::vector<Box3> boxes;
    for (const auto& a : w.actors) {
      const ActorState s = a.state(t, w.scene);
      if (s.active) boxes.push_back(a.box(s));
    }
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      for (std::size_t j = 0; j < boxes.size(); ++j) {
        if (j == i || (boxes[i].center - boxes[j].center).norm() > 40.0) continue;
        Box3 tall = boxes[j];
        tall.size.z() = 100.0;
        for (const auto& c : boxes[i].corners()) {
          ASSERT_FALSE(tall.contains(c, -0.1)) << "t " << t << " boxes " << i << " " << j;
        }
      }
    }
  }
}

}  // namespace liotrack::testing
