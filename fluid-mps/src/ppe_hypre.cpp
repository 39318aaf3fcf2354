// "cg-amg": hypre's preconditioned conjugate gradients with one BoomerAMG V-cycle as the
// preconditioner, on one process. hypre needs MPI: the first solver made initialises it as a
// singleton (no mpirun needed; the program stays a plain process) unless the program already did.
#include "mpsfem/fluid/ppe_solvers.hpp"

// The C interface of MPI only (Open MPI's mpi.h otherwise pulls in its C++ bindings library).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpsfem::fluid {

namespace {

void check(HYPRE_Int code, const char* what) {
  if (code != 0) {
    HYPRE_ClearAllErrors();
    throw std::runtime_error(std::string("hypre: ") + what + " failed (error " + std::to_string(code) + ")");
  }
}

void finalize_runtime() {
  HYPRE_Finalize();
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

void ensure_runtime() {
  static std::once_flag once;
  std::call_once(once, [] {
    int initialized = 0;
    MPI_Initialized(&initialized);
    const bool ours = !initialized;
    if (ours && MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("hypre: MPI_Init failed");
    HYPRE_Init();
    if (ours) std::atexit(finalize_runtime);
  });
}

class HypreAmgSolver final : public PressureSolver {
 public:
  HypreAmgSolver(double tolerance, int max_iterations) : tolerance_(tolerance), max_iterations_(max_iterations) {
    ensure_runtime();
  }
  const char* name() const override { return "cg-amg"; }

  SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    if (b.norm() == 0.0) {
      x.setZero();
      return {};
    }
    const auto begin = std::chrono::steady_clock::now();
    const HYPRE_BigInt n = static_cast<HYPRE_BigInt>(a.rows());
    Objects o;
    check(HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &o.matrix), "IJMatrixCreate");
    check(HYPRE_IJMatrixSetObjectType(o.matrix, HYPRE_PARCSR), "IJMatrixSetObjectType");
    row_sizes_.resize(static_cast<std::size_t>(n));
    rows_.resize(static_cast<std::size_t>(n));
    for (HYPRE_BigInt r = 0; r < n; ++r) row_sizes_[r] = a.outerIndexPtr()[r + 1] - a.outerIndexPtr()[r];
    std::iota(rows_.begin(), rows_.end(), 0);
    check(HYPRE_IJMatrixSetRowSizes(o.matrix, row_sizes_.data()), "IJMatrixSetRowSizes");
    check(HYPRE_IJMatrixInitialize(o.matrix), "IJMatrixInitialize");
    // The CSR arrays of the compressed row-major matrix pass straight in.
    check(HYPRE_IJMatrixSetValues(o.matrix, static_cast<HYPRE_Int>(n), row_sizes_.data(), rows_.data(),
                                  a.innerIndexPtr(), a.valuePtr()),
          "IJMatrixSetValues");
    check(HYPRE_IJMatrixAssemble(o.matrix), "IJMatrixAssemble");
    HYPRE_ParCSRMatrix parcsr = nullptr;
    check(HYPRE_IJMatrixGetObject(o.matrix, reinterpret_cast<void**>(&parcsr)), "IJMatrixGetObject");

    HYPRE_ParVector rhs = make_vector(n, b.data(), o.rhs);
    HYPRE_ParVector solution = make_vector(n, x.data(), o.solution);

    check(HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &o.pcg), "PCGCreate");
    HYPRE_PCGSetTol(o.pcg, tolerance_);  // |r| / |b| < tol, as Eigen's CG
    HYPRE_PCGSetAbsoluteTol(o.pcg, 0.0);
    HYPRE_PCGSetTwoNorm(o.pcg, 1);
    HYPRE_PCGSetMaxIter(o.pcg, max_iterations_);
    HYPRE_PCGSetPrintLevel(o.pcg, 0);

    check(HYPRE_BoomerAMGCreate(&o.amg), "BoomerAMGCreate");
    HYPRE_BoomerAMGSetPrintLevel(o.amg, 0);
    HYPRE_BoomerAMGSetMaxIter(o.amg, 1);  // one V-cycle per CG iteration
    HYPRE_BoomerAMGSetTol(o.amg, 0.0);
    // Tuned on the still tanks (about 47 nonzeros per row, Laplacian radius 4 l0): a strength threshold of 0.5
    // and aggressive coarsening on the first level keep the hierarchy cheap (8 CG iterations to 1e-8 at 20k
    // unknowns against 13 with the 2-D default 0.25, half the set-up time).
    HYPRE_BoomerAMGSetCoarsenType(o.amg, 10);         // HMIS
    HYPRE_BoomerAMGSetInterpType(o.amg, 6);           // extended+i
    HYPRE_BoomerAMGSetPMaxElmts(o.amg, 4);
    HYPRE_BoomerAMGSetAggNumLevels(o.amg, 1);         // aggressive coarsening on the first level: wide stencils
    HYPRE_BoomerAMGSetStrongThreshold(o.amg, 0.5);
    HYPRE_BoomerAMGSetRelaxType(o.amg, 6);            // symmetric Gauss-Seidel: keeps the V-cycle symmetric
    HYPRE_BoomerAMGSetNumSweeps(o.amg, 1);
    check(HYPRE_PCGSetPrecond(o.pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                              reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup), o.amg),
          "PCGSetPrecond");
    check(HYPRE_ParCSRPCGSetup(o.pcg, parcsr, rhs, solution), "PCGSetup");
    SolveReport report;
    report.ms_setup = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
    const HYPRE_Int code = HYPRE_ParCSRPCGSolve(o.pcg, parcsr, rhs, solution);
    if (code != 0) HYPRE_ClearAllErrors();  // not converged: the residual check of the step judges it
    HYPRE_Int iterations = 0;
    HYPRE_PCGGetNumIterations(o.pcg, &iterations);
    check(HYPRE_IJVectorGetValues(o.solution, static_cast<HYPRE_Int>(n), rows_.data(), x.data()), "IJVectorGetValues");
    report.iterations = static_cast<int>(iterations);
    report.residual = relative_residual(a, b, x);
    return report;
  }

 private:
  // Owns the hypre objects of one solve; destroyed in reverse order of creation.
  struct Objects {
    HYPRE_IJMatrix matrix = nullptr;
    HYPRE_IJVector rhs = nullptr, solution = nullptr;
    HYPRE_Solver pcg = nullptr, amg = nullptr;
    Objects() = default;
    Objects(const Objects&) = delete;
    Objects& operator=(const Objects&) = delete;
    ~Objects() {
      if (amg) HYPRE_BoomerAMGDestroy(amg);
      if (pcg) HYPRE_ParCSRPCGDestroy(pcg);
      if (solution) HYPRE_IJVectorDestroy(solution);
      if (rhs) HYPRE_IJVectorDestroy(rhs);
      if (matrix) HYPRE_IJMatrixDestroy(matrix);
    }
  };

  HYPRE_ParVector make_vector(HYPRE_BigInt n, const double* values, HYPRE_IJVector& vector) {
    check(HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &vector), "IJVectorCreate");
    check(HYPRE_IJVectorSetObjectType(vector, HYPRE_PARCSR), "IJVectorSetObjectType");
    check(HYPRE_IJVectorInitialize(vector), "IJVectorInitialize");
    check(HYPRE_IJVectorSetValues(vector, static_cast<HYPRE_Int>(n), rows_.data(), values), "IJVectorSetValues");
    check(HYPRE_IJVectorAssemble(vector), "IJVectorAssemble");
    HYPRE_ParVector par = nullptr;
    check(HYPRE_IJVectorGetObject(vector, reinterpret_cast<void**>(&par)), "IJVectorGetObject");
    return par;
  }

  double tolerance_;
  int max_iterations_;
  std::vector<HYPRE_Int> row_sizes_;
  std::vector<HYPRE_BigInt> rows_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_hypre_amg_solver(double tolerance, int max_iterations) {
  return std::make_unique<HypreAmgSolver>(tolerance, max_iterations);
}

}  // namespace mpsfem::fluid
