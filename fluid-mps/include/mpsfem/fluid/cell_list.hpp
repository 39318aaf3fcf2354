// Neighbour search: a cell list (particles bucketed into square cells by counting sort)
// and, built from it, a compressed neighbour list shared by every model. With a skin the list holds the pairs a
// little beyond the radii and serves the steps after it with fresh distances until a particle has moved half the
// skin (a Verlet list): at the paper's 2e-4 s the particles move a hundredth of a spacing per step.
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
  // The cell a position falls in (positions outside the box built on go to its border cells).
  int cell_of(const Vec2& at) const { return cell_y(at) * nx_ + cell_x(at); }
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

// For particle i, a row of neighbours in two runs: the near run (within the near radius) and then the far run (from
// the near radius to the far radius), each in increasing neighbour index, so that a model with a short radius scans
// only the near run and one that needs the neighbours in index order (the matrix assembly) merges the two instead of
// sorting. With a skin s the near run holds the pairs within near + s and the far run those from near - s to
// far + s: a pair near the near radius is in both, and each visit takes it from the run its present distance puts
// it in. A row stays in the storage of the thread that found it (one buffer per thread, kept between builds for
// its capacity): copying the rows into one array took a second copy of the list's memory and its time.
class NeighbourList {
 public:
  // The pairs within near_radius + skin and far_radius + skin (the cells at least (far_radius + skin) / 2 wide).
  void build(const std::vector<Vec2>& positions, const CellList& cells, double near_radius, double far_radius,
             double skin = 0.0);
  // Whether the list still holds every pair within the radii: the same particles, none more than skin / 2 from
  // where it was when the list was built (two particles that close in by the skin between them stay covered).
  bool covers(const std::vector<Vec2>& positions) const;
  // The distances of the listed pairs at these positions (computed as build() does, so bit for bit the same).
  void refresh(const std::vector<Vec2>& positions);

  // fn(j, r) for each neighbour j != i with r < re: those within the near radius first, then the others, each in
  // increasing j. That is the order of a list without a skin built where the particles are now, so a skin changes
  // no sum.
  template <class Fn>
  void for_each(int i, double re, Fn&& fn) const {
    const Row row = rows_[i];  // a copy: fn may write through pointers the compiler cannot tell from it
    const int* index = storage_[row.thread].index.data();
    const double* distance = storage_[row.thread].distance.data();
    if (re <= near_radius_) {
      for (int k = row.begin; k < row.near_end; ++k)
        if (distance[k] < re) fn(index[k], distance[k]);
      return;
    }
    for (int k = row.begin; k < row.near_end; ++k)
      if (distance[k] < near_radius_) fn(index[k], distance[k]);
    for (int k = row.near_end; k < row.end; ++k)
      if (distance[k] >= near_radius_ && distance[k] < re) fn(index[k], distance[k]);
  }

  // fn(j, r) for each neighbour j != i with r < re, in increasing j: the near and far runs merged.
  template <class Fn>
  void for_each_in_index_order(int i, double re, Fn&& fn) const {
    if (re <= near_radius_) return for_each(i, re, fn);
    const Row row = rows_[i];  // a copy: fn may write through pointers the compiler cannot tell from it
    const int* index = storage_[row.thread].index.data();
    const double* distance = storage_[row.thread].distance.data();
    int a = row.begin, b = row.near_end;
    const int a_end = row.near_end, b_end = row.end;
    while (a < a_end || b < b_end) {
      const bool from_near = b == b_end || (a < a_end && index[a] < index[b]);
      const int k = from_near ? a++ : b++;
      const double r = distance[k];
      if (from_near ? r < near_radius_ : r >= near_radius_ && r < re) fn(index[k], r);
    }
  }

  std::size_t pairs() const;
  std::size_t bytes() const;

 private:
  // Particle i's row: storage_[thread] entries begin .. near_end (the near run) and near_end .. end (the far run).
  struct Row {
    int thread, begin, near_end, end;
  };
  struct Storage {
    std::vector<int> index;
    std::vector<double> distance;
  };
  double near_radius_ = 0.0, skin_ = 0.0;
  std::vector<Vec2> built_at_;
  std::vector<Row> rows_;
  std::vector<Storage> storage_;
};

}  // namespace mpsfem::fluid
