// io benchmarks: reading a real KITTI sweep (MB/s) and parsing a KITTI label file.
//   LIOTRACK_KITTI_DIR=/work/shared/data/kitti-tracking build/bench/io_bench
// Without the data the benchmarks report an error and are skipped.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "liotrack/io/kitti_velodyne.hpp"
#include "liotrack/io/pcd.hpp"

namespace {

namespace fs = std::filesystem;

fs::path kitti_dir() {
  const char* env = std::getenv("LIOTRACK_KITTI_DIR");
  return env && *env ? fs::path(env) : fs::path("/work/shared/data/kitti-tracking");
}

void BM_ReadKittiSweep(benchmark::State& state) {
  const fs::path file = kitti_dir() / "training" / "velodyne" / "0000" / "000000.bin";
  if (!fs::exists(file)) {
    state.SkipWithError("KITTI sweep not found (set LIOTRACK_KITTI_DIR)");
    return;
  }
  const auto bytes = static_cast<std::int64_t>(fs::file_size(file));
  for (auto _ : state) {
    liotrack::PointCloud c = liotrack::read_kitti_bin(file);
    benchmark::DoNotOptimize(c.points.data());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_ReadKittiSweep)->Unit(benchmark::kMillisecond);

void BM_DeriveTimeRing(benchmark::State& state) {
  const fs::path file = kitti_dir() / "training" / "velodyne" / "0000" / "000000.bin";
  if (!fs::exists(file)) {
    state.SkipWithError("KITTI sweep not found (set LIOTRACK_KITTI_DIR)");
    return;
  }
  liotrack::PointCloud c = liotrack::read_kitti_bin(file);
  for (auto _ : state) {
    const auto r = liotrack::derive_kitti_time_ring(c);
    benchmark::DoNotOptimize(r.rings_found);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.size()));
}
BENCHMARK(BM_DeriveTimeRing)->Unit(benchmark::kMillisecond);

void BM_ReadWritePcd(benchmark::State& state) {
  const fs::path file = kitti_dir() / "training" / "velodyne" / "0000" / "000000.bin";
  if (!fs::exists(file)) {
    state.SkipWithError("KITTI sweep not found (set LIOTRACK_KITTI_DIR)");
    return;
  }
  liotrack::PointCloud c = liotrack::read_kitti_bin(file);
  liotrack::derive_kitti_time_ring(c);
  const fs::path out = fs::temp_directory_path() / "liotrack_io_bench.pcd";
  liotrack::write_pcd(out, c);
  const auto bytes = static_cast<std::int64_t>(fs::file_size(out));
  for (auto _ : state) {
    liotrack::PointCloud r = liotrack::read_pcd(out);
    benchmark::DoNotOptimize(r.points.data());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  fs::remove(out);
}
BENCHMARK(BM_ReadWritePcd)->Unit(benchmark::kMillisecond);

void BM_ParseLabels(benchmark::State& state) {
  const fs::path file = kitti_dir() / "training" / "label_02" / "0000.txt";
  const fs::path calib = kitti_dir() / "training" / "calib" / "0000.txt";
  if (!fs::exists(file)) {
    state.SkipWithError("KITTI labels not found (set LIOTRACK_KITTI_DIR)");
    return;
  }
  const liotrack::Calibration cal = liotrack::to_calibration(liotrack::read_kitti_calib(calib));
  std::size_t lines = 0;
  for (auto _ : state) {
    const auto labels = liotrack::read_kitti_labels(file);
    const auto objects = liotrack::kitti_labels_by_frame(labels, *cal.camera);
    lines = labels.size();
    benchmark::DoNotOptimize(objects.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(lines));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(fs::file_size(file)));
}
BENCHMARK(BM_ParseLabels)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
