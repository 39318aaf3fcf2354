// Every pressure solver this build offers against CHOLMOD over consecutive steps of a collapsing
// water column: the iterative ones keep state between steps (warm starts; cg-amg keeps its AMG
// hierarchy and maps it through the particle reordering), so a wrong reuse would show up as a
// pressure that drifts away from the direct solution.
#include "mpsfem/fluid/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

namespace mpsfem::fluid {
namespace {

// Reordering every 4 steps and a column that spreads (the unknown set changes) over 24 steps.
const char* kCase = R"(
[fluid]
solver = "mps"
spacing = 0.01
reorder_every = 4
[fluid.ppe]
tolerance = 1e-10
[tank]
width = 0.3
height = 0.3
[[water.blocks]]
x = [0.0, 0.15]
y = [0.0, 0.2]
[time]
end = 1.0
dt = 5e-4
)";

std::vector<double> pressures_by_id(const Simulation& sim) {
  const Particles& p = sim.particles();
  std::vector<double> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) by_id[static_cast<std::size_t>(p.id[i])] = p.pressure[i];
  return by_id;
}

Simulation make(const std::string& solver) {
  auto file = cases::CaseFile::parse(kCase, "ppe_solvers.toml");
  Scene scene = read_scene(file);
  scene.fluid.ppe_solver = solver;
  return Simulation(scene.fluid, build_particles(scene));
}

TEST(PressureSolvers, AgreeWithCholmodOverConsecutiveSteps) {
  constexpr int kSteps = 24;
  Simulation reference = make("cholmod");
  std::vector<std::vector<double>> expected;
  for (int s = 0; s < kSteps; ++s) {
    reference.step(5e-4);
    expected.push_back(pressures_by_id(reference));
  }
  for (const std::string& name : pressure_solver_names()) {
    if (name == "cholmod") continue;
    Simulation sim = make(name);
    double worst = 0.0;
    for (int s = 0; s < kSteps; ++s) {
      const StepReport report = sim.step(5e-4);
      EXPECT_LT(report.ppe.residual, 1e-9) << name << " step " << s;
      const std::vector<double> p = pressures_by_id(sim);
      const double scale = *std::max_element(expected[s].begin(), expected[s].end());
      for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, std::abs(p[i] - expected[s][i]) / scale);
    }
    std::printf("%s: largest pressure difference to CHOLMOD over %d steps %.2e of the largest pressure\n", name.c_str(),
                kSteps, worst);
    // The trajectories differ only by the solver tolerance (1e-10 relative residual).
    EXPECT_LT(worst, 1e-6) << name;
  }
}

// A 5-point Laplacian on an n x n grid (Dirichlet all round), scaled symmetrically by 1 + spread * u with u
// uniform in [0, 1) from seed: SPD, and a different scaling makes an earlier AMG hierarchy a poor preconditioner.
SparseMatrix scaled_laplacian(int n, double spread, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> d(static_cast<std::size_t>(n * n));
  for (double& v : d) v = 1.0 + spread * uniform(random);
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int k = i * n + j;
      entries.emplace_back(k, k, 4.0 * d[k] * d[k]);
      auto link = [&](int other) { entries.emplace_back(k, other, -d[k] * d[other]); };
      if (i > 0) link(k - n);
      if (i + 1 < n) link(k + n);
      if (j > 0) link(k - 1);
      if (j + 1 < n) link(k + 1);
    }
  SparseMatrix a(n * n, n * n);
  a.setFromTriplets(entries.begin(), entries.end());
  return a;
}

#ifdef MPSFEM_HAVE_HYPRE
// The cg-amg solver keeps its hierarchy between solves; where even one solve later it needs more than half as many
// iterations again as a fresh one (a wave tank, whose free surface changes every step), it builds one before
// each solve for a while instead of solving with the old one first and rebuilding halfway.
TEST(PressureSolvers, AmgBuildsBeforeEachSolveWhereAKeptHierarchyFailsAtOnce) {
  constexpr int n = 60;
  auto solver = make_pressure_solver("cg-amg", 1e-8, 1000);
  std::vector<std::int64_t> ids(n * n);
  std::iota(ids.begin(), ids.end(), 0);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(n * n);
  std::vector<SolveReport> reports;
  for (unsigned step = 0; step < 4; ++step) {
    const SparseMatrix a = scaled_laplacian(n, 1.0, step);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n * n);
    solver->set_unknown_ids(ids);
    reports.push_back(solver->solve(a, b, x));
    EXPECT_LT((b - a * x).norm(), 1e-7 * b.norm()) << "solve " << step;
  }
  const int fresh = reports[0].iterations;
  // Solve 1 tried the kept hierarchy, gave up past 1.5 fresh + 3 iterations and rebuilt halfway.
  EXPECT_TRUE(reports[1].fresh_setup);
  EXPECT_GT(reports[1].iterations, fresh + fresh / 2 + 3);
  // Solves 2 and 3 built theirs first, and took about as many iterations as the first.
  for (int s = 2; s < 4; ++s) {
    EXPECT_TRUE(reports[s].fresh_setup) << "solve " << s;
    EXPECT_LE(reports[s].iterations, fresh + 2) << "solve " << s;
  }
}

// The 5-point Laplacian of the points of an n x n grid below row `rows` (p = 0 above and around), numbered row
// by row; ids are the grid indices.
std::pair<SparseMatrix, std::vector<std::int64_t>> grid_laplacian(int n, int rows) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < n; ++j) {
      const int k = i * n + j;
      entries.emplace_back(k, k, 4.0);
      if (i > 0) entries.emplace_back(k, k - n, -1.0);
      if (i + 1 < rows) entries.emplace_back(k, k + n, -1.0);
      if (j > 0) entries.emplace_back(k, k - 1, -1.0);
      if (j + 1 < n) entries.emplace_back(k, k + 1, -1.0);
    }
  SparseMatrix a(rows * n, rows * n);
  a.setFromTriplets(entries.begin(), entries.end());
  std::vector<std::int64_t> ids(static_cast<std::size_t>(rows * n));
  std::iota(ids.begin(), ids.end(), 0);
  return {a, ids};
}

// A free surface that rises by a row between two steps: the kept hierarchy knows none of that row's unknowns
// (1.7% of them). With coupled Jacobi steps on them it costs no more than 2 iterations beyond a fresh one's
// (measured: 15, as the fresh one; with uncoupled Jacobi steps 25).
TEST(PressureSolvers, AmgKeepsItsHierarchyWhereTheSurfaceRises) {
  constexpr int n = 60;
  auto kept = make_pressure_solver("cg-amg", 1e-8, 1000), fresh = make_pressure_solver("cg-amg", 1e-8, 1000);
  auto solve = [](PressureSolver& solver, const std::pair<SparseMatrix, std::vector<std::int64_t>>& system) {
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(system.first.rows());
    Eigen::VectorXd x = Eigen::VectorXd::Zero(system.first.rows());
    solver.set_unknown_ids(system.second);
    const SolveReport report = solver.solve(system.first, b, x);
    EXPECT_LT((b - system.first * x).norm(), 1e-7 * b.norm());
    return report;
  };
  solve(*kept, grid_laplacian(n, n - 1));
  const auto risen = grid_laplacian(n, n);
  const SolveReport with_kept = solve(*kept, risen), with_fresh = solve(*fresh, risen);
  EXPECT_FALSE(with_kept.fresh_setup);
  EXPECT_LE(with_kept.iterations, with_fresh.iterations + 2) << "fresh: " << with_fresh.iterations;
}
#endif

}  // namespace
}  // namespace mpsfem::fluid
