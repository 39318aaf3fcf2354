// The BoomerAMG solvers, on one process. hypre needs MPI: the first solver made initialises it as a
// singleton (no mpirun needed; the program stays a plain process) unless the program already did.
//
// "cg-amg": our conjugate gradients on the current matrix (Eigen's SpMV and our vector updates on all OpenMP
// threads), one BoomerAMG V-cycle per iteration as the preconditioner (on all threads where hypre was built with
// OpenMP, as ./mpsfem setup builds it; Debian's runs on one). Measured on the
// still tanks (fluid-mps/CASE.md, Benchmark), three choices make it several times cheaper than
// "cg-amg-fresh":
//  - the hierarchy is built on a sparsified copy of the matrix: the Laplacian's radius of 4 l0 gives
//    47 nonzeros per row, most of them weak (w = re/r - 1 is under a fifth of the nearest neighbour's
//    weight beyond about 2.3 l0); dropping those and adding them to the diagonal (row sums kept, still
//    symmetric, an M-matrix, SPD) leaves about 21 per row: set-up and V-cycle cost half, one more
//    iteration. Any fixed SPD preconditioner keeps CG exact: the operator stays the full matrix.
//  - forward hybrid Gauss-Seidel going down, backward going up: a symmetric V-cycle (as CG needs) at
//    half the smoothing of symmetric Gauss-Seidel on both legs, for at most one more iteration;
//  - the hierarchy is kept across steps while it stays good: the matrix changes slowly, a V-cycle of an
//    earlier matrix is still a fixed SPD preconditioner of the current one. It is mapped onto the current
//    unknowns by the ids of set_unknown_ids() (unknowns that are new get coupled Jacobi steps), or without ids
//    kept only while the dimension and a sample of the matrix rows are unchanged; it is rebuilt when
//    the iterations it costs beyond those of its best solve add up to more than its set-up took, and built
//    before every solve for a while where even one step made it too costly.
// The ParCSR matrix and vectors are filled directly (hypre's internal headers): the IJ interface took 30-50 ms
// per set-up at 38k unknowns, a third of the set-up.
#include "mpsfem/fluid/ppe_solvers.hpp"

// The C interface of MPI only (Open MPI's mpi.h otherwise pulls in its C++ bindings library).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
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

// One V-cycle per CG iteration, no residual norms, and the hierarchy tuned on the still tanks (about 47 nonzeros
// per row, Laplacian radius 4 l0; re-checked on the sparsified matrix of cg-amg, where a strength threshold of
// 0.25 or 0.4, no or two levels of aggressive coarsening, or Falgout coarsening all cost more): HMIS coarsening,
// extended+i interpolation of at most 4 entries per row, aggressive coarsening on the first level (wide stencils:
// the coarse grid is 1/16 of the fine one), strength threshold 0.5 (8 CG iterations to 1e-8 at 20k unknowns
// against 13 with the 2-D default 0.25, half the set-up time). The smoother is each solver's own.
void set_vcycle_options(HYPRE_Solver amg) {
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10);
  HYPRE_BoomerAMGSetInterpType(amg, 6);
  HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
  HYPRE_BoomerAMGSetAggNumLevels(amg, 1);
  HYPRE_BoomerAMGSetStrongThreshold(amg, 0.5);
  HYPRE_BoomerAMGSetNumSweeps(amg, 1);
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

// "cg-amg-fresh": hypre's PCG on an IJ copy of the matrix, a BoomerAMG hierarchy of the full matrix set up
// for every solve (symmetric Gauss-Seidel on both legs). The benchmark's reference for "cg-amg".
class FreshAmgSolver final : public PressureSolver {
 public:
  FreshAmgSolver(double tolerance, int max_iterations) : tolerance_(tolerance), max_iterations_(max_iterations) {
    ensure_runtime();
  }
  const char* name() const override { return "cg-amg-fresh"; }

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
    set_vcycle_options(o.amg);
    HYPRE_BoomerAMGSetRelaxType(o.amg, 6);  // symmetric Gauss-Seidel: keeps the V-cycle symmetric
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
    report.fresh_setup = true;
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


// On all OpenMP threads: Eigen runs its vector operations on one.
double parallel_dot(const double* x, const double* y, int n) {
  double sum = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : sum)
  for (int i = 0; i < n; ++i) sum += x[i] * y[i];
  return sum;
}

