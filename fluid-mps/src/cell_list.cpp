#include "mpsfem/fluid/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
    cell[i] = cell_y(positions[i]) * nx_ + cell_x(positions[i]);
    ++start_[cell[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  sorted_.resize(positions.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) sorted_[fill[cell[i]]++] = i;
}

void NeighbourList::build(const std::vector<Vec2>& positions, const CellList& cells, double near_radius,
                          double far_radius) {
  near_radius_ = near_radius;
  const int n = static_cast<int>(positions.size());
  offset_.assign(n + 1, 0);
  near_end_.assign(n, 0);
  const double far2 = far_radius * far_radius, near2 = near_radius * near_radius;

  // Two passes (count, then fill) so that every thread writes its own rows without locks.
  std::vector<int> near_count(n);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    int near = 0, all = 0;
    cells.for_each_candidate(positions[i], [&](int j) {
      const double r2 = (positions[j] - positions[i]).squaredNorm();
      if (j == i || r2 >= far2) return;
      ++all;
      near += r2 < near2;
    });
    offset_[i + 1] = all;
    near_count[i] = near;
  }
  for (int i = 0; i < n; ++i) offset_[i + 1] += offset_[i];
  index_.resize(offset_[n]);
  distance_.resize(offset_[n]);

#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    int front = offset_[i], back = offset_[i] + near_count[i];
    near_end_[i] = back;
    cells.for_each_candidate(positions[i], [&](int j) {
      const double r2 = (positions[j] - positions[i]).squaredNorm();
      if (j == i || r2 >= far2) return;
      const int k = r2 < near2 ? front++ : back++;
      index_[k] = j;
      distance_[k] = std::sqrt(r2);
    });
  }
}

std::size_t NeighbourList::bytes() const {
  return offset_.capacity() * sizeof(int) + near_end_.capacity() * sizeof(int) + index_.capacity() * sizeof(int) +
         distance_.capacity() * sizeof(double);
}

}  // namespace mpsfem::fluid
