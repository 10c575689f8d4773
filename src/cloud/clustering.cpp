#include "liotrack/cloud/clustering.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "liotrack/cloud/grid_index.hpp"
#include "liotrack/cloud/kdtree.hpp"

namespace liotrack {

void ClusteringConfig::validate() const {
  require(std::isfinite(tolerance) && tolerance > 0.0, "tolerance", "must be finite and > 0");
  require(min_cluster_size >= 1, "min_cluster_size", "must be >= 1");
  require(max_cluster_size >= min_cluster_size, "max_cluster_size", "must be >= min_cluster_size");
  require(std::isfinite(range_alpha) && range_alpha >= 0.0, "range_alpha", "must be finite and >= 0");
}

namespace {

template <int Dim>
using Point = Eigen::Matrix<double, Dim, 1>;

constexpr std::uint32_t kNoLabel = std::numeric_limits<std::uint32_t>::max();

// Disjoint sets with path halving; the smaller root joins the larger (ids stay deterministic).
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];
      a = parent_[a];
    }
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> size_;
};

// From per-point component labels (kNoLabel = no cluster) to the PCL-style output: drop
// components outside [min, max], members increasing, largest first, ties by smallest index.
std::vector<Cluster> collect(const std::vector<std::uint32_t>& label, std::size_t num_labels,
                             const ClusteringConfig& config) {
  std::vector<std::size_t> count(num_labels, 0);
  for (std::uint32_t l : label) {
    if (l != kNoLabel) ++count[l];
  }
  std::vector<std::uint32_t> slot(num_labels, kNoLabel);
  std::vector<Cluster> clusters;
  for (std::size_t i = 0; i < label.size(); ++i) {
    const std::uint32_t l = label[i];
    if (l == kNoLabel || count[l] < config.min_cluster_size || count[l] > config.max_cluster_size) continue;
    if (slot[l] == kNoLabel) {
      slot[l] = static_cast<std::uint32_t>(clusters.size());
      clusters.emplace_back().reserve(count[l]);
    }
    clusters[slot[l]].push_back(i);  // input order: members come out increasing
  }
  // Clusters were created in order of their smallest index, so a stable sort by size gives
  // the documented tie order.
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const Cluster& a, const Cluster& b) { return a.size() > b.size(); });
  return clusters;
}

// Cell offsets o > 0 (lexicographic) within reach: with cells of edge t / sqrt(Dim), points up
// to t apart are at most two cells apart on each axis, so the half of {-2..2}^Dim suffices.
template <int Dim>
std::vector<std::array<int, Dim>> half_neighbourhood() {
  std::vector<std::array<int, Dim>> out;
  std::array<int, Dim> o{};
  const int total = Dim == 2 ? 25 : 125;
  for (int code = 0; code < total; ++code) {
    int c = code;
    for (int d = Dim - 1; d >= 0; --d) {
      o[d] = c % 5 - 2;
      c /= 5;
    }
    if (o > std::array<int, Dim>{}) out.push_back(o);
  }
  return out;
}

template <int Dim>
typename GridIndex<Dim>::Key offset_key(const typename GridIndex<Dim>::Key& k, const std::array<int, Dim>& o) {
  if constexpr (Dim == 2) {
    return {k.x + o[0], k.y + o[1]};
  } else {
    return {k.x + o[0], k.y + o[1], k.z + o[2]};
  }
}

