#include "mpsfem/fluid/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

namespace mpsfem::fluid {

int CellList::cell_x(const Vec2& at) const {
  return std::clamp(static_cast<int>((at.x() - origin_.x()) * inverse_size_), 0, nx_ - 1);
}
int CellList::cell_y(const Vec2& at) const {
  return std::clamp(static_cast<int>((at.y() - origin_.y()) * inverse_size_), 0, ny_ - 1);
}

void CellList::build(const std::vector<Vec2>& positions, double cell_size) {
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::max());
  Vec2 hi = Vec2::Constant(std::numeric_limits<double>::lowest());
  for (const Vec2& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (positions.empty()) lo = hi = Vec2::Zero();
  origin_ = lo;
  inverse_size_ = 1.0 / cell_size;
  nx_ = static_cast<int>((hi.x() - lo.x()) * inverse_size_) + 1;
  ny_ = static_cast<int>((hi.y() - lo.y()) * inverse_size_) + 1;

  const int n = static_cast<int>(positions.size());
  std::vector<int> cell(positions.size());
  start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (int i = 0; i < n; ++i) {
    cell[i] = cell_of(positions[i]);
    ++start_[cell[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  sorted_.resize(positions.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) sorted_[fill[cell[i]]++] = i;
}

void CellList::block_members(int c, int reach, std::vector<int>& out) const {
  out.clear();
  const int cx = c % nx_, cy = c / nx_;
  for (int y = std::max(cy - reach, 0); y <= std::min(cy + reach, ny_ - 1); ++y) {
    const int row = y * nx_;
    const int first = row + std::max(cx - reach, 0), last = row + std::min(cx + reach, nx_ - 1);
    out.insert(out.end(), sorted_.begin() + start_[first], sorted_.begin() + start_[last + 1]);
  }
  // Each cell's run is in increasing index, and after a reordering by cell so is the whole block; between
  // reorderings only the few particles that changed cells are out of place, so an insertion sort is near linear.
  for (auto k = out.begin() + 1; k < out.end(); ++k)
    if (*k < *(k - 1)) std::rotate(std::upper_bound(out.begin(), k, *k), k, k + 1);
}

namespace {

// Empties a thread's storage for a new build, with room for 10% more than it held: a thread's share (a contiguous
// range of particles) changes little from one build to the next, and growing by doubling instead left up to twice
// the memory the list needs (a wave tank's peak memory grew with the number of builds).
template <class Storage>
void fit_capacity(Storage& s) {
  const std::size_t wanted = s.index.size() + s.index.size() / 10;
  if (s.index.capacity() > wanted + wanted / 4) {
    decltype(s.index)().swap(s.index);
    decltype(s.distance)().swap(s.distance);
  }
  s.index.clear();
  s.distance.clear();
  s.index.reserve(wanted);
  s.distance.reserve(wanted);
}

}  // namespace

void NeighbourList::build(const std::vector<Vec2>& positions, const CellList& cells, double near_radius,
                          double far_radius, double skin) {
  near_radius_ = near_radius;
  skin_ = skin;
  built_at_ = positions;
  const int n = static_cast<int>(positions.size());
  const int reach = static_cast<int>(std::ceil((far_radius + skin) / cells.cell_size() - 1e-9));
  const double far2 = (far_radius + skin) * (far_radius + skin), near_outer = near_radius + skin,
               far_inner = near_radius - skin;
  rows_.resize(n);
  storage_.resize(static_cast<std::size_t>(omp_get_max_threads()));

  // Particle by particle in index order, each thread a contiguous range, so that each thread's storage holds its
  // rows in index order and the models' loops over the particles read the list front to back (rows in cell order
  // instead: the particles that changed cells since the last reordering sent every loop jumping, and the loops over
  // the near run took 1.7-2.4 times as long). The candidates of a cell (coordinates side by side, in index order)
  // are gathered once for a run of particles in that cell: after a reordering by cell, a cell's particles are
  // consecutive. Half the candidates of a block lie beyond the radius, so a branch per candidate is mispredicted
  // half the time: the distances are computed for all of them first and the rows filled by stores that advance a
  // count by the test's outcome (27% less CPU than a branch per candidate and run, 80k particles of a wave tank).
#pragma omp parallel
  {
    const int thread = omp_get_thread_num();
    Storage& mine = storage_[static_cast<std::size_t>(thread)];
    fit_capacity(mine);
    std::vector<int> candidates, within;
    std::vector<double> cx, cy, r;
    int gathered = -1;  // the cell whose candidates are in candidates, cx, cy
    int m = 0;
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      const int c = cells.cell_of(positions[i]);
      if (c != gathered) {
        cells.block_members(c, reach, candidates);
        m = static_cast<int>(candidates.size());
        cx.resize(m);
        cy.resize(m);
        r.resize(m);
        within.resize(m);
        for (int k = 0; k < m; ++k) {
          cx[k] = positions[candidates[k]].x();
          cy[k] = positions[candidates[k]].y();
        }
        gathered = c;
      }
      const double xi = positions[i].x(), yi = positions[i].y();
      for (int k = 0; k < m; ++k) {
        const double dx = cx[k] - xi, dy = cy[k] - yi;
        r[k] = dx * dx + dy * dy;  // squared here, the distance below for those within
      }
      int found = 0;
      for (int k = 0; k < m; ++k) {
        within[found] = k;
        found += (r[k] < far2) & (candidates[k] != i);
      }
      const std::size_t start = mine.index.size();
      mine.index.resize(start + 2 * static_cast<std::size_t>(found));
      mine.distance.resize(start + 2 * static_cast<std::size_t>(found));
      int* row_index = mine.index.data() + start;
      double* row_distance = mine.distance.data() + start;
      // Near or far by the distance itself, as the visits tell them apart (not by r2 against near^2).
      int near = 0;
      for (int q = 0; q < found; ++q) {
        const int k = within[q];
        r[k] = std::sqrt(r[k]);
        row_index[near] = candidates[k];
        row_distance[near] = r[k];
        near += r[k] < near_outer;
      }
      int count = near;
      for (int q = 0; q < found; ++q) {
        const int k = within[q];
        row_index[count] = candidates[k];
        row_distance[count] = r[k];
        count += r[k] >= far_inner;
      }
      mine.index.resize(start + static_cast<std::size_t>(count));
      mine.distance.resize(start + static_cast<std::size_t>(count));
      const int begin = static_cast<int>(start);
      rows_[i] = {thread, begin, begin + near, begin + count};
    }
  }
}

bool NeighbourList::covers(const std::vector<Vec2>& positions) const {
  if (skin_ <= 0.0 || positions.size() != built_at_.size()) return false;
  const double limit2 = 0.25 * skin_ * skin_;
  const int n = static_cast<int>(positions.size());
  double moved2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : moved2)
  for (int i = 0; i < n; ++i) moved2 = std::max(moved2, (positions[i] - built_at_[i]).squaredNorm());
  return moved2 <= limit2;
}

void NeighbourList::refresh(const std::vector<Vec2>& positions) {
  const int n = static_cast<int>(positions.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const Vec2 ri = positions[i];
    const Row& row = rows_[i];
    const int* index = storage_[row.thread].index.data();
    double* distance = storage_[row.thread].distance.data();
    for (int k = row.begin; k < row.end; ++k) distance[k] = std::sqrt((positions[index[k]] - ri).squaredNorm());
  }
}

std::size_t NeighbourList::pairs() const {
  std::size_t total = 0;
  for (const Row& row : rows_) total += static_cast<std::size_t>(row.end - row.begin);
  return total;
}

std::size_t NeighbourList::bytes() const {
  std::size_t storage_bytes = 0;
  for (const Storage& s : storage_) storage_bytes += s.index.capacity() * sizeof(int) + s.distance.capacity() * sizeof(double);
  return built_at_.capacity() * sizeof(Vec2) + rows_.capacity() * sizeof(Row) + storage_bytes;
}

}  // namespace mpsfem::fluid
