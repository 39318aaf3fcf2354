// Linear solvers for the pressure Poisson system, behind one small interface so the
// step does not care which one runs. The iterative ones warm-start from x.
#pragma once

#include "mpsfem/fluid/pressure_poisson.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace mpsfem::fluid {

struct SolveReport {
  int iterations = 0;     // 1 for a direct solve
  double residual = 0.0;  // |b - A x| / |b|
  double ms_setup = 0.0;  // of the solve: preconditioner set-up or factorisation (wall clock)
  bool fresh_setup = false;  // the preconditioner or factorisation was built for this solve (not kept from before)
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual const char* name() const = 0;
  // Solves A x = b; x holds the initial guess on entry.
  virtual SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  // Optional, before solve(): a stable id per unknown of the next system (Particles::id of each unknown's
  // particle, any non-negative integers that stay with a particle). A solver that keeps its preconditioner
  // across steps ("cg-amg") then maps it onto unknowns that were renumbered, added or dropped; without ids it
  // keeps it only while the numbering looks unchanged. Applies to the next solve() only.
  virtual void set_unknown_ids(std::span<const std::int64_t> ids) { (void)ids; }
};

// "cg-jacobi" (conjugate gradients, diagonal preconditioner), "cg-ic" (incomplete Cholesky),
// "cholmod" (supernodal LLT) and, where the build found hypre, "cg-amg" (conjugate gradients with a
// BoomerAMG V-cycle of a sparsified matrix as preconditioner, the hierarchy kept across steps while it
// stays good) and "cg-amg-fresh" (the former cg-amg: hypre's PCG with a BoomerAMG hierarchy of the full
// matrix set up anew every solve; the benchmark's reference).
const std::vector<std::string>& pressure_solver_names();
// The fastest one this build offers on the benchmark tanks: "cg-amg" where hypre was found, else "cg-jacobi".
const char* default_pressure_solver();
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance, int max_iterations);

double relative_residual(const SparseMatrix& a, const Eigen::VectorXd& b, const Eigen::VectorXd& x);

#ifdef MPSFEM_HAVE_HYPRE
std::unique_ptr<PressureSolver> make_hypre_amg_solver(double tolerance, int max_iterations);        // "cg-amg"
std::unique_ptr<PressureSolver> make_hypre_fresh_amg_solver(double tolerance, int max_iterations);  // "cg-amg-fresh"
// The hypre this build links, e.g. "hypre 2.26.0 with OpenMP" (Debian's: "... without OpenMP": the V-cycle runs on
// one thread), for benchmark headers.
const char* hypre_build();
#endif

}  // namespace mpsfem::fluid