template <int Dim>
double box_distance2(const Point<Dim>& p, const Point<Dim>& lo, const Point<Dim>& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

// Whether any point of a is within sqrt(t2) of any point of b (stops at the first pair).
template <int Dim>
bool any_pair_within(std::span<const Point<Dim>> a, std::span<const Point<Dim>> b, const Point<Dim>& b_lo,
                     const Point<Dim>& b_hi, double t2) {
  for (const auto& p : a) {
    if (box_distance2<Dim>(p, b_lo, b_hi) > t2) continue;
    for (const auto& q : b) {
      if ((p - q).squaredNorm() <= t2) return true;
    }
  }
  return false;
}

// Grid search: every pair inside a cell of edge t / sqrt(Dim) is within t, so cells are the
// union-find elements and point pairs are tested only between neighbouring cells that are not
// yet in the same component.
template <int Dim>
std::vector<Cluster> clusters_grid(std::span<const Point<Dim>> points, const ClusteringConfig& config) {
  const double t2 = config.tolerance * config.tolerance;
  // Shrunk by 1e-9 so that the diagonal stays strictly below t despite rounding.
  const double cell = config.tolerance / std::sqrt(static_cast<double>(Dim)) * (1.0 - 1e-9);
  const GridIndex<Dim> grid(points, cell);
  const std::size_t num_cells = grid.num_cells();
  std::vector<Point<Dim>> lo(num_cells);
  std::vector<Point<Dim>> hi(num_cells);
  for (std::size_t c = 0; c < num_cells; ++c) {
    const auto pts = grid.cell_points(c);
    lo[c] = hi[c] = pts.front();
    for (const auto& p : pts) {
      lo[c] = lo[c].cwiseMin(p);
      hi[c] = hi[c].cwiseMax(p);
    }
  }
  static const auto offsets = half_neighbourhood<Dim>();
  UnionFind sets(num_cells);
  for (std::size_t c = 0; c < num_cells; ++c) {
    const auto key = grid.cell_key(c);
    const auto cc = static_cast<std::uint32_t>(c);
    for (const auto& o : offsets) {
      const auto nb = grid.find_cell(offset_key<Dim>(key, o));
      if (!nb) continue;
      const auto n = static_cast<std::uint32_t>(*nb);
      if (sets.find(cc) == sets.find(n)) continue;
      // Quick rejection by the tight boxes of the two cells.
      if ((lo[n] - hi[c]).cwiseMax(lo[c] - hi[n]).cwiseMax(0.0).squaredNorm() > t2) continue;
      if (any_pair_within<Dim>(grid.cell_points(c), grid.cell_points(n), lo[n], hi[n], t2)) sets.unite(cc, n);
    }
  }
  std::vector<std::uint32_t> label(points.size(), kNoLabel);
  for (std::size_t c = 0; c < num_cells; ++c) {
    const std::uint32_t root = sets.find(static_cast<std::uint32_t>(c));
    for (std::uint32_t i : grid.cell_members(c)) label[i] = root;
  }
  return collect(label, num_cells, config);
}

// Cells of edge `cell` grouped into bird's-eye columns: each column lists its cells sorted by z
// index, each cell its points (positions copied in cell order) and tight bounding box.
struct ColumnCells {
  GridIndex<2> columns;                 // bird's-eye columns, first-occupied order
  std::vector<std::uint32_t> column_cells;  // per column + 1: CSR into the cell arrays
  std::vector<std::int32_t> kz;         // per cell: z index
  std::vector<std::uint32_t> start;     // per cell + 1: CSR into pos / index
  std::vector<Vec3> lo;                 // per cell
  std::vector<Vec3> hi;
  std::vector<Vec3> pos;                // points in cell order
  std::vector<std::uint32_t> index;     // input index of pos[j]

  [[nodiscard]] std::size_t num_cells() const { return kz.size(); }
  [[nodiscard]] std::span<const Vec3> cell_points(std::uint32_t c) const {
    return {pos.data() + start[c], pos.data() + start[c + 1]};
  }
};

GridIndex<2> make_columns(std::span<const Vec3> points, double cell) {
  std::vector<Vec2> xy(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    xy[i] = points[i].allFinite() ? Vec2(points[i].head<2>()) : Vec2::Constant(std::nan(""));
  }
  return GridIndex<2>(xy, cell);
}

ColumnCells build_column_cells(std::span<const Vec3> points, double cell) {
  ColumnCells g{make_columns(points, cell), {}, {}, {}, {}, {}, {}, {}};
  const double inv = 1.0 / cell;
  const std::size_t num_columns = g.columns.num_cells();
  struct Item {
    std::int32_t kz;
    std::uint32_t index;
  };
  std::vector<Item> items;
  items.reserve(g.columns.size());
  g.column_cells.assign(num_columns + 1, 0);
  for (std::size_t c = 0; c < num_columns; ++c) {
    const std::size_t first = items.size();
    for (std::uint32_t i : g.columns.cell_members(c)) {
      VoxelKey key;
      try_voxel_key(points[i], inv, key);  // finite and in range: its column exists
      items.push_back({key.z, i});
    }
    std::sort(items.begin() + static_cast<std::ptrdiff_t>(first), items.end(),
              [](const Item& a, const Item& b) { return a.kz < b.kz || (a.kz == b.kz && a.index < b.index); });
    for (std::size_t j = first; j < items.size(); ++j) {
      if (j == first || items[j].kz != items[j - 1].kz) {
        g.kz.push_back(items[j].kz);
        g.start.push_back(static_cast<std::uint32_t>(j));
      }
    }
    g.column_cells[c + 1] = static_cast<std::uint32_t>(g.kz.size());
  }
  g.start.push_back(static_cast<std::uint32_t>(items.size()));
  g.pos.resize(items.size());
  g.index.resize(items.size());
  for (std::size_t j = 0; j < items.size(); ++j) {
    g.pos[j] = points[items[j].index];
    g.index[j] = items[j].index;
  }
  g.lo.resize(g.num_cells());
  g.hi.resize(g.num_cells());
  for (std::size_t c = 0; c < g.num_cells(); ++c) {
    g.lo[c] = g.hi[c] = g.pos[g.start[c]];
    for (std::uint32_t j = g.start[c] + 1; j < g.start[c + 1]; ++j) {
      g.lo[c] = g.lo[c].cwiseMin(g.pos[j]);
      g.hi[c] = g.hi[c].cwiseMax(g.pos[j]);
    }
  }
  return g;
}

double box_gap2(const ColumnCells& g, std::uint32_t a, std::uint32_t b) {
  return (g.lo[b] - g.hi[a]).cwiseMax(g.lo[a] - g.hi[b]).cwiseMax(0.0).squaredNorm();
}

// Per-point labels from the cell union-find.
std::vector<std::uint32_t> cell_labels(const ColumnCells& g, UnionFind& sets, std::size_t n) {
  std::vector<std::uint32_t> label(n, kNoLabel);
  for (std::uint32_t c = 0; c < g.num_cells(); ++c) {
    const std::uint32_t root = sets.find(c);
    for (std::uint32_t j = g.start[c]; j < g.start[c + 1]; ++j) label[g.index[j]] = root;
  }
  return label;
}

// 3D grid search. A 3D hash of cells of edge t / sqrt(3) would need 62 look-ups per cell
// (sparse LiDAR points mostly sit alone in such cells): instead the cells are grouped into
// bird's-eye columns (one 2D look-up per neighbouring column, 12 per column) and each column
// lists its cells sorted by z, so the cells within reach (|dz| <= 2) are found by a merge.
std::vector<Cluster> clusters_grid_columns(std::span<const Vec3> points, const ClusteringConfig& config) {
  const double t2 = config.tolerance * config.tolerance;
  const ColumnCells g = build_column_cells(points, config.tolerance / std::sqrt(3.0) * (1.0 - 1e-9));
  UnionFind sets(g.num_cells());
  auto link = [&](std::uint32_t a, std::uint32_t b) {
    if (sets.find(a) == sets.find(b) || box_gap2(g, a, b) > t2) return;
    if (any_pair_within<3>(g.cell_points(a), g.cell_points(b), g.lo[b], g.hi[b], t2)) sets.unite(a, b);
  };
  static const auto offsets = half_neighbourhood<2>();
  const std::size_t num_columns = g.columns.num_cells();
  for (std::size_t col = 0; col < num_columns; ++col) {
    const std::uint32_t a_begin = g.column_cells[col];
    const std::uint32_t a_end = g.column_cells[col + 1];
    // Same column: cells one or two z steps above.
    for (std::uint32_t a = a_begin; a < a_end; ++a) {
      for (std::uint32_t b = a + 1; b < a_end && g.kz[b] - g.kz[a] <= 2; ++b) link(a, b);
    }
    // Neighbouring columns: every z step in [-2, 2], by a merge over the sorted z indices.
    const CellKey key = g.columns.cell_key(col);
    for (const auto& o : offsets) {
      const auto other = g.columns.find_cell(CellKey{key.x + o[0], key.y + o[1]});
      if (!other) continue;
      const std::uint32_t b_end = g.column_cells[*other + 1];
      std::uint32_t b_first = g.column_cells[*other];
      for (std::uint32_t a = a_begin; a < a_end; ++a) {
        while (b_first < b_end && g.kz[b_first] < g.kz[a] - 2) ++b_first;
        for (std::uint32_t b = b_first; b < b_end && g.kz[b] <= g.kz[a] + 2; ++b) link(a, b);
      }
    }
  }
  return collect(cell_labels(g, sets, points.size()), g.num_cells(), config);
}

// Adaptive tolerance on the grid. Cells have edge t0 / sqrt(dim), so every pair inside a cell
// is linked (t_i >= t0). Cell a holds tolerances up to T_a and reaches R_a = floor(T_a / cell)
// + 1 cells on each axis (cells further away are more than T_a apart). A linked pair (p, q)
// has |p - q| <= max(T_a, T_b), so cell b lies within the reach of the cell with the larger
// (R, id); the pair of cells is tested from that side only. `dim` is 2 for bird's-eye points
// (given with z = 0), 3 otherwise.
std::vector<Cluster> clusters_adaptive_grid(std::span<const Vec3> points, const ClusteringConfig& config, int dim) {
  const double cell = config.tolerance / std::sqrt(static_cast<double>(dim)) * (1.0 - 1e-9);
  const ColumnCells g = build_column_cells(points, cell);
  const std::size_t num_cells = g.num_cells();
  std::vector<double> tol(g.pos.size());  // per point, in cell order
  std::vector<double> cell_tol(num_cells, 0.0);
  std::vector<std::int64_t> reach(num_cells, 0);
  for (std::uint32_t c = 0; c < num_cells; ++c) {
    for (std::uint32_t j = g.start[c]; j < g.start[c + 1]; ++j) {
      tol[j] = std::max(config.tolerance, config.range_alpha * g.pos[j].norm());
      cell_tol[c] = std::max(cell_tol[c], tol[j]);
    }
    reach[c] = static_cast<std::int64_t>(std::min(std::floor(cell_tol[c] / cell), 1e9)) + 1;
  }
  UnionFind sets(num_cells);
  auto link = [&](std::uint32_t a, std::uint32_t b) {
    if (sets.find(a) == sets.find(b)) return;
    const double reach_ab = std::max(cell_tol[a], cell_tol[b]);
    if (box_gap2(g, a, b) > reach_ab * reach_ab) return;
    for (std::uint32_t i = g.start[a]; i < g.start[a + 1]; ++i) {
      const double ti = std::max(tol[i], cell_tol[b]);
      if (box_distance2<3>(g.pos[i], g.lo[b], g.hi[b]) > ti * ti) continue;
      for (std::uint32_t j = g.start[b]; j < g.start[b + 1]; ++j) {
        const double t = std::max(tol[i], tol[j]);
        if ((g.pos[i] - g.pos[j]).squaredNorm() <= t * t) {
          sets.unite(a, b);
          return;
        }
      }
    }
  };
  auto from_a = [&](std::uint32_t a, std::uint32_t b) {
    return reach[a] > reach[b] || (reach[a] == reach[b] && a > b);
  };
  const std::size_t num_columns = g.columns.num_cells();
  for (std::size_t col = 0; col < num_columns; ++col) {
    std::int64_t col_reach = 0;
    for (std::uint32_t a = g.column_cells[col]; a < g.column_cells[col + 1]; ++a) {
      col_reach = std::max(col_reach, reach[a]);
    }
    const CellKey key = g.columns.cell_key(col);
    auto visit = [&](std::size_t other) {
      const CellKey ok = g.columns.cell_key(other);
      const std::int64_t dxy = std::max(std::abs(static_cast<std::int64_t>(ok.x) - key.x),
                                        std::abs(static_cast<std::int64_t>(ok.y) - key.y));
      const auto b_begin = g.kz.begin() + g.column_cells[other];
      const auto b_end = g.kz.begin() + g.column_cells[other + 1];
      for (std::uint32_t a = g.column_cells[col]; a < g.column_cells[col + 1]; ++a) {
        if (reach[a] < dxy) continue;
        const std::int64_t z_lo = g.kz[a] - reach[a];
        for (auto it = std::lower_bound(b_begin, b_end, z_lo, [](std::int32_t v, std::int64_t z) { return v < z; });
             it != b_end && *it <= g.kz[a] + reach[a]; ++it) {
          const auto b = static_cast<std::uint32_t>(it - g.kz.begin());
          if (b != a && from_a(a, b)) link(a, b);
        }
      }
    };
    const double box = static_cast<double>(2 * col_reach + 1) * static_cast<double>(2 * col_reach + 1);
    if (box > static_cast<double>(num_columns)) {
      // A reach wider than the occupied columns: scanning every column is cheaper.
      for (std::size_t other = 0; other < num_columns; ++other) visit(other);
    } else {
      for (std::int64_t dx = -col_reach; dx <= col_reach; ++dx) {
        for (std::int64_t dy = -col_reach; dy <= col_reach; ++dy) {
          const auto other = g.columns.find_cell(
              CellKey{static_cast<std::int32_t>(key.x + dx), static_cast<std::int32_t>(key.y + dy)});
          if (other) visit(*other);
        }
      }
    }
  }
  return collect(cell_labels(g, sets, points.size()), num_cells, config);
}

// PCL's region growing: a breadth-first search by radius queries from each unlabelled point.
template <int Dim>
std::vector<Cluster> clusters_kdtree(std::span<const Point<Dim>> points, const ClusteringConfig& config) {
  const KdTree<Dim> tree(points);
  std::vector<std::uint32_t> label(points.size(), kNoLabel);
  std::vector<std::size_t> queue;
  std::vector<Neighbor> nbrs;
  std::uint32_t next = 0;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (label[seed] != kNoLabel || !points[seed].allFinite()) continue;
    label[seed] = next;
    queue.assign(1, seed);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      tree.radius(points[queue[head]], config.tolerance, nbrs, false);
      for (const Neighbor& nb : nbrs) {
        if (label[nb.index] != kNoLabel) continue;
        label[nb.index] = next;
        queue.push_back(nb.index);
      }
    }
    ++next;
  }
  return collect(label, next, config);
}

