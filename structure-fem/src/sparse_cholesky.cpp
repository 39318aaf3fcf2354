#include "mpsfem/structure/sparse_cholesky.hpp"

#include <Eigen/CholmodSupport>
#include <stdexcept>

namespace mpsfem::structure {

struct SparseCholesky::Impl {
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> cholmod;
  Eigen::Index analysed_nonzeros = -1;
  Eigen::Index analysed_size = -1;
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& matrix) {
  // Assembled matrices of one model always share a pattern; a changed size or
  // nonzero count means a new pattern and a fresh symbolic analysis.
  if (matrix.rows() != impl_->analysed_size || matrix.nonZeros() != impl_->analysed_nonzeros) {
    impl_->cholmod.analyzePattern(matrix);
    impl_->analysed_size = matrix.rows();
    impl_->analysed_nonzeros = matrix.nonZeros();
  }
  impl_->cholmod.factorize(matrix);
  if (impl_->cholmod.info() != Eigen::Success)
    throw std::runtime_error("CHOLMOD: matrix is not positive definite (is every body supported?)");
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& rhs) const {
  Eigen::VectorXd x = impl_->cholmod.solve(rhs);
  if (impl_->cholmod.info() != Eigen::Success) throw std::runtime_error("CHOLMOD: solve failed");
  return x;
}

}  // namespace mpsfem::structure
