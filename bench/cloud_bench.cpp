// Point-cloud algorithms on a real KITTI sweep (training/velodyne/0000/000000.bin, 123k
// points): voxel downsampling, kd-tree build and queries, grid vs kd-tree clustering.
//   ./build/bench/cloud_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The sweep is read by a tiny local reader (little-endian float32 x y z r); the KITTI folder
// comes from LIOTRACK_KITTI_DIR or ../shared/data/kitti-tracking beside the checkout.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "liotrack/cloud/clustering.hpp"
#include "liotrack/cloud/grid_index.hpp"
#include "liotrack/cloud/kdtree.hpp"
#include "liotrack/cloud/voxel_downsample.hpp"

namespace {

using namespace liotrack;

std::filesystem::path sweep_path() {
  const char* env = std::getenv("LIOTRACK_KITTI_DIR");
  // Default: ../shared/data/kitti-tracking beside the checkout (as in the top CMakeLists.txt).
  const std::filesystem::path dir =
      env && *env ? std::filesystem::path(env)
                  : std::filesystem::path(__FILE__).parent_path() / "../../shared/data/kitti-tracking";
  return dir / "training/velodyne/0000/000000.bin";
}

const std::vector<Vec3>& sweep() {
  static const std::vector<Vec3> pts = [] {
    std::ifstream in(sweep_path(), std::ios::binary);
    std::vector<Vec3> out;  // empty when the file is missing: every benchmark then skips
    float rec[4];
    while (in.read(reinterpret_cast<char*>(rec), sizeof(rec))) out.emplace_back(rec[0], rec[1], rec[2]);
    return out;
  }();
  return pts;
}

// Non-ground points (z > -1.5 m, the sensor is 1.73 m above the road): ~48k.
const std::vector<Vec3>& non_ground() {
  static const std::vector<Vec3> pts = [] {
    std::vector<Vec3> out;
    for (const auto& p : sweep()) {
      if (p.z() > -1.5) out.push_back(p);
    }
    return out;
  }();
  return pts;
}

// ~5k points: the non-ground points of a forward wedge (a camera-frustum-like subset).
const std::vector<Vec3>& frustum() {
  static const std::vector<Vec3> pts = [] {
    std::vector<Vec3> out;
    for (const auto& p : non_ground()) {
      if (p.x() > 2.0 && std::abs(p.y()) < 0.45 * p.x()) out.push_back(p);
    }
    return out;
  }();
  return pts;
}

bool have_sweep(benchmark::State& state) {
  if (!sweep().empty()) return true;
  state.SkipWithError(("KITTI sweep not found: " + sweep_path().string()).c_str());
  return false;
}

void BM_VoxelDownsample(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const double voxel = static_cast<double>(state.range(0)) / 100.0;
  const auto select = static_cast<VoxelSelect>(state.range(1));
  std::size_t n = 0;
  for (auto _ : state) {
    auto idx = voxel_downsample_indices(sweep(), voxel, select);
    n = idx.size();
    benchmark::DoNotOptimize(idx.data());
  }
  state.counters["points_in"] = static_cast<double>(sweep().size());
  state.counters["points_out"] = static_cast<double>(n);
}
BENCHMARK(BM_VoxelDownsample)
    ->ArgsProduct({{25, 50, 100, 150}, {0, 1, 2}})
    ->ArgNames({"voxel_cm", "select"})
    ->Unit(benchmark::kMillisecond);

void BM_KdTreeBuild3(benchmark::State& state) {
  if (!have_sweep(state)) return;
  for (auto _ : state) {
    KdTree3 tree(sweep());
    benchmark::DoNotOptimize(&tree);
  }
  state.counters["points"] = static_cast<double>(sweep().size());
}
BENCHMARK(BM_KdTreeBuild3)->Unit(benchmark::kMillisecond);

// 10k queries at random sweep points, k nearest.
void BM_KdTreeKnn3(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const KdTree3 tree(sweep());
  const auto k = static_cast<std::size_t>(state.range(0));
  std::mt19937 g(7);
  std::uniform_int_distribution<std::size_t> pick(0, sweep().size() - 1);
  std::vector<Vec3> queries;
  for (int i = 0; i < 10000; ++i) queries.push_back(sweep()[pick(g)] + Vec3(0.05, -0.05, 0.02));
  std::vector<Neighbor> out;
  for (auto _ : state) {
    for (const auto& q : queries) {
      tree.knn(q, k, out);
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * queries.size()));
}
BENCHMARK(BM_KdTreeKnn3)->Arg(1)->Arg(5)->Arg(20)->ArgName("k")->Unit(benchmark::kMillisecond);

// 10k radius queries (0.5 m) on the non-ground points in bird's-eye view: kd-tree vs grid.
template <class Index>
void radius_queries(benchmark::State& state, const Index& index) {
  if (!have_sweep(state)) return;
  std::mt19937 g(7);
  std::uniform_int_distribution<std::size_t> pick(0, non_ground().size() - 1);
  std::vector<Vec2> queries;
  for (int i = 0; i < 10000; ++i) queries.push_back(non_ground()[pick(g)].head<2>());
  std::vector<Neighbor> out;
  for (auto _ : state) {
    for (const auto& q : queries) {
      index.radius(q, 0.5, out, false);
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * queries.size()));
}
void BM_RadiusXyKdTree(benchmark::State& state) { radius_queries(state, KdTree2::from_xy(non_ground())); }
void BM_RadiusXyGrid(benchmark::State& state) { radius_queries(state, GridIndex2::from_xy(non_ground(), 0.5)); }
BENCHMARK(BM_RadiusXyKdTree)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RadiusXyGrid)->Unit(benchmark::kMillisecond);

