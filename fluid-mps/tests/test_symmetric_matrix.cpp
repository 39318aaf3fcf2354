// The upper-triangle product against Eigen's product of the full matrix, on 1 to 4 threads: banded rows (as
// the pressure matrix of particles reordered by cell), a few long-range entries whose transposed halves land
// several bands further on, an empty row and a row with no diagonal entry.
#include "mpsfem/fluid/symmetric_matrix.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <random>
#include <vector>

namespace mpsfem::fluid {
namespace {

SparseMatrix symmetric_test_matrix(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  auto add_pair = [&](int i, int j, double v) {
    entries.emplace_back(i, j, v);
    if (i != j) entries.emplace_back(j, i, v);
  };
  for (int i = 0; i < n; ++i) {
    if (i == n / 3) continue;                   // an empty row (and column)
    if (i != n / 2) add_pair(i, i, 4.0 + value(rng));  // row n/2 has no diagonal
    for (int d = 1; d <= 6 && i + d < n; ++d)
      if (i + d != n / 3) add_pair(i, i + d, value(rng));
  }
  for (int k = 0; k < 20; ++k) add_pair(k, n - 1 - 3 * k, value(rng));  // long range: first rows to last rows
  SparseMatrix a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  return a;
}

TEST(SymmetricUpper, ProductMatchesTheFullMatrixOnAnyThreadCount) {
  const int n = 997;
  const SparseMatrix a = symmetric_test_matrix(n);
  ASSERT_EQ((a - SparseMatrix(a.transpose())).norm(), 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = value(rng);
  const Eigen::VectorXd expected = a * x;
  const int threads_before = omp_get_max_threads();
  for (int threads = 1; threads <= 4; ++threads) {
    omp_set_num_threads(threads);
    SymmetricUpper upper;
    upper.assign(a);
    EXPECT_EQ(upper.rows(), n);
    Eigen::VectorXd y = Eigen::VectorXd::Constant(n, 1e300);  // every entry must be overwritten
    upper.multiply(x.data(), y.data());
    EXPECT_LT((y - expected).norm(), 1e-13 * expected.norm()) << threads << " threads";
    upper.multiply(x.data(), y.data());  // a second product (spills cleared in between)
    EXPECT_LT((y - expected).norm(), 1e-13 * expected.norm()) << threads << " threads, second product";
  }
  omp_set_num_threads(threads_before);
}

}  // namespace
}  // namespace mpsfem::fluid
