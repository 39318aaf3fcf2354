#include <gtest/gtest.h>

#include "window_iteration.hpp"

using namespace mpsfem::coupler;
using Eigen::VectorXd;

namespace {

ImplicitSettings settings(std::int64_t max_iterations, std::int64_t retries) {
  ImplicitSettings s;
  s.max_iterations = max_iterations;
  s.retries = retries;
  s.relaxation = 0.1;
  s.tolerance = 1e-4;
  return s;
}

VectorXd v(double a, double b) { return (VectorXd(2) << a, b).finished(); }

}  // namespace

// Before the fluid took any pass of the window, a failed one backs off towards the window's start carried on.
TEST(WindowIteration, AFailedFirstPassHalvesTowardsTheStartCarriedOn) {
  const ImplicitSettings s = settings(30, 4);
  IqnIls iqn(0.1, 8);
  WindowIteration iteration(s, iqn, v(0.0, 0.0));
  const auto first = iteration.failed(v(1.0, 2.0));
  ASSERT_TRUE(first);
  EXPECT_TRUE(first->iterate.isApprox(v(0.5, 1.0)));
  EXPECT_TRUE(iteration.failed(first->iterate)->iterate.isApprox(v(0.25, 0.5)));
}

// After a pass the fluid took, a failed trial gives way to the plain relaxation step from that pass (what the
// quasi-Newton update had learnt is dropped); a second failure halves from the same pass.
TEST(WindowIteration, AFailedTrialFallsBackToRelaxationThenHalves) {
  const ImplicitSettings s = settings(30, 4);
  IqnIls iqn(0.1, 8);
  WindowIteration iteration(s, iqn, v(0.0, 0.0));
  const VectorXd x = v(1.0, 1.0), answer = v(3.0, 1.0);
  const auto trial = iteration.answered(x, answer, 0.5, 1);
  ASSERT_TRUE(trial.next);
  const auto relaxed = iteration.failed(*trial.next);
  ASSERT_TRUE(relaxed);
  EXPECT_TRUE(relaxed->iterate.isApprox(x + 0.1 * (answer - x)));
  EXPECT_TRUE(iteration.failed(relaxed->iterate)->iterate.isApprox(x + 0.05 * (answer - x)));
}

TEST(WindowIteration, TheRetriesAreBounded) {
  const ImplicitSettings s = settings(30, 2);
  ConstantRelaxation constant(0.1);
  WindowIteration iteration(s, constant, v(0.0, 0.0));
  EXPECT_TRUE(iteration.failed(v(1.0, 1.0)));
  EXPECT_TRUE(iteration.failed(v(0.5, 0.5)));
  EXPECT_FALSE(iteration.failed(v(0.25, 0.25)));
  EXPECT_EQ(iteration.retries(), 2);
}

// When the passes are spent, the best one is run once more and then accepted; a converged pass is accepted at once.
TEST(WindowIteration, AnUnconvergedWindowEndsAtItsBestPass) {
  const ImplicitSettings s = settings(3, 4);
  ConstantRelaxation constant(0.1);
  WindowIteration iteration(s, constant, v(0.0, 0.0));
  EXPECT_TRUE(iteration.answered(v(1.0, 0.0), v(2.0, 0.0), 0.3, 1).next);
  EXPECT_TRUE(iteration.answered(v(2.0, 0.0), v(2.1, 0.0), 0.1, 2).next);
  const auto spent = iteration.answered(v(3.0, 0.0), v(2.0, 0.0), 0.2, 3);
  EXPECT_TRUE(spent.gave_up);
  ASSERT_TRUE(spent.next);
  EXPECT_TRUE(spent.next->isApprox(v(2.0, 0.0)));
  EXPECT_DOUBLE_EQ(iteration.best_change(), 0.1);
  EXPECT_FALSE(iteration.answered(v(2.0, 0.0), v(2.1, 0.0), 0.1, 4).next);  // the replay is accepted

  WindowIteration converging(s, constant, v(0.0, 0.0));
  const auto done = converging.answered(v(1.0, 0.0), v(1.0, 0.0), 5e-5, 1);
  EXPECT_FALSE(done.next);
  EXPECT_FALSE(done.gave_up);
}
