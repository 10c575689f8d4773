#include "liotrack/cloud/grid_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <tsl/robin_map.h>

namespace liotrack {

namespace {

bool try_key(const Vec2& p, double inv, CellKey& key) { return try_cell_key(p.x(), p.y(), inv, key); }
bool try_key(const Vec3& p, double inv, VoxelKey& key) { return try_voxel_key(p, inv, key); }

template <class Key>
using HashOf = std::conditional_t<std::is_same_v<Key, CellKey>, CellKeyHash, VoxelKeyHash>;

}  // namespace

template <int Dim>
struct GridIndex<Dim>::Table {
  tsl::robin_map<Key, std::uint32_t, HashOf<Key>> ids;
};

template <int Dim>
GridIndex<Dim>::GridIndex(std::span<const Point> points, double cell_size)
    : cell_size_(cell_size), table_(std::make_unique<Table>()) {
  if (!(std::isfinite(cell_size) && cell_size > 0.0)) {
    throw std::invalid_argument("GridIndex: cell_size must be finite and > 0, got " + std::to_string(cell_size));
  }
  inv_cell_size_ = 1.0 / cell_size;
  build(points);
}

template <int Dim>
GridIndex<Dim> GridIndex<Dim>::from_xy(std::span<const Vec3> points, double cell_size)
  requires(Dim == 2)
{
  std::vector<Point> xy(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) xy[i] = points[i].template head<2>();
  return GridIndex(xy, cell_size);
}

template <int Dim>
GridIndex<Dim>::GridIndex(GridIndex&&) noexcept = default;
template <int Dim>
GridIndex<Dim>& GridIndex<Dim>::operator=(GridIndex&&) noexcept = default;
template <int Dim>
GridIndex<Dim>::~GridIndex() = default;

template <int Dim>
void GridIndex<Dim>::build(std::span<const Point> points) {
  if (points.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("GridIndex: too many points");
  }
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> cell_of(points.size(), kNone);
  std::vector<std::uint32_t> count;
  auto& ids = table_->ids;
  ids.reserve(points.size() / 4 + 16);
  Key key;
  Key last_key;
  std::uint32_t last_id = kNone;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!try_key(points[i], inv_cell_size_, key)) continue;
    // Consecutive points often share a cell (scan order): skip the look-up then.
    if (last_id == kNone || !(key == last_key)) {
      const auto [it, inserted] = ids.try_emplace(key, static_cast<std::uint32_t>(keys_.size()));
      if (inserted) {
        keys_.push_back(key);
        count.push_back(0);
      }
      last_key = key;
      last_id = it->second;
    }
    cell_of[i] = last_id;
    ++count[last_id];
  }
  start_.assign(keys_.size() + 1, 0);
  for (std::size_t c = 0; c < keys_.size(); ++c) start_[c + 1] = start_[c] + count[c];
  members_.resize(start_.back());
  points_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (cell_of[i] == kNone) continue;
    const std::uint32_t slot = fill[cell_of[i]]++;
    members_[slot] = static_cast<std::uint32_t>(i);
    points_[slot] = points[i];
  }
}

template <int Dim>
std::optional<std::size_t> GridIndex<Dim>::find_cell(const Key& key) const {
  const auto it = table_->ids.find(key);
  if (it == table_->ids.end()) return std::nullopt;
  return it->second;
}

template <int Dim>
std::optional<typename GridIndex<Dim>::Key> GridIndex<Dim>::key_of(const Point& p) const {
  Key key;
  if (!try_key(p, inv_cell_size_, key)) return std::nullopt;
  return key;
}

template <int Dim>
std::vector<Neighbor> GridIndex<Dim>::radius(const Point& query, double r) const {
  std::vector<Neighbor> out;
  radius(query, r, out, true);
  return out;
}

template <int Dim>
void GridIndex<Dim>::radius(const Point& q, double r, std::vector<Neighbor>& out, bool sorted) const {
  if (!(r >= 0.0)) throw std::invalid_argument("GridIndex::radius: radius must be >= 0");
  out.clear();
  if (members_.empty() || !q.allFinite()) return;
  const double r2 = r * r;
  auto scan_cell = [&](std::size_t c) {
    for (std::uint32_t j = start_[c]; j < start_[c + 1]; ++j) {
      const double d2 = (points_[j] - q).squaredNorm();
      if (d2 <= r2) out.push_back(Neighbor{members_[j], d2});
    }
  };
  // The box of cells is grown by a hair so that rounding in q +- r never drops a cell.
  const double reach = r * (1.0 + 1e-9) + 1e-12;
  Key lo;
  Key hi;
  const bool box_ok = try_key(q - Point::Constant(reach), inv_cell_size_, lo) &&
                      try_key(q + Point::Constant(reach), inv_cell_size_, hi);
  double box_cells = 1.0;
  if (box_ok) {
    box_cells = static_cast<double>(hi.x - lo.x + 1) * static_cast<double>(hi.y - lo.y + 1);
    if constexpr (Dim == 3) box_cells *= static_cast<double>(hi.z - lo.z + 1);
  }
  if (!box_ok || box_cells > static_cast<double>(keys_.size())) {
    // A radius spanning more cells than are occupied: scanning every cell is cheaper.
    for (std::size_t c = 0; c < keys_.size(); ++c) scan_cell(c);
  } else {
    Key k;
    for (k.x = lo.x; k.x <= hi.x; ++k.x) {
      for (k.y = lo.y; k.y <= hi.y; ++k.y) {
        if constexpr (Dim == 2) {
          if (const auto c = find_cell(k)) scan_cell(*c);
        } else {
          for (k.z = lo.z; k.z <= hi.z; ++k.z) {
            if (const auto c = find_cell(k)) scan_cell(*c);
          }
        }
      }
    }
  }
  if (sorted) std::sort(out.begin(), out.end(), nearer_first);
}

template class GridIndex<2>;
template class GridIndex<3>;

}  // namespace liotrack
