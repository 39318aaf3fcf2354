#include "mpsfem/fluid/ppe_solvers.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

#include <chrono>
#include <stdexcept>

namespace mpsfem::fluid {

double relative_residual(const SparseMatrix& a, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  const double norm_b = b.norm();
  return norm_b > 0.0 ? (b - a * x).norm() / norm_b : (a * x).norm();
}

namespace {

double ms_since(std::chrono::steady_clock::time_point begin) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
}

// Lower|Upper with a row-major matrix lets Eigen run the products on all OpenMP threads.
template <class Preconditioner>
class ConjugateGradientSolver final : public PressureSolver {
 public:
  ConjugateGradientSolver(const char* name, double tolerance, int max_iterations) : name_(name) {
    cg_.setTolerance(tolerance);
    cg_.setMaxIterations(max_iterations);
  }
  const char* name() const override { return name_; }
  SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    if (b.norm() == 0.0) {
      x.setZero();
      return {};
    }
    const auto begin = std::chrono::steady_clock::now();
    cg_.compute(a);
    const double ms_setup = ms_since(begin);
    x = cg_.solveWithGuess(b, x);
    return {static_cast<int>(cg_.iterations()), cg_.error(), ms_setup, true};
  }

 private:
  const char* name_;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
};

class CholmodSolver final : public PressureSolver {
 public:
  const char* name() const override { return "cholmod"; }
  SolveReport solve(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    // CHOLMOD wants compressed columns; the matrix is symmetric, so its CSR arrays already are.
    const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::ColMajor, int>> columns(
        a.rows(), a.cols(), a.nonZeros(), a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr());
    const auto begin = std::chrono::steady_clock::now();
    llt_.compute(columns);  // the pattern changes every step: analyse and factorise anew
    const double ms_setup = ms_since(begin);
    if (llt_.info() != Eigen::Success) throw std::runtime_error("CHOLMOD: the pressure matrix is not positive definite");
    x = llt_.solve(b);
    return {1, relative_residual(a, b, x), ms_setup, true};
  }

 private:
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::Lower> llt_;
};

}  // namespace

const std::vector<std::string>& pressure_solver_names() {
#ifdef MPSFEM_HAVE_HYPRE
  static const std::vector<std::string> names{"cg-jacobi", "cg-ic", "cholmod", "cg-amg-fresh", "cg-amg"};
#else
  static const std::vector<std::string> names{"cg-jacobi", "cg-ic", "cholmod"};
#endif
  return names;
}

const char* default_pressure_solver() {
#ifdef MPSFEM_HAVE_HYPRE
  return "cg-amg";
#else
  return "cg-jacobi";
#endif
}

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance, int max_iterations) {
  if (name == "cg-ic")
    return std::make_unique<ConjugateGradientSolver<Eigen::IncompleteCholesky<double, Eigen::Lower>>>(
        "cg-ic", tolerance, max_iterations);
  if (name == "cg-jacobi")
    return std::make_unique<ConjugateGradientSolver<Eigen::DiagonalPreconditioner<double>>>("cg-jacobi", tolerance,
                                                                                            max_iterations);
  if (name == "cholmod") return std::make_unique<CholmodSolver>();
#ifdef MPSFEM_HAVE_HYPRE
  if (name == "cg-amg") return make_hypre_amg_solver(tolerance, max_iterations);
  if (name == "cg-amg-fresh") return make_hypre_fresh_amg_solver(tolerance, max_iterations);
#endif
  throw std::invalid_argument("unknown pressure solver \"" + name + "\"");
}

}  // namespace mpsfem::fluid