void parallel_copy(const double* from, double* to, int n) {
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) to[i] = from[i];
}

double ms_since(std::chrono::steady_clock::time_point begin) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
}

// Off-diagonals under this fraction of sqrt(m_i m_j) (m_i: the largest off-diagonal magnitude of row i) are
// dropped from the matrix the hierarchy is built on. 0.2 keeps the lattice neighbours to sqrt(5) l0 (weights
// down to 0.26 of the nearest); 0.1 (to 3 l0) costs 30% more per set-up and V-cycle for no fewer
// iterations, 0.35 (to sqrt(2) l0) takes 12 iterations instead of 8-9.
constexpr double kDropFraction = 0.2;

// One BoomerAMG V-cycle of a sparsified copy of one matrix, applied with a zero initial guess.
class AmgHierarchy {
 public:
  explicit AmgHierarchy(const SparseMatrix& a) : n_(static_cast<int>(a.rows())) {
    HYPRE_BigInt starts[2] = {0, static_cast<HYPRE_BigInt>(n_)};
    build_matrix(a, starts);
    check(HYPRE_ParVectorCreate(MPI_COMM_SELF, n_, starts, &rhs_), "ParVectorCreate");
    check(HYPRE_ParVectorInitialize(rhs_), "ParVectorInitialize");
    check(HYPRE_ParVectorCreate(MPI_COMM_SELF, n_, starts, &solution_), "ParVectorCreate");
    check(HYPRE_ParVectorInitialize(solution_), "ParVectorInitialize");

    check(HYPRE_BoomerAMGCreate(&amg_), "BoomerAMGCreate");
    set_vcycle_options(amg_);
    // Forward hybrid Gauss-Seidel down, backward up, Gaussian elimination on the coarsest grid: symmetric.
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 3, 1);
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 4, 2);
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 9, 3);
    check(HYPRE_BoomerAMGSetup(amg_, matrix_, rhs_, solution_), "BoomerAMGSetup");
  }
  ~AmgHierarchy() {
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    if (solution_) HYPRE_ParVectorDestroy(solution_);
    if (rhs_) HYPRE_ParVectorDestroy(rhs_);
    if (matrix_) HYPRE_ParCSRMatrixDestroy(matrix_);
  }
  AmgHierarchy(const AmgHierarchy&) = delete;
  AmgHierarchy& operator=(const AmgHierarchy&) = delete;

  int size() const { return n_; }
  double* rhs() { return data(rhs_); }
  const double* solution() { return data(solution_); }
  // solution = V-cycle(rhs).
  void apply() {
    std::memset(data(solution_), 0, sizeof(double) * static_cast<std::size_t>(n_));
    HYPRE_BoomerAMGSolve(amg_, matrix_, rhs_, solution_);  // one cycle: "not converged" is expected
    HYPRE_ClearAllErrors();
  }

 private:
  static double* data(HYPRE_ParVector v) {
    return hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(v)));
  }

  // The sparsified matrix straight into a ParCSR matrix: one process, so all of it is the "diag" block,
  // in hypre's layout with the diagonal entry first in each row.
  void build_matrix(const SparseMatrix& a, HYPRE_BigInt* starts) {
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    const double* value = a.valuePtr();
    std::vector<double> largest(static_cast<std::size_t>(n_), 0.0);
    std::vector<int> row_start(static_cast<std::size_t>(n_) + 1, 0);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n_; ++i) {
      double m = 0.0;
      for (int k = outer[i]; k < outer[i + 1]; ++k)
        if (inner[k] != i) m = std::max(m, std::abs(value[k]));
      largest[i] = m;
    }
    const double drop2 = kDropFraction * kDropFraction;
    auto kept = [&](int i, int k) {
      const int j = inner[k];
      return j != i && value[k] * value[k] >= drop2 * largest[i] * largest[j];  // symmetric in i, j
    };
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n_; ++i) {
      int count = 1;  // the diagonal
      for (int k = outer[i]; k < outer[i + 1]; ++k) count += kept(i, k);
      row_start[i + 1] = count;
    }
    for (int i = 0; i < n_; ++i) row_start[i + 1] += row_start[i];
    hypre_ParCSRMatrix* m = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, n_, n_, starts, starts, 0, row_start[n_], 0);
    if (!m || hypre_ParCSRMatrixInitialize(m) != 0) throw std::runtime_error("hypre: ParCSRMatrixInitialize failed");
    matrix_ = reinterpret_cast<HYPRE_ParCSRMatrix>(m);
    hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(m);
    HYPRE_Int* row = hypre_CSRMatrixI(diag);
    HYPRE_Int* column = hypre_CSRMatrixJ(diag);
    HYPRE_Complex* entry = hypre_CSRMatrixData(diag);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n_; ++i) {
      int at = row_start[i];
      row[i] = at;
      double diagonal = 0.0;  // own entry plus the dropped ones: row sums unchanged
      const int diagonal_at = at++;
      for (int k = outer[i]; k < outer[i + 1]; ++k) {
        if (kept(i, k)) {
          column[at] = inner[k];
          entry[at++] = value[k];
        } else {
          diagonal += value[k];
        }
      }
      column[diagonal_at] = i;
      entry[diagonal_at] = diagonal;
    }
    row[n_] = row_start[n_];
    hypre_ParCSRMatrixSetNumNonzeros(m);
    check(hypre_MatvecCommPkgCreate(m), "MatvecCommPkgCreate");
  }

  int n_;
  HYPRE_ParCSRMatrix matrix_ = nullptr;
  HYPRE_ParVector rhs_ = nullptr, solution_ = nullptr;
  HYPRE_Solver amg_ = nullptr;
};

