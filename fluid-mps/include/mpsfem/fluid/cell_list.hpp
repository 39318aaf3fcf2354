// Neighbour search: a cell list (particles bucketed into square cells by counting sort)
// and, built from it once per step, a compressed neighbour list shared by every model.
#pragma once

#include "mpsfem/fluid/particles.hpp"

#include <algorithm>
#include <vector>

namespace mpsfem::fluid {

class CellList {
 public:
  void build(const std::vector<Vec2>& positions, double cell_size);

  // fn(j) for every particle in the 3 x 3 cells around `at` (candidates within one cell size).
  template <class Fn>
  void for_each_candidate(const Vec2& at, Fn&& fn) const {
    const int cx = cell_x(at), cy = cell_y(at);
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
      const int row = y * nx_;
      const int first = row + std::max(cx - 1, 0), last = row + std::min(cx + 1, nx_ - 1);
      for (int k = start_[first]; k < start_[last + 1]; ++k) fn(sorted_[k]);
    }
  }

  // Particle indices ordered cell by cell: the locality-friendly order for reordering.
  const std::vector<int>& order() const { return sorted_; }

 private:
  int cell_x(const Vec2& at) const;
  int cell_y(const Vec2& at) const;

  Vec2 origin_ = Vec2::Zero();
  double inverse_size_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_;   // cell c holds sorted_[start_[c] .. start_[c + 1])
  std::vector<int> sorted_;
};

// For particle i, neighbours offset[i] .. offset[i+1] (all within the far radius), of
// which offset[i] .. near_end[i] lie within the near radius: a model with a short radius
// scans only those.
class NeighbourList {
 public:
  void build(const std::vector<Vec2>& positions, const CellList& cells, double near_radius, double far_radius);

  // fn(j, r) for each neighbour j != i with r < re.
  template <class Fn>
  void for_each(int i, double re, Fn&& fn) const {
    const int end = re <= near_radius_ ? near_end_[i] : offset_[i + 1];
    for (int k = offset_[i]; k < end; ++k)
      if (distance_[k] < re) fn(index_[k], distance_[k]);
  }

  std::size_t pairs() const { return index_.size(); }
  std::size_t bytes() const;

 private:
  double near_radius_ = 0.0;
  std::vector<int> offset_;
  std::vector<int> near_end_;
  std::vector<int> index_;
  std::vector<double> distance_;
};

}  // namespace mpsfem::fluid
