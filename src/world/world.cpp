// Building a World: primitives from the config, then the uniform-grid index over their boxes.
#include "fleetform/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fleetform::world {

namespace {

struct Box {
  Vec2 lo, hi;
};

constexpr int kMaxCellsPerAxis = 1024;

}  // namespace

World::World(const WorldConfig& config, std::optional<GridMap> map, double index_cell_m)
    : config_(config), map_(std::move(map)) {
  ConfigErrors errors = validate(config);
  require(errors, std::isfinite(index_cell_m) && index_cell_m >= 0.0, "index_cell",
          "must be >= 0 and finite");
  if (!errors.empty()) {
    std::string message = "invalid world:";
    for (const ConfigError& e : errors) message += "\n  " + e.key + ": " + e.message;
    throw std::invalid_argument(message);
  }
  if (map_ && map_->empty()) map_.reset();
  for (const ObstacleConfig& o : config.obstacles) {
    switch (o.kind) {
      case ObstacleKind::disc:
        discs_.push_back({o.center, o.radius_m});
        break;
      case ObstacleKind::polygon: {
        const int id = static_cast<int>(polygons_.size());
        polygons_.push_back({vertices_.size(), o.points.size()});
        for (std::size_t i = 0; i < o.points.size(); ++i) {
          vertices_.push_back(o.points[i]);
          segments_.push_back({o.points[i], o.points[(i + 1) % o.points.size()], 0.0});
          segment_polygon_.push_back(id);
        }
        break;
      }
      case ObstacleKind::wall:
        for (std::size_t i = 1; i < o.points.size(); ++i) {
          segments_.push_back({o.points[i - 1], o.points[i], 0.5 * o.thickness_m});
          segment_polygon_.push_back(-1);
        }
        break;
    }
  }
  build_index(index_cell_m);
}

void World::build_index(double cell_m) {
  std::vector<Box> boxes;  // per entry, in entry order: discs, segments, polygon areas
  std::vector<std::uint32_t> codes;
  for (std::size_t i = 0; i < discs_.size(); ++i) {
    const Vec2 r = Vec2::Constant(discs_[i].radius);
    boxes.push_back({discs_[i].center - r, discs_[i].center + r});
    codes.push_back(kDisc | static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    const Vec2 r = Vec2::Constant(s.radius);
    boxes.push_back({s.a.cwiseMin(s.b) - r, s.a.cwiseMax(s.b) + r});
    codes.push_back(kSegment | static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = 0; i < polygons_.size(); ++i) {
    Box b{vertices_[polygons_[i].first], vertices_[polygons_[i].first]};
    for (std::size_t k = 0; k < polygons_[i].count; ++k) {
      b.lo = b.lo.cwiseMin(vertices_[polygons_[i].first + k]);
      b.hi = b.hi.cwiseMax(vertices_[polygons_[i].first + k]);
    }
    boxes.push_back(b);
    codes.push_back(kArea | static_cast<std::uint32_t>(i));
  }
  if (boxes.empty()) {
    nx_ = ny_ = 0;
    return;
  }
  Box all = boxes[0];
  for (const Box& b : boxes) {
    all.lo = all.lo.cwiseMin(b.lo);
    all.hi = all.hi.cwiseMax(b.hi);
  }
  const Vec2 extent = (all.hi - all.lo).cwiseMax(Vec2::Constant(1e-9));
  if (cell_m <= 0.0) {
    // About one primitive per cell, but no cell smaller than a typical primitive box.
    double mean_size = 0.0;
    for (const Box& b : boxes) mean_size += (b.hi - b.lo).maxCoeff();
    mean_size /= static_cast<double>(boxes.size());
    cell_m = std::max(std::sqrt(extent.x() * extent.y() / static_cast<double>(boxes.size())),
                      0.5 * mean_size);
  }
  cell_m = std::max({cell_m, extent.x() / kMaxCellsPerAxis, extent.y() / kMaxCellsPerAxis, 1e-6});
  cell_ = cell_m;
  inv_cell_ = 1.0 / cell_m;
  lo_ = all.lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(extent.x() * inv_cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(extent.y() * inv_cell_)));
  // Counting sort of (cell, entry) pairs: entries of a cell stay in entry order (deterministic).
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0u);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t e = 0; e < boxes.size(); ++e) {
      const int x0 = cell_x(boxes[e].lo.x()), x1 = cell_x(boxes[e].hi.x());
      const int y0 = cell_y(boxes[e].lo.y()), y1 = cell_y(boxes[e].hi.y());
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
          if (pass == 0) {
            ++cell_start_[c + 1];
          } else {
            cell_entries_[cell_start_[c]++] = codes[e];
          }
        }
      }
    }
    if (pass == 0) {
      for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
      cell_entries_.resize(cell_start_.back());
    } else {
      for (std::size_t c = cell_start_.size() - 1; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
      cell_start_[0] = 0;
    }
  }
}

int World::cell_x(double x) const {
  // Clamped as a double first: a far query point must not overflow the int.
  return static_cast<int>(std::clamp(std::floor((x - lo_.x()) * inv_cell_), 0.0, nx_ - 1.0));
}

int World::cell_y(double y) const {
  return static_cast<int>(std::clamp(std::floor((y - lo_.y()) * inv_cell_), 0.0, ny_ - 1.0));
}

}  // namespace fleetform::world
