// Simulator timing: one HDL-64E sweep of the urban scene, the world build, and the 600-frame
// urban sequence (60 s at 10 Hz) rendered in memory and written to disk. Results and the
// command are in docs/simulator.md.
//
//   build/bench/sim_bench --benchmark_filter=. --benchmark_repetitions=5

#include <benchmark/benchmark.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <filesystem>

#include "liotrack/sim/sequence_writer.hpp"
#include "liotrack/sim/simulator.hpp"
#include "liotrack/sim/world_builder.hpp"

namespace {

using namespace liotrack;

const Simulator& urban(int threads) {
  static std::unique_ptr<Simulator> sims[3];
  if (!sims[threads]) {
    ScenarioConfig c = scenario_preset(SceneKind::Urban);
    c.threads = threads;
    sims[threads] = std::make_unique<Simulator>(c);
  }
  return *sims[threads];
}

/// One frame (sweep + ground truth + detections) with 1 or 2 threads.
void BM_UrbanHdl64Frame(benchmark::State& state) {
  const Simulator& sim = urban(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  std::size_t points = 0;
  for (auto _ : state) {
    const Frame f = sim.frame(100 + (i++ % 300));
    points += f.cloud.size();
    benchmark::DoNotOptimize(f.cloud.points.data());
  }
  state.counters["points"] = benchmark::Counter(static_cast<double>(points) / static_cast<double>(i));
  state.counters["threads"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_UrbanHdl64Frame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_BuildUrbanWorld(benchmark::State& state) {
  const ScenarioConfig c = scenario_preset(SceneKind::Urban);
  for (auto _ : state) {
    World w = build_world(c);
    benchmark::DoNotOptimize(w.actors.data());
  }
}
BENCHMARK(BM_BuildUrbanWorld)->Unit(benchmark::kMillisecond);

/// All 600 frames of the 60 s urban sequence, two threads, rendered and dropped.
void BM_Urban600FramesInMemory(benchmark::State& state) {
  for (auto _ : state) {
    ScenarioConfig c = scenario_preset(SceneKind::Urban);
    c.threads = 2;
    const Simulator sim(c);
    std::atomic<std::size_t> points{0};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sim.num_frames(), 1), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) points += sim.frame(i).cloud.size();
    });
    state.counters["points"] = static_cast<double>(points.load());
  }
}
BENCHMARK(BM_Urban600FramesInMemory)->Iterations(1)->Unit(benchmark::kSecond);

/// The same, written to disk in the documented layout (PCD, CSV, JSON, TUM, preview).
void BM_Urban600FramesToDisk(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "liotrack_sim_bench";
  for (auto _ : state) {
    ScenarioConfig c = scenario_preset(SceneKind::Urban);
    c.threads = 2;
    const WriteSummary s = write_sequence(Simulator(c), dir);
    state.counters["points"] = static_cast<double>(s.points);
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Urban600FramesToDisk)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
