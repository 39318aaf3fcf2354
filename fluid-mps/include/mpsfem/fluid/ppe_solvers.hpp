// Linear solvers for the pressure Poisson system, behind one small interface so the
// step does not care which one runs. The iterative ones warm-start from x.
#pragma once

#include "mpsfem/fluid/pressure_poisson.hpp"

#include <memory>
#include <string>
#include <vector>

namespace mpsfem::fluid {

struct SolveReport {
  int iterations = 0;     // 1 for a direct solve
  double residual = 0.0;  // |b - A x| / |b|
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual const char* name() const = 0;
  // Solves A x = b; x holds the initial guess on entry.
  virtual SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
};

// "cg-ic" (conjugate gradients, incomplete Cholesky), "cg-jacobi", "cholmod" (supernodal LLT).
const std::vector<std::string>& pressure_solver_names();
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance, int max_iterations);

double relative_residual(const SparseMatrix& a, const Eigen::VectorXd& b, const Eigen::VectorXd& x);

}  // namespace mpsfem::fluid
