#include "mpsfem/structure/modal.hpp"

#include <algorithm>
#include <stdexcept>

namespace mpsfem::structure {

Modes natural_modes(const Eigen::SparseMatrix<double>& stiffness, const Eigen::SparseMatrix<double>& mass, int count) {
  const Eigen::MatrixXd K(stiffness), M(mass);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(K, M);
  if (solver.info() != Eigen::Success) throw std::runtime_error("modal analysis: eigensolver failed");
  const int n = std::min<int>(count, static_cast<int>(K.rows()));
  // Rigid-body modes may come out as tiny negative eigenvalues: clamp them to zero.
  Modes modes;
  modes.omega = solver.eigenvalues().head(n).cwiseMax(0.0).cwiseSqrt();
  modes.shapes = solver.eigenvectors().leftCols(n);
  return modes;
}

}  // namespace mpsfem::structure
