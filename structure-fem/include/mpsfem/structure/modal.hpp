// Natural modes: the generalised eigenproblem K phi = omega^2 M phi on the free dofs
// (dense; the beam models here have at most a few thousand dofs).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace mpsfem::structure {

struct Modes {
  Eigen::VectorXd omega;   // rad/s, ascending
  Eigen::MatrixXd shapes;  // one mass-normalised column per mode
};

Modes natural_modes(const Eigen::SparseMatrix<double>& stiffness, const Eigen::SparseMatrix<double>& mass, int count);

}  // namespace mpsfem::structure
