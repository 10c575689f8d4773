// Reading KITTI tracking sequence 0000 (154 sweeps, ~120k points each) from a ROS bag, against
// the raw KITTI reader (read_kitti_bin). Throughput is in bytes of the input files per second.
//
//   LIOTRACK_KITTI_DIR=/path/to/kitti-tracking build/bench/rosbag_bench --benchmark_repetitions=5
//
// The bags are written once (convert_to_bag, uncompressed and lz4) into
// $TMPDIR/liotrack_bench/ and reused.

#include <benchmark/benchmark.h>

// liotrack::rosbag is built only when Debian's libroslz4-dev and libbz2-dev are present
// (src/CMakeLists.txt); without them this program has nothing to measure.
#if __has_include(<roslz4/lz4s.h>) && __has_include(<bzlib.h>)

#include <cstdlib>
#include <filesystem>

#include "liotrack/io/kitti_dataset.hpp"
#include "liotrack/io/kitti_velodyne.hpp"
#include "liotrack/rosbag/bag_reader.hpp"
#include "liotrack/rosbag/convert.hpp"
#include "liotrack/rosbag/rosbag_dataset.hpp"

namespace fs = std::filesystem;
using namespace liotrack;

namespace {

fs::path kitti_root() {
  const char* env = std::getenv("LIOTRACK_KITTI_DIR");
  return env ? fs::path(env) : fs::path();
}

// The sequence-0000 bag with this compression, written on first use.
fs::path kitti_bag(BagCompression compression) {
  const fs::path dir = fs::temp_directory_path() / "liotrack_bench";
  const fs::path bag = dir / (compression == BagCompression::Lz4 ? "kitti_0000_lz4.bag" : "kitti_0000.bag");
  if (!fs::exists(bag)) {
    fs::create_directories(dir);
    const KittiTrackingDataset kitti(kitti_root(), "0000");
    ConvertConfig cfg;
    cfg.time_offset = 1317000000.0;
    cfg.bag.compression = compression;
    convert_to_bag(kitti, bag.string() + ".part", cfg);
    fs::rename(bag.string() + ".part", bag);
  }
  return bag;
}

bool have_kitti(benchmark::State& state) {
  if (!fs::is_directory(kitti_root() / "training" / "velodyne" / "0000")) {
    state.SkipWithError("set LIOTRACK_KITTI_DIR to the KITTI tracking folder");
    return false;
  }
  return true;
}

void BM_KittiBinSweeps(benchmark::State& state) {
  if (!have_kitti(state)) return;
  std::vector<fs::path> files;
  std::int64_t bytes = 0;
  for (const auto& e : fs::directory_iterator(kitti_root() / "training" / "velodyne" / "0000")) {
    files.push_back(e.path());
    bytes += static_cast<std::int64_t>(fs::file_size(e.path()));
  }
  std::int64_t points = 0;
  for (auto _ : state) {
    for (const auto& f : files) {
      const PointCloud c = read_kitti_bin(f);
      points += static_cast<std::int64_t>(c.size());
      benchmark::DoNotOptimize(c.points.data());
    }
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["sweeps"] = static_cast<double>(files.size());
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
}

// Open the bag (index scan) and decode every frame.
void BM_RosbagDatasetSweeps(benchmark::State& state) {
  if (!have_kitti(state)) return;
  const auto compression = static_cast<BagCompression>(state.range(0));
  const fs::path bag = kitti_bag(compression);
  const auto bytes = static_cast<std::int64_t>(fs::file_size(bag));
  std::int64_t points = 0;
  std::size_t frames = 0;
  for (auto _ : state) {
    const RosbagDataset ds(bag);
    frames = ds.size();
    for (std::size_t i = 0; i < ds.size(); ++i) {
      const Frame f = ds.frame(i);
      points += static_cast<std::int64_t>(f.cloud.size());
      benchmark::DoNotOptimize(f.cloud.points.data());
    }
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["sweeps"] = static_cast<double>(frames);
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
}

// Opening only: the top-level record scan that builds the index.
void BM_RosbagOpen(benchmark::State& state) {
  if (!have_kitti(state)) return;
  const fs::path bag = kitti_bag(BagCompression::None);
  for (auto _ : state) {
    const BagReader r(bag);
    benchmark::DoNotOptimize(r.index().data());
  }
}

}  // namespace

BENCHMARK(BM_KittiBinSweeps)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RosbagDatasetSweeps)
    ->Arg(static_cast<int>(BagCompression::None))
    ->Arg(static_cast<int>(BagCompression::Lz4))
    ->ArgName("compression")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RosbagOpen)->Unit(benchmark::kMillisecond);

#endif

BENCHMARK_MAIN();