// Clustering: set 0 = frustum (~5k), 1 = non-ground (~48k); space 0 = xyz, 1 = xy;
// search 0 = grid, 1 = kdtree; tolerance 0.5 m, min 5 points.
void BM_Clustering(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const auto& pts = state.range(0) == 0 ? frustum() : non_ground();
  ClusteringConfig c;
  c.tolerance = 0.5;
  c.min_cluster_size = 5;
  c.space = state.range(1) == 0 ? ClusterSpace::Xyz : ClusterSpace::Xy;
  c.search = state.range(2) == 0 ? ClusterSearch::Grid : ClusterSearch::KdTree;
  std::size_t n = 0;
  for (auto _ : state) {
    auto clusters = euclidean_clusters(pts, c);
    n = clusters.size();
    benchmark::DoNotOptimize(clusters.data());
  }
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["clusters"] = static_cast<double>(n);
}
BENCHMARK(BM_Clustering)
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}})
    ->ArgNames({"set", "xy", "kdtree"})
    ->Unit(benchmark::kMillisecond);

// Adaptive tolerance max(0.3 m, 0.01 * range); same arguments as BM_Clustering.
void BM_ClusteringAdaptive(benchmark::State& state) {
  if (!have_sweep(state)) return;
  const auto& pts = state.range(0) == 0 ? frustum() : non_ground();
  ClusteringConfig c;
  c.tolerance = 0.3;
  c.range_alpha = 0.01;
  c.min_cluster_size = 5;
  c.space = state.range(1) == 0 ? ClusterSpace::Xyz : ClusterSpace::Xy;
  c.search = state.range(2) == 0 ? ClusterSearch::Grid : ClusterSearch::KdTree;
  std::size_t n = 0;
  for (auto _ : state) {
    auto clusters = euclidean_clusters(pts, c);
    n = clusters.size();
    benchmark::DoNotOptimize(clusters.data());
  }
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["clusters"] = static_cast<double>(n);
}
BENCHMARK(BM_ClusteringAdaptive)
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}})
    ->ArgNames({"set", "xy", "kdtree"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
