// Neighbour search: a cell list (particles bucketed into square cells by counting sort)
// and, built from it once per step, a compressed neighbour list shared by every model.
#pragma once

#include "mpsfem/fluid/particles.hpp"

#include <algorithm>
#include <vector>

namespace mpsfem::fluid {

// The cell size for a neighbour search of this radius: half of it (measured on an 80k-particle tank, a 5 x 5 block
// of half-radius cells scans 30% fewer candidates than 3 x 3 cells of the radius and builds the list faster).
inline double search_cell_size(double radius) { return 0.5 * radius; }

class CellList {
 public:
  // Cells of cell_size; the neighbour list searches (2 reach + 1)^2 cells around each cell, reach = ceil(radius /
  // cell_size), so a cell of half the search radius scans 100 l0^2 for a 4 l0 radius instead of 144 l0^2.
  void build(const std::vector<Vec2>& positions, double cell_size);

  // Particle indices ordered cell by cell: the locality-friendly order for reordering.
  const std::vector<int>& order() const { return sorted_; }

  double cell_size() const { return 1.0 / inverse_size_; }
  int cell_count() const { return nx_ * ny_; }
  // The particles of cell c, in increasing index.
  const int* cell_begin(int c) const { return sorted_.data() + start_[c]; }
  const int* cell_end(int c) const { return sorted_.data() + start_[c + 1]; }
  // The particles of the cells within `reach` cells of cell c (every candidate of its members), in increasing index.
  void block_members(int c, int reach, std::vector<int>& out) const;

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
// scans only those. Each of the two runs is in increasing neighbour index, so a model that
// needs the neighbours in index order (the matrix assembly) merges them instead of sorting.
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

  // fn(j, r) for each neighbour j != i with r < re, in increasing j: the near and far runs merged.
  template <class Fn>
  void for_each_in_index_order(int i, double re, Fn&& fn) const {
    if (re <= near_radius_) return for_each(i, re, fn);
    int a = offset_[i], b = near_end_[i];
    const int a_end = near_end_[i], b_end = offset_[i + 1];
    while (a < a_end || b < b_end) {
      const int k = (b == b_end || (a < a_end && index_[a] < index_[b])) ? a++ : b++;
      if (distance_[k] < re) fn(index_[k], distance_[k]);
    }
  }

  std::size_t pairs() const { return index_.size(); }
  std::size_t bytes() const;

 private:
  double near_radius_ = 0.0;
  std::vector<int> offset_;
  std::vector<int> near_end_;
  std::vector<int> index_;
  std::vector<double> distance_;
  // Per thread, the rows it found (kept between builds for their capacity): one pass finds them, a copy places them.
  struct Scratch {
    std::vector<int> index;
    std::vector<double> distance;
  };
  std::vector<Scratch> scratch_;
  std::vector<int> thread_of_, scratch_start_;
};

}  // namespace mpsfem::fluid
