#pragma once
// A uniform grid over 2D (bird's-eye) or 3D points: points bucketed by cell, with radius
// queries and cell-level access (Euclidean clustering works on cells, cloud/clustering.hpp).
//
// Cells are those of cloud/voxel_key.hpp (key = floor(p / cell_size), half-open), held in a
// hash map (tsl::robin_map, behind a pimpl) and numbered 0, 1, ... in the order in which the
// input first occupies them; the members of a cell are listed in increasing input index.
// Build O(n) expected. A radius query visits the (2 ceil(r / cell) + 1)^Dim cells around the
// query, so it suits radii of about one cell; use KdTree for k-nearest or widely varying radii.
// Points with a NaN or infinite coordinate, or beyond the key range, are left out.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

#include "liotrack/cloud/kdtree.hpp"
#include "liotrack/cloud/voxel_key.hpp"

namespace liotrack {

template <int Dim>
class GridIndex {
 public:
  static_assert(Dim == 2 || Dim == 3, "GridIndex is instantiated for 2D and 3D");
  using Point = Eigen::Matrix<double, Dim, 1>;
  using Key = std::conditional_t<Dim == 2, CellKey, VoxelKey>;

  /// Throws std::invalid_argument unless cell_size is finite and > 0.
  GridIndex(std::span<const Point> points, double cell_size);
  /// Bird's-eye grid over (x, y) of 3D points (z dropped); indices refer to `points`.
  static GridIndex from_xy(std::span<const Vec3> points, double cell_size)
    requires(Dim == 2);

  GridIndex(GridIndex&&) noexcept;
  GridIndex& operator=(GridIndex&&) noexcept;
  ~GridIndex();

  [[nodiscard]] double cell_size() const { return cell_size_; }
  /// Points in the grid (finite input points).
  [[nodiscard]] std::size_t size() const { return members_.size(); }
  [[nodiscard]] std::size_t num_cells() const { return keys_.size(); }

  /// The key of cell c (0 <= c < num_cells()).
  [[nodiscard]] const Key& cell_key(std::size_t c) const { return keys_[c]; }
  /// Input indices of the points in cell c, increasing.
  [[nodiscard]] std::span<const std::uint32_t> cell_members(std::size_t c) const {
    return {members_.data() + start_[c], members_.data() + start_[c + 1]};
  }
  /// Positions of the points of cell c, in the order of cell_members(c).
  [[nodiscard]] std::span<const Point> cell_points(std::size_t c) const {
    return {points_.data() + start_[c], points_.data() + start_[c + 1]};
  }
  /// The cell with this key, or nullopt when no point occupies it.
  [[nodiscard]] std::optional<std::size_t> find_cell(const Key& key) const;
  /// The key of the cell holding p, or nullopt for a point without a key (non-finite, far).
  [[nodiscard]] std::optional<Key> key_of(const Point& p) const;

  /// Every point with |p - q| <= radius, nearest first (ties: lower index first); with
  /// sorted = false in cell order (faster). Throws std::invalid_argument for a negative or
  /// NaN radius.
  void radius(const Point& query, double radius, std::vector<Neighbor>& out, bool sorted = true) const;
  [[nodiscard]] std::vector<Neighbor> radius(const Point& query, double radius) const;

 private:
  struct Table;  // tsl::robin_map<Key, std::uint32_t>
  void build(std::span<const Point> points);

  double cell_size_ = 1.0;
  double inv_cell_size_ = 1.0;
  std::unique_ptr<Table> table_;
  std::vector<Key> keys_;              // per cell
  std::vector<std::uint32_t> start_;   // per cell + 1: CSR offsets into members_ / points_
  std::vector<std::uint32_t> members_; // input indices, grouped by cell
  std::vector<Point> points_;          // positions, grouped by cell
};

using GridIndex2 = GridIndex<2>;
using GridIndex3 = GridIndex<3>;

extern template class GridIndex<2>;
extern template class GridIndex<3>;

}  // namespace liotrack
