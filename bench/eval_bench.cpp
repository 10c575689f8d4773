// Benchmarks of the MOT metrics on a synthetic 1000-frame sequence with 20 objects (docs/metrics.md
// lists the results). Run: build/bench/eval_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "liotrack/eval/assignment.hpp"
#include "liotrack/eval/mot_metrics.hpp"

namespace liotrack {
namespace {

// 20 cars crossing the image on staggered lanes; the tracker sees each with 2 px noise, misses
// 5 % of the objects, swaps the id of a random object every 50 frames and adds 2 false tracks a
// frame.
std::vector<MotSequence> synthetic_sequence(std::size_t frames = 1000, int objects = 20) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  MotSequence seq(frames);
  std::vector<int> track_id(static_cast<std::size_t>(objects));
  for (int i = 0; i < objects; ++i) track_id[static_cast<std::size_t>(i)] = i;
  int next_id = objects;
  for (std::size_t f = 0; f < frames; ++f) {
    if (f % 50 == 49) track_id[static_cast<std::size_t>(rng() % objects)] = next_id++;
    for (int i = 0; i < objects; ++i) {
      Object3D o;
      o.id = i;
      o.cls = ObjectClass::Car;
      const double x = std::fmod(37.0 * i + 1.5 * static_cast<double>(f), 1200.0);
      const double y = 120.0 + 10.0 * (i % 8);
      o.image_box = Box2{x, y, x + 60.0, y + 40.0};
      seq[f].gt.push_back(o);
      if (u(rng) < 0.05) continue;
      Object3D t = o;
      t.id = track_id[static_cast<std::size_t>(i)];
      t.score = u(rng);
      const double dx = noise(rng);
      const double dy = noise(rng);
      t.image_box = Box2{x + dx, y + dy, x + 60.0 + dx + noise(rng), y + 40.0 + dy + noise(rng)};
      seq[f].tracks.push_back(t);
    }
    for (int k = 0; k < 2; ++k) {
      Object3D fp;
      fp.id = 100000 + static_cast<int>(f) * 2 + k;
      fp.cls = ObjectClass::Car;
      const double x = 1200.0 * u(rng);
      fp.image_box = Box2{x, 300.0, x + 40.0, 340.0};
      seq[f].tracks.push_back(fp);
    }
  }
  return {seq};
}

MotConfig car_config() {
  MotConfig c = MotConfig::kitti_2d();
  c.classes = {"Car"};
  c.amota = false;
  return c;
}

void BM_ClearMotDevkit(benchmark::State& state) {
  const auto seqs = synthetic_sequence();
  const MotConfig c = car_config();
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_clear_mot(seqs, ObjectClass::Car, c));
}
BENCHMARK(BM_ClearMotDevkit)->Unit(benchmark::kMillisecond);

void BM_HotaIdentityTrackEvalClear(benchmark::State& state) {
  const auto seqs = synthetic_sequence();
  const MotConfig c = car_config();
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_trackeval(seqs, ObjectClass::Car, c));
}
BENCHMARK(BM_HotaIdentityTrackEvalClear)->Unit(benchmark::kMillisecond);

void BM_Amota(benchmark::State& state) {
  const auto seqs = synthetic_sequence();
  const MotConfig c = car_config();
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_amota(seqs, ObjectClass::Car, c));
}
BENCHMARK(BM_Amota)->Unit(benchmark::kMillisecond);

void BM_Assignment(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd c(n, n);
  for (Eigen::Index i = 0; i < c.size(); ++i) c.data()[i] = u(rng);
  for (auto _ : state) benchmark::DoNotOptimize(min_cost_assignment(c));
}
BENCHMARK(BM_Assignment)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace liotrack

BENCHMARK_MAIN();