class AmgCgSolver final : public PressureSolver {
 public:
  AmgCgSolver(double tolerance, int max_iterations) : tolerance_(tolerance), max_iterations_(max_iterations) {
    ensure_runtime();
  }
  const char* name() const override { return "cg-amg"; }

  void set_unknown_ids(std::span<const std::int64_t> ids) override {
    next_ids_.assign(ids.begin(), ids.end());
    have_next_ids_ = true;
  }

  SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    const bool have_ids = have_next_ids_ && next_ids_.size() == static_cast<std::size_t>(a.rows());
    have_next_ids_ = false;
    if (b.norm() == 0.0) {
      x.setZero();
      return {};
    }
    const auto begin = std::chrono::steady_clock::now();
    SolveReport report;
    const bool keep_mode = build_each_step_ == 0;
    if (!keep_mode) --build_each_step_;
    const bool reuse = hierarchy_ && !stale_ && keep_mode && (have_ids ? map_by_ids() : same_numbering(a));
    if (!reuse) rebuild(a, have_ids);
    age_ = reuse ? age_ + 1 : 0;
    if (!identity_map_) diagonal_ = a.diagonal();  // for the Jacobi steps on new unknowns
    report.ms_setup = ms_since(begin);
    report.fresh_setup = !reuse;

    // A kept hierarchy that has gone bad must not cost much more than a new one: past 1.5 times the
    // iterations of its best solve (and 3) it is rebuilt and CG goes on from where it is.
    const int reuse_limit = reuse && fresh_iterations_ > 0
                                ? std::min(max_iterations_, fresh_iterations_ + fresh_iterations_ / 2 + 3)
                                : max_iterations_;
    int fresh_iterations = 0;  // those with a hierarchy built for this system
    const bool converged = conjugate_gradients(a, b, x, reuse_limit, report.iterations);
    if (!reuse) fresh_iterations = report.iterations;
    if (!converged && reuse && report.iterations < max_iterations_) {
      const auto rebuild_begin = std::chrono::steady_clock::now();
      rebuild(a, have_ids);
      report.ms_setup += ms_since(rebuild_begin);
      report.fresh_setup = true;
      conjugate_gradients(a, b, x, max_iterations_ - report.iterations, fresh_iterations);
      report.iterations += fresh_iterations;
    }
    // Whether the kept hierarchy went bad one solve after its build (given up on in mid-solve, or already stale).
    bool failed_at_once = false;
    if (report.fresh_setup) {
      // After a rebuild in mid-solve the iterations left say nothing of the new hierarchy: the fewest of the
      // last hierarchy built before a solve stay the measure of a fresh one.
      if (!reuse) fresh_iterations_ = std::max(1, fresh_iterations);
      failed_at_once = reuse && age_ == 1;
      lost_iterations_ = 0;
      age_ = 0;
    } else {
      // Rebuild once the iterations this hierarchy costs beyond its best solve add up to one fresh solve's (the
      // best, not the first: a first solve from a poor start takes more). A set-up costs about that much: 4-9
      // iterations' time at 38k-77k unknowns (CASE.md). Counted in iterations, not in measured time, so that the
      // run's decisions do not depend on the machine's load and a resumed run takes the same ones.
      fresh_iterations_ = std::min(fresh_iterations_, std::max(1, report.iterations));
      lost_iterations_ += std::max(0, report.iterations - fresh_iterations_);
      stale_ = lost_iterations_ > fresh_iterations_;
      failed_at_once = stale_ && age_ == 1;
    }
    // Such a hierarchy will go bad as fast again: build one before each solve for a while, then try keeping one
    // again. (A wave tank, whose surface particles change every step, did this before its new unknowns got
    // coupled Jacobi steps: 20-30 iterations with a hierarchy one step old against 13-14 with a fresh one.)
    if (failed_at_once) build_each_step_ = kBuildEachStepFor;
    report.residual = std::sqrt(residual_squared_) / b.norm();  // the last solve's own check: no second product
    return report;
  }

 private:
  void rebuild(const SparseMatrix& a, bool have_ids) {
    hierarchy_.reset();  // free the old one first: at most one hierarchy in memory
    hierarchy_ = std::make_unique<AmgHierarchy>(a);
    stale_ = false;
    const int n = static_cast<int>(a.rows());
    old_of_new_.resize(static_cast<std::size_t>(n));
    std::iota(old_of_new_.begin(), old_of_new_.end(), 0);
    identity_map_ = true;
    // Where each id sits in the hierarchy, for mapping later systems onto it.
    slot_of_id_.clear();
    if (have_ids) {
      const std::int64_t largest = n > 0 ? *std::max_element(next_ids_.begin(), next_ids_.end()) : -1;
      slot_of_id_.assign(static_cast<std::size_t>(largest + 1), -1);
      for (int k = 0; k < n; ++k)
        if (next_ids_[k] >= 0) slot_of_id_[static_cast<std::size_t>(next_ids_[k])] = k;
    }
    // A sample of the sparsity pattern, to recognise the same numbering when no ids come.
    sampled_rows_.clear();
    sampled_columns_.clear();
    sampled_values_.clear();
    for (int r = 0; r < n; r += kSampleStride) {
      sampled_rows_.push_back(r);
      const int begin = a.outerIndexPtr()[r], end = a.outerIndexPtr()[r + 1];
      sampled_columns_.emplace_back(a.innerIndexPtr() + begin, a.innerIndexPtr() + end);
      sampled_values_.emplace_back(a.valuePtr() + begin, a.valuePtr() + end);
    }
  }

  // Maps the unknowns of the coming system (next_ids_) onto the hierarchy; false where too many are new.
  bool map_by_ids() {
    if (slot_of_id_.empty()) return false;  // built without ids
    const std::size_t n = next_ids_.size();
    old_of_new_.resize(n);
    new_unknowns_.clear();
    identity_map_ = n == static_cast<std::size_t>(hierarchy_->size());
    for (std::size_t k = 0; k < n; ++k) {
      const std::int64_t id = next_ids_[k];
      const int old = id >= 0 && static_cast<std::size_t>(id) < slot_of_id_.size() ? slot_of_id_[id] : -1;
      old_of_new_[k] = old;
      if (old < 0) new_unknowns_.push_back(static_cast<int>(k));
      identity_map_ = identity_map_ && old == static_cast<int>(k);
    }
    // Each new unknown only gets Jacobi steps: past 5% of them the hierarchy is no longer worth it.
    return new_unknowns_.size() * 20 <= n;
  }

  // Without ids: the same dimension and, on the sampled rows, nearly the same entries. A reordering of the
  // particles that shifts a block of the numbering by one keeps most column indices of a row but not the
  // values at them; particles that only moved keep both.
  bool same_numbering(const SparseMatrix& a) {
    if (a.rows() != hierarchy_->size() || !slot_of_id_.empty()) return false;
    std::size_t mismatched = 0;
    for (std::size_t s = 0; s < sampled_rows_.size(); ++s) {
      const int r = sampled_rows_[s];
      const int* column = a.innerIndexPtr() + a.outerIndexPtr()[r];
      const double* value = a.valuePtr() + a.outerIndexPtr()[r];
      const int length = a.outerIndexPtr()[r + 1] - a.outerIndexPtr()[r];
      const std::vector<int>& old_column = sampled_columns_[s];
      const std::vector<double>& old_value = sampled_values_[s];
      double change = 0.0, size = 0.0;
      std::size_t p = 0;
      int q = 0;
      while (p < old_column.size() || q < length) {  // both sorted: merge, a missing entry counts as 0
        if (q == length || (p < old_column.size() && old_column[p] < column[q])) change += std::abs(old_value[p++]);
        else if (p == old_column.size() || column[q] < old_column[p]) change += std::abs(value[q++]);
        else change += std::abs(value[q++] - old_value[p++]);
      }
      for (double v : old_value) size += std::abs(v);
      mismatched += change > 0.5 * size;
    }
    if (mismatched * 100 > sampled_rows_.size()) return false;  // over 1% of the sampled rows
    old_of_new_.resize(static_cast<std::size_t>(a.rows()));
    std::iota(old_of_new_.begin(), old_of_new_.end(), 0);
    identity_map_ = true;
    return true;
  }

  // z = M r: the V-cycle on the unknowns the hierarchy knows; on the new ones (a wave tank's surface particles
  // that became interior: about 0.2% of the unknowns per step) a Jacobi step before it and one after it, each
  // coupled to the neighbours through the rows of A (symmetric multiplicative Schwarz: M stays SPD, as the
  // diagonal dominance of A makes 2 D - A positive on them). Measured on the rigid plate at l0 = 0.015 m, 150
  // steps from t = 3.3 s: with uncoupled Jacobi steps a one-step-old hierarchy took 20-22 iterations against 13
  // with a fresh one, so one was built every other step; coupled, 15-18, and one is built every 10-15 steps.
  void precondition(const SparseMatrix& a, const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    double* in = hierarchy_->rhs();
    const int n = static_cast<int>(r.size());
    if (identity_map_) {
      parallel_copy(r.data(), in, n);
      hierarchy_->apply();
      parallel_copy(hierarchy_->solution(), z.data(), n);
      return;
    }
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    const double* value = a.valuePtr();
    std::memset(in, 0, sizeof(double) * static_cast<std::size_t>(hierarchy_->size()));
    for (int k = 0; k < n; ++k)
      if (old_of_new_[k] >= 0) in[old_of_new_[k]] = r[k];
    for (int j : new_unknowns_) {  // before: z_N = D^-1 r_N, and the known unknowns see it (A symmetric)
      z[j] = r[j] / diagonal_[j];
      for (int e = outer[j]; e < outer[j + 1]; ++e)
        if (old_of_new_[inner[e]] >= 0) in[old_of_new_[inner[e]]] -= value[e] * z[j];
    }
    hierarchy_->apply();
    const double* out = hierarchy_->solution();
    for (int k = 0; k < n; ++k)
      if (old_of_new_[k] >= 0) z[k] = out[old_of_new_[k]];
    for (int j : new_unknowns_) {  // after: z_N += D^-1 (r - A z)_N
      double row = 0.0;
      for (int e = outer[j]; e < outer[j + 1]; ++e) row += value[e] * z[inner[e]];
      z[j] += (r[j] - row) / diagonal_[j];
    }
  }

  // Preconditioned CG from x to |b - A x| <= tolerance |b| (checked on the recurrence residual, then on the
  // true one). Returns whether it converged; iterations counts the preconditioned steps. The vector updates run on
  // all OpenMP threads, as the SpMV does (Eigen's own are serial: about 1 ms of each 6.6 ms iteration at 77k
  // unknowns on 2 threads).
  bool conjugate_gradients(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, int limit,
                           int& iterations) {
    const double bound = tolerance_ * tolerance_ * b.squaredNorm();
    const int n = static_cast<int>(a.rows());
    r_.resize(n);
    z_.resize(n);
    p_.resize(n);
    q_.resize(n);
    double* r = r_.data();
    double* z = z_.data();
    double* p = p_.data();
    double* q = q_.data();
    double* xs = x.data();
    iterations = 0;
    for (int attempt = 0; attempt < 2; ++attempt) {  // a second pass only where the recurrence drifted
      r_.noalias() = a * x;  // Eigen runs a row-major SpMV on all OpenMP threads
      double rr = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : rr)
      for (int i = 0; i < n; ++i) {
        r[i] = b[i] - r[i];
        rr += r[i] * r[i];
      }
      residual_squared_ = rr;  // of the true residual b - A x
      if (rr <= bound) return true;
      if (iterations >= limit) return false;
      precondition(a, r_, z_);
      parallel_copy(z, p, n);
      double rz = parallel_dot(r, z, n);
      while (iterations < limit) {
        q_.noalias() = a * p_;
        const double alpha = rz / parallel_dot(p, q, n);
        rr = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : rr)
        for (int i = 0; i < n; ++i) {
          xs[i] += alpha * p[i];
          r[i] -= alpha * q[i];
          rr += r[i] * r[i];
        }
        ++iterations;
        if (rr <= bound) break;
        precondition(a, r_, z_);
        const double rz_next = parallel_dot(r, z, n);
        const double beta = rz_next / rz;
#pragma omp parallel for schedule(static)
        for (int i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
        rz = rz_next;
      }
    }
    r_.noalias() = a * x;
    residual_squared_ = (b - r_).squaredNorm();
    return residual_squared_ <= bound;
  }

  static constexpr int kSampleStride = 16;
  static constexpr int kBuildEachStepFor = 20;  // solves, before a kept hierarchy is tried again

  double tolerance_;
  int max_iterations_;
  std::unique_ptr<AmgHierarchy> hierarchy_;
  double residual_squared_ = 0.0;  // |b - A x|^2 at the end of the last conjugate_gradients
  bool stale_ = false;
  int fresh_iterations_ = 0;  // the fewest of a solve with this hierarchy
  int lost_iterations_ = 0;   // those it cost beyond fresh_iterations_ since
  int age_ = 0;               // solves since the one it was built for
  int build_each_step_ = 0;   // solves left that build their own hierarchy
  std::vector<std::int64_t> next_ids_;
  bool have_next_ids_ = false;
  std::vector<int> slot_of_id_;  // id -> unknown of the hierarchy, -1 for none
  std::vector<int> old_of_new_;  // unknown of this system -> unknown of the hierarchy, -1 for none
  std::vector<int> new_unknowns_;  // those of this system with none
  bool identity_map_ = true;
  std::vector<int> sampled_rows_;
  std::vector<std::vector<int>> sampled_columns_;
  std::vector<std::vector<double>> sampled_values_;
  Eigen::VectorXd diagonal_, r_, z_, p_, q_;
};

}  // namespace

const char* hypre_build() {
#ifdef HYPRE_USING_OPENMP
  return "hypre " HYPRE_RELEASE_VERSION " with OpenMP";
#else
  return "hypre " HYPRE_RELEASE_VERSION " without OpenMP";
#endif
}

std::unique_ptr<PressureSolver> make_hypre_amg_solver(double tolerance, int max_iterations) {
  return std::make_unique<AmgCgSolver>(tolerance, max_iterations);
}

std::unique_ptr<PressureSolver> make_hypre_fresh_amg_solver(double tolerance, int max_iterations) {
  return std::make_unique<FreshAmgSolver>(tolerance, max_iterations);
}

}  // namespace mpsfem::fluid
