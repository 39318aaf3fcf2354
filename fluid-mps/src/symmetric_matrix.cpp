#include "mpsfem/fluid/symmetric_matrix.hpp"

#include <algorithm>

#include <omp.h>

namespace mpsfem::fluid {

void SymmetricUpper::assign(const SparseMatrix& a) {
  const int n = static_cast<int>(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  // Rows are sorted by column: a row's upper part is its tail from the first column >= the row.
  std::vector<int> first(static_cast<std::size_t>(n));
  outer_.assign(static_cast<std::size_t>(n) + 1, 0);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    first[i] = static_cast<int>(std::lower_bound(inner + outer[i], inner + outer[i + 1], i) - inner);
    outer_[i + 1] = outer[i + 1] - first[i];
  }
  for (int i = 0; i < n; ++i) outer_[i + 1] += outer_[i];
  inner_.resize(static_cast<std::size_t>(outer_[n]));
  value_.resize(static_cast<std::size_t>(outer_[n]));
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    std::copy(inner + first[i], inner + outer[i + 1], inner_.begin() + outer_[i]);
    std::copy(value + first[i], value + outer[i + 1], value_.begin() + outer_[i]);
  }

  const int bands = std::max(1, omp_get_max_threads());
  band_.assign(static_cast<std::size_t>(bands) + 1, n);
  band_[0] = 0;
  for (int t = 1; t < bands; ++t)
    band_[t] = static_cast<int>(std::lower_bound(outer_.begin(), outer_.end(),
                                                 static_cast<long long>(outer_[n]) * t / bands) -
                                outer_.begin());
  reach_.assign(static_cast<std::size_t>(bands), 0);
  spill_.resize(static_cast<std::size_t>(bands));
  for (int t = 0; t < bands; ++t) {
    int reach = band_[t + 1];
    for (int i = band_[t]; i < band_[t + 1]; ++i)
      if (outer_[i + 1] > outer_[i]) reach = std::max(reach, inner_[outer_[i + 1] - 1] + 1);
    reach_[t] = reach;
    spill_[t].assign(static_cast<std::size_t>(reach - band_[t + 1]), 0.0);
  }
}

void SymmetricUpper::multiply(const double* x, double* y) const {
  const int bands = static_cast<int>(reach_.size());
#pragma omp parallel
  {
#pragma omp for schedule(static, 1)
    for (int t = 0; t < bands; ++t) {
      const int lo = band_[t], hi = band_[t + 1];
      double* spill = spill_[t].data() - hi;  // indexed by row
      std::fill(y + lo, y + hi, 0.0);
      std::fill(spill_[t].begin(), spill_[t].end(), 0.0);
      for (int i = lo; i < hi; ++i) {
        const double xi = x[i];
        double sum = 0.0;
        int e = outer_[i];
        if (e < outer_[i + 1] && inner_[e] == i) sum += value_[e++] * xi;  // the diagonal
        for (; e < outer_[i + 1]; ++e) {
          const int j = inner_[e];
          sum += value_[e] * x[j];
          (j < hi ? y[j] : spill[j]) += value_[e] * xi;
        }
        y[i] += sum;
      }
    }
    // Then band t adds every earlier band's spill that lands in its rows.
#pragma omp for schedule(static, 1)
    for (int t = 0; t < bands; ++t)
      for (int s = 0; s < t; ++s)
        for (int j = std::max(band_[t], band_[s + 1]); j < std::min(band_[t + 1], reach_[s]); ++j)
          y[j] += spill_[s][static_cast<std::size_t>(j - band_[s + 1])];
  }
}

}  // namespace mpsfem::fluid
