// Sparse Cholesky factor of a symmetric positive definite matrix through SuiteSparse
// CHOLMOD. The symbolic analysis is kept, so refactorising a matrix with the same
// sparsity pattern (Newton tangents) only redoes the numeric part.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <memory>

namespace mpsfem::structure {

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  // Throws std::runtime_error when the matrix is not positive definite.
  void factorize(const Eigen::SparseMatrix<double>& matrix);
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpsfem::structure