// Adaptive tolerance with the kd-tree: t_i = max(t0, alpha * |p_i|); a radius query of t_i from every point
// finds every pair with |p_i - p_j| <= max(t_i, t_j) from the side with the larger tolerance.
template <int Dim>
std::vector<Cluster> clusters_adaptive(std::span<const Point<Dim>> points, const ClusteringConfig& config) {
  const KdTree<Dim> tree(points);
  UnionFind sets(points.size());
  std::vector<Neighbor> nbrs;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const double t = std::max(config.tolerance, config.range_alpha * points[i].norm());
    tree.radius(points[i], t, nbrs, false);
    for (const Neighbor& nb : nbrs) sets.unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(nb.index));
  }
  std::vector<std::uint32_t> label(points.size(), kNoLabel);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) label[i] = sets.find(static_cast<std::uint32_t>(i));
  }
  return collect(label, points.size(), config);
}

template <int Dim>
std::vector<Cluster> clusters(std::span<const Point<Dim>> points, const ClusteringConfig& config) {
  config.validate();
  if (points.size() >= kNoLabel) throw std::invalid_argument("euclidean_clusters: too many points");
  if (points.empty()) return {};
  if (config.search == ClusterSearch::KdTree) {
    return config.range_alpha > 0.0 ? clusters_adaptive<Dim>(points, config) : clusters_kdtree<Dim>(points, config);
  }
  if (config.range_alpha > 0.0) {
    if constexpr (Dim == 3) {
      return clusters_adaptive_grid(points, config, 3);
    } else {
      std::vector<Vec3> flat(points.size());
      for (std::size_t i = 0; i < points.size(); ++i) flat[i] = Vec3(points[i].x(), points[i].y(), 0.0);
      return clusters_adaptive_grid(flat, config, 2);
    }
  }
  if constexpr (Dim == 3) {
    return clusters_grid_columns(points, config);
  } else {
    return clusters_grid<Dim>(points, config);
  }
}

}  // namespace

std::vector<Cluster> euclidean_clusters(std::span<const Vec3> points, const ClusteringConfig& config) {
  if (config.space == ClusterSpace::Xyz) return clusters<3>(points, config);
  std::vector<Vec2> xy(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    // A point with a non-finite z is no more usable in bird's-eye view than in 3D.
    xy[i] = points[i].allFinite() ? Vec2(points[i].head<2>()) : Vec2::Constant(std::nan(""));
  }
  return clusters<2>(xy, config);
}

std::vector<Cluster> euclidean_clusters(std::span<const Vec2> points, const ClusteringConfig& config) {
  return clusters<2>(points, config);
}

}  // namespace liotrack
