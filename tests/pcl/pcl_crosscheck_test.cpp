// Our clustering and voxel downsampling against PCL on the same points.
#include <gtest/gtest.h>

#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>

#include "liotrack/cloud/clustering.hpp"
#include "liotrack/cloud/voxel_downsample.hpp"
#include "liotrack/pcl/conversions.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

// PCL's clusters in our documented order (members increasing, larger first, ties by first index).
std::vector<Cluster> pcl_clusters(const std::vector<Vec3>& pts, double tolerance, std::size_t min_size,
                                  std::size_t max_size, bool birds_eye) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(to_pcl_xyz(pts));
  if (birds_eye) {
    for (auto& p : *cloud) p.z = 0.0F;
  }
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(static_cast<int>(min_size));
  ec.setMaxClusterSize(static_cast<int>(max_size));
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  std::vector<Cluster> out;
  for (const auto& f : found) {
    Cluster c(f.indices.begin(), f.indices.end());
    std::sort(c.begin(), c.end());
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const Cluster& a, const Cluster& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return out;
}

std::vector<Cluster> ours(const std::vector<Vec3>& pts, double tolerance, std::size_t min_size,
                          std::size_t max_size, bool birds_eye, ClusterSearch search) {
  ClusteringConfig c;
  c.tolerance = tolerance;
  c.min_cluster_size = min_size;
  c.max_cluster_size = max_size;
  c.space = birds_eye ? ClusterSpace::Xy : ClusterSpace::Xyz;
  c.search = search;
  return euclidean_clusters(pts, c);
}

// Coordinates rounded to float, so that PCL and we see the same points.
std::vector<Vec3> as_float(const std::vector<Vec3>& pts) { return from_pcl(to_pcl_xyz(pts)).points; }

std::vector<Vec3> random_blobs(std::size_t num_blobs) {
  auto& g = testing::rng();
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::uniform_int_distribution<int> size(1, 300);
  std::vector<Vec3> pts;
  for (std::size_t b = 0; b < num_blobs; ++b) {
    const Vec3 c(u(g), u(g), 0.1 * u(g));
    std::normal_distribution<double> nd(0.0, 0.4);
    const int m = size(g);
    for (int k = 0; k < m; ++k) pts.push_back(c + Vec3(nd(g), nd(g), nd(g)));
  }
  std::shuffle(pts.begin(), pts.end(), g);
  return as_float(pts);
}

TEST(PclCrossCheck, ClustersMatchPclOnRandomBlobs) {
  for (int trial = 0; trial < 3; ++trial) {
    const auto pts = random_blobs(40);
    for (bool bev : {false, true}) {
      for (double tol : {0.3, 0.6}) {
        const auto expected = pcl_clusters(pts, tol, 3, 400, bev);
        ASSERT_GT(expected.size(), 10U);
        for (auto search : {ClusterSearch::Grid, ClusterSearch::KdTree}) {
          EXPECT_EQ(ours(pts, tol, 3, 400, bev, search), expected) << "bev " << bev << " tol " << tol;
        }
      }
    }
  }
}

// A KITTI sweep read directly (little-endian float32 x y z r), independent of the io module.
std::vector<Vec3> read_kitti_bin(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<Vec3> pts;
  float rec[4];
  while (in.read(reinterpret_cast<char*>(rec), sizeof(rec))) pts.emplace_back(rec[0], rec[1], rec[2]);
  return pts;
}

TEST(PclCrossCheck, ClustersMatchPclOnKittiNonGroundPoints) {
  LIOTRACK_REQUIRE_KITTI(dir);
  const auto all = read_kitti_bin(dir / "training/velodyne/0000/000000.bin");
  ASSERT_GT(all.size(), 100000U);
  std::vector<Vec3> pts;
  for (const auto& p : all) {
    if (p.z() > -1.5) pts.push_back(p);  // crude ground removal (sensor 1.73 m above the road)
  }
  for (bool bev : {false, true}) {
    const auto expected = pcl_clusters(pts, 0.45, 5, 25000, bev);
    const auto got = ours(pts, 0.45, 5, 25000, bev, ClusterSearch::Grid);
    std::printf("[ KITTI    ] %zu non-ground points, %s: PCL %zu clusters, ours %zu\n", pts.size(),
                bev ? "bird's-eye" : "3D", expected.size(), got.size());
    ASSERT_GT(expected.size(), 50U);
    EXPECT_EQ(got, expected) << (bev ? "bird's-eye" : "3D");
  }
}

TEST(PclCrossCheck, VoxelCountsAgainstPclVoxelGrid) {
  LIOTRACK_REQUIRE_KITTI(dir);
  const auto pts = read_kitti_bin(dir / "training/velodyne/0000/000000.bin");
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(to_pcl_xyz(pts));
  for (float leaf : {0.2F, 0.5F, 1.0F}) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(cloud);
    pcl::PointCloud<pcl::PointXYZ> filtered;
    grid.filter(filtered);
    const std::size_t n_ours = voxel_downsample_indices(pts, leaf).size();
    std::printf("[ KITTI    ] voxel %.1f m: %zu points -> ours %zu, pcl::VoxelGrid %zu\n", leaf, pts.size(), n_ours,
                filtered.size());
    // Same floor lattice; PCL averages each voxel (positions differ by design) and computes the
    // voxel index in float, so only points within ~1e-5 m of a face may change voxel.
    const double diff = std::abs(static_cast<double>(n_ours) - static_cast<double>(filtered.size()));
    EXPECT_LE(diff, 1e-3 * static_cast<double>(n_ours));
  }
}

}  // namespace
}  // namespace liotrack
