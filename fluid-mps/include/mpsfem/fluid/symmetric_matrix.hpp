// The upper triangle of a symmetric sparse matrix and its matrix-vector product. The product reads each
// off-diagonal entry once for both of its places, so it streams half the bytes of the full matrix: the pressure
// matrix (47 nonzeros per row at a Laplacian radius of 4 l0) does not fit in cache at benchmark sizes, and the
// conjugate gradients' products are bound by memory traffic.
#pragma once

#include "mpsfem/fluid/pressure_poisson.hpp"

#include <vector>

namespace mpsfem::fluid {

class SymmetricUpper {
 public:
  // Keeps the diagonal and the entries right of it of a (square, symmetric: only its upper triangle is read).
  void assign(const SparseMatrix& a);
  // y = A x, on all OpenMP threads (bands of rows with equal entry counts).
  void multiply(const double* x, double* y) const;
  int rows() const { return static_cast<int>(outer_.size()) - 1; }

 private:
  std::vector<int> outer_, inner_;
  std::vector<double> value_;
  // Band t holds rows band_[t] .. band_[t + 1]; its transposed entries reach rows up to reach_[t] (exclusive),
  // and those beyond the band go to spill_[t] (offset band_[t + 1]), added to y after every band is done.
  std::vector<int> band_, reach_;
  mutable std::vector<std::vector<double>> spill_;
};

}  // namespace mpsfem::fluid
