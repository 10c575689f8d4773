// Per-call cost of the box similarities that trackers evaluate O(tracks x detections) times a
// frame: NDD (closed form, matrix form, residual), IoU and GIoU. Two sets of 1024 box pairs:
// "near" (centres within 1.5 m, most overlap: the clipping path) and "scene" (centres spread
// over 80 m, as a track against all detections of a frame: mostly the early-out path).
//
//   ninja -C build-geo -j2 geometry_bench
//   ./build-geo/bench/geometry_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <vector>

#include "liotrack/geometry/box_gaussian.hpp"
#include "liotrack/geometry/overlap.hpp"

namespace liotrack {
namespace {

std::vector<std::pair<Box3, Box3>> make_pairs(double spread) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-spread, spread);
  std::uniform_real_distribution<double> len(3.5, 5.0);
  std::uniform_real_distribution<double> wid(1.5, 2.0);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi);
  const auto box = [&] {
    return Box3{Vec3(pos(rng), pos(rng), 0.8 + 0.05 * pos(rng)), Vec3(len(rng), wid(rng), 1.5), ang(rng)};
  };
  std::vector<std::pair<Box3, Box3>> out;
  for (int i = 0; i < 1024; ++i) out.emplace_back(box(), box());
  return out;
}

const std::vector<std::pair<Box3, Box3>>& pairs(int which) {
  static const auto near = make_pairs(1.5);
  static const auto scene = make_pairs(40.0);
  return which == 0 ? near : scene;
}

template <class F>
void run(benchmark::State& state, F f) {
  const auto& p = pairs(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = p[i++ & 1023];
    benchmark::DoNotOptimize(f(a, b));
  }
  state.SetLabel(state.range(0) == 0 ? "near" : "scene");
}

void BM_ndd(benchmark::State& s) {
  run(s, [](const Box3& a, const Box3& b) { return ndd(a, b); });
}
void BM_ndd_matrix_form(benchmark::State& s) {
  run(s, [](const Box3& a, const Box3& b) {
    return normal_distribution_divergence(box_gaussian(a), box_gaussian(b));
  });
}
void BM_ndd_residual(benchmark::State& s) {
  run(s, [](const Box3& a, const Box3& b) { return ndd_residual(box_gaussian(a), box_gaussian(b))[0]; });
}
void BM_iou_bev(benchmark::State& s) {
  run(s, [](const Box3& a, const Box3& b) { return iou_bev(a, b); });
}
void BM_iou_3d(benchmark::State& s) {
  run(s, [](const Box3& a, const Box3& b) { return iou_3d(a, b); });
}
void BM_giou_3d(benchmark::State& s) {
  run(s, [](const Box3& a, const Box3& b) { return giou_3d(a, b); });
}

BENCHMARK(BM_ndd)->Arg(0)->Arg(1);
BENCHMARK(BM_ndd_matrix_form)->Arg(0);
BENCHMARK(BM_ndd_residual)->Arg(0);
BENCHMARK(BM_iou_bev)->Arg(0)->Arg(1);
BENCHMARK(BM_iou_3d)->Arg(0)->Arg(1);
BENCHMARK(BM_giou_3d)->Arg(0)->Arg(1);

}  // namespace
}  // namespace liotrack

BENCHMARK_MAIN();
