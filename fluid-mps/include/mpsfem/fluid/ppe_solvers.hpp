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
  double ms_setup = 0.0;  // of the solve: preconditioner set-up or factorisation (wall clock)
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual const char* name() const = 0;
  // Solves A x = b; x holds the initial guess on entry.
  virtual SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
};

// "cg-jacobi" (conjugate gradients, diagonal preconditioner), "cg-ic" (incomplete Cholesky),
// "cholmod" (supernodal LLT) and, where the build found hypre, "cg-amg" (hypre's PCG with a
// BoomerAMG V-cycle as preconditioner).
const std::vector<std::string>& pressure_solver_names();
// The fastest one this build offers on the benchmark tanks: "cg-amg" where hypre was found, else "cg-jacobi".
const char* default_pressure_solver();
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance, int max_iterations);

double relative_residual(const SparseMatrix& a, const Eigen::VectorXd& b, const Eigen::VectorXd& x);

#ifdef MPSFEM_HAVE_HYPRE
std::unique_ptr<PressureSolver> make_hypre_amg_solver(double tolerance, int max_iterations);
#endif

}  // namespace mpsfem::fluid
