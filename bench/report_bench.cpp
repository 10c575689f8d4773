// Benchmarks of the run report: a whole report of the 200-frame synthetic sample run (with and
// without SVG), a report of a 2 x 1M-point map, and the index map of 1000 frames x 50 ids.
// Run: build/bench/report_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Results: docs/report.md.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "../tests/report/sample_report.hpp"
#include "liotrack/report/index_map.hpp"
#include "liotrack/report/report_writer.hpp"

namespace liotrack::report {
namespace {

namespace fs = std::filesystem;

fs::path bench_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "liotrack_bench" / name;
  fs::create_directories(dir);
  return dir;
}

ReportConfig config_with_fake_viewer(const fs::path& dir, bool svg) {
  ReportConfig c;
  c.viewer_script = (dir / "viewer.js").string();
  std::ofstream(c.viewer_script) << "// stand-in for the bundled viewer\n";
  c.svg = svg;
  return c;
}

void BM_WriteSampleReport(benchmark::State& state) {
  const RunReport r = testing::make_sample_report(200);
  const fs::path dir = bench_dir("sample");
  const ReportConfig c = config_with_fake_viewer(dir, state.range(0) != 0);
  for (auto _ : state) write_report(r, dir / "report", c);
  fs::remove_all(dir);
}
BENCHMARK(BM_WriteSampleReport)->Arg(0)->Arg(1)->ArgName("svg")->Unit(benchmark::kMillisecond);

void BM_WriteLargeMapReport(benchmark::State& state) {
  RunReport r;
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> xy(-100.0, 100.0), z(0.0, 5.0);
  PointCloud before;
  const auto n = static_cast<std::size_t>(state.range(0));
  for (std::size_t i = 0; i < n; ++i) {
    before.points.emplace_back(xy(gen), xy(gen), z(gen));
    before.label.push_back(i % 20 == 0 ? 1 + static_cast<int>(i % 7) : kStaticLabel);
  }
  PointCloud after;
  for (std::size_t i = 0; i < n; ++i) {
    if (before.label[i] == kStaticLabel) {
      after.points.push_back(before.points[i]);
      after.label.push_back(kStaticLabel);
    }
  }
  r.map.before = std::move(before);
  r.map.after = std::move(after);
  const fs::path dir = bench_dir("large_map");
  const ReportConfig c = config_with_fake_viewer(dir, false);
  for (auto _ : state) write_report(r, dir / "report", c);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 2 * state.range(0));
  fs::remove_all(dir);
}
BENCHMARK(BM_WriteLargeMapReport)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_BuildIndexMap(benchmark::State& state) {
  std::vector<std::vector<Object3D>> tracks(1000);
  for (std::size_t f = 0; f < tracks.size(); ++f) {
    for (int id = 0; id < 50; ++id) {
      Object3D o;
      o.id = id + static_cast<int>(f / 100) * 10;  // ids come and go
      o.box.center = Vec3(0.1 * static_cast<double>(f), 3.0 * id, 0.0);
      tracks[f].push_back(o);
    }
  }
  for (auto _ : state) benchmark::DoNotOptimize(build_index_map(tracks));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 50000);
}
BENCHMARK(BM_BuildIndexMap)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace liotrack::report

BENCHMARK_MAIN();
