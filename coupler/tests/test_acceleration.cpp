#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "acceleration.hpp"

using namespace mpsfem::coupler;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// A linear interface map x~ = A x + b whose plain iteration diverges: eigenvalues -6 .. -1, as
// for a plate lighter than the water it moves (the added-mass effect).
struct LinearMap {
  MatrixXd A;
  VectorXd b;
  VectorXd operator()(const VectorXd& x) const { return A * x + b; }
  VectorXd fixed_point() const { return (MatrixXd::Identity(A.rows(), A.cols()) - A).lu().solve(b); }
};

LinearMap added_mass_like(int n, double b_scale = 1.0) {
  MatrixXd Q = MatrixXd::Random(n, n).householderQr().householderQ();
  VectorXd eigen = VectorXd::LinSpaced(n, -6.0, -1.0);
  return {Q * eigen.asDiagonal() * Q.transpose(), b_scale * VectorXd::LinSpaced(n, 1.0, 2.0)};
}

// Iterations until |x~ - x| <= 1e-10 |x~|, at most `limit`.
int iterations_to_converge(Acceleration& acceleration, const LinearMap& map, int limit) {
  acceleration.begin_window();
  VectorXd x = VectorXd::Zero(map.b.size());
  for (int k = 1; k <= limit; ++k) {
    const VectorXd answer = map(x);
    if ((answer - x).norm() <= 1e-10 * answer.norm()) return k;
    x = acceleration.next(x, answer);
  }
  return limit + 1;
}

}  // namespace

// A secant method on an n-dimensional linear map needs at most n + 1 residual differences.
TEST(IqnIls, SolvesALinearMapInDimensionPlusTwoPasses) {
  std::srand(3);
  const LinearMap map = added_mass_like(6);
  IqnIls iqn(0.1, 0);
  EXPECT_LE(iterations_to_converge(iqn, map, 50), 6 + 2);
}

// Differences kept from an earlier window describe the same map: the next window starts informed.
TEST(IqnIls, ReusedWindowsCutTheIterations) {
  std::srand(4);
  const LinearMap first = added_mass_like(6);
  LinearMap second = first;
  second.b *= -0.7;
  IqnIls fresh(0.1, 0), reusing(0.1, 4);
  const int alone = iterations_to_converge(fresh, first, 50);
  EXPECT_EQ(iterations_to_converge(reusing, first, 50), alone);
  EXPECT_EQ(iterations_to_converge(fresh, second, 50), alone);  // without reuse, no better the second time
  EXPECT_LE(iterations_to_converge(reusing, second, 50), 3);
}

// After restart() (a trial that broke the fluid) nothing learnt is left: the next step is the relaxation step,
// and the window after it starts as uninformed as a fresh run.
TEST(IqnIls, RestartForgetsEveryWindow) {
  std::srand(4);
  const LinearMap map = added_mass_like(6);
  IqnIls fresh(0.1, 0), reusing(0.1, 4);
  const int alone = iterations_to_converge(fresh, map, 50);
  ASSERT_LT(iterations_to_converge(reusing, map, 50), alone + 1);
  ASSERT_LE(iterations_to_converge(reusing, map, 50), 3);  // informed by the first window
  reusing.restart();
  const VectorXd x = VectorXd::Zero(6), answer = map(x);
  EXPECT_TRUE(reusing.next(x, answer).isApprox(x + 0.1 * (answer - x)));
  EXPECT_EQ(iterations_to_converge(reusing, map, 50), alone);
}

// The same column twice must be filtered out, not make the least-squares problem singular.
TEST(IqnIls, RepeatedIteratesStayFinite) {
  IqnIls iqn(0.5, 2);
  iqn.begin_window();
  const VectorXd x = VectorXd::Constant(3, 1.0), answer = VectorXd::Constant(3, 2.0);
  for (int k = 0; k < 4; ++k) {
    const VectorXd next = iqn.next(x, answer);
    ASSERT_TRUE(next.allFinite()) << "call " << k;
  }
}

// On a scalar linear map the second Aitken factor is the exact secant 1 / (1 - lambda).
TEST(Aitken, ConvergesOnAScalarMapAfterOneSecantStep) {
  const LinearMap map{MatrixXd::Constant(1, 1, -4.0), VectorXd::Constant(1, 3.0)};
  AitkenRelaxation aitken(0.1);
  EXPECT_LE(iterations_to_converge(aitken, map, 20), 3);
  EXPECT_NEAR(aitken.omega(), 1.0 / (1.0 + 4.0), 1e-12);
}

// Constant relaxation: omega = 1 (no relaxation) diverges on this map, a small omega converges slowly.
TEST(ConstantRelaxation, NeedsASmallFactorWhenTheMapIsNotAContraction) {
  std::srand(5);
  const LinearMap map = added_mass_like(4);
  ConstantRelaxation plain(1.0), relaxed(0.2);
  EXPECT_GT(iterations_to_converge(plain, map, 60), 60);
  const int slow = iterations_to_converge(relaxed, map, 400);
  EXPECT_LE(slow, 400);
  EXPECT_GT(slow, 20);
}
