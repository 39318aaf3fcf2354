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

// When the passes are spent (within unconverged_limit), the best one is run once more and then accepted; a converged pass is accepted at once.
TEST(WindowIteration, AnUnconvergedWindowEndsAtItsBestPass) {
  const ImplicitSettings s = settings(3, 4);
  ConstantRelaxation constant(0.1);
  WindowIteration iteration(s, constant, v(0.0, 0.0));
  EXPECT_TRUE(iteration.answered(v(1.0, 0.0), v(2.0, 0.0), 3e-3, 1).next);
  EXPECT_TRUE(iteration.answered(v(2.0, 0.0), v(2.1, 0.0), 1e-3, 2).next);
  const auto spent = iteration.answered(v(3.0, 0.0), v(2.0, 0.0), 2e-3, 3);
  EXPECT_TRUE(spent.gave_up);
  ASSERT_TRUE(spent.next);
  EXPECT_TRUE(spent.next->isApprox(v(2.0, 0.0)));
  EXPECT_DOUBLE_EQ(iteration.best_change(), 1e-3);
  EXPECT_FALSE(iteration.answered(v(2.0, 0.0), v(2.1, 0.0), 1e-3, 4).next);  // the replay is accepted

  WindowIteration converging(s, constant, v(0.0, 0.0));
  const auto done = converging.answered(v(1.0, 0.0), v(1.0, 0.0), 5e-5, 1);
  EXPECT_FALSE(done.next);
  EXPECT_FALSE(done.gave_up);
}

// A window whose passes never came within unconverged_limit: a second round starts with the relaxation step from
// the best pass (the quasi-Newton history forgotten); when that round ends above the limit too, the window is
// unusable. Below the limit, the second round's best is accepted as usual.
TEST(WindowIteration, AWindowFarFromConvergingGetsASecondRoundThenStops) {
  ImplicitSettings s = settings(2, 4);
  s.unconverged_limit = 1e-2;
  IqnIls iqn(0.1, 8);
  WindowIteration iteration(s, iqn, v(0.0, 0.0));
  EXPECT_TRUE(iteration.answered(v(1.0, 0.0), v(2.0, 0.0), 0.5, 1).next);
  const auto second = iteration.answered(v(4.0, 0.0), v(1.0, 0.0), 0.6, 2);
  EXPECT_TRUE(second.second_round);
  EXPECT_FALSE(second.gave_up || second.unusable);
  ASSERT_TRUE(second.next);
  EXPECT_TRUE(second.next->isApprox(v(1.1, 0.0)));  // 1 + 0.1 (2 - 1), not a quasi-Newton step
  EXPECT_EQ(iteration.pass_limit(), 4);
  EXPECT_TRUE(iteration.answered(v(1.1, 0.0), v(1.5, 0.0), 0.3, 3).next);
  const auto spent = iteration.answered(v(1.2, 0.0), v(1.4, 0.0), 0.2, 4);
  EXPECT_TRUE(spent.unusable);
  EXPECT_FALSE(spent.next);
  EXPECT_DOUBLE_EQ(iteration.best_change(), 0.2);

  WindowIteration recovering(s, iqn, v(0.0, 0.0));
  EXPECT_TRUE(recovering.answered(v(1.0, 0.0), v(2.0, 0.0), 0.5, 1).next);
  EXPECT_TRUE(recovering.answered(v(2.0, 0.0), v(1.0, 0.0), 0.5, 2).second_round);
  EXPECT_TRUE(recovering.answered(v(1.1, 0.0), v(1.2, 0.0), 0.005, 3).next);
  const auto accepted = recovering.answered(v(1.15, 0.0), v(1.3, 0.0), 0.008, 4);
  EXPECT_TRUE(accepted.gave_up);
  EXPECT_FALSE(accepted.unusable);
  ASSERT_TRUE(accepted.next);
  EXPECT_TRUE(accepted.next->isApprox(v(1.1, 0.0)));  // the best pass, run once more
}

// The second round starts after second_round_after passes when none came within unconverged_limit, not only
// once max_iterations are spent; a window that has come within the limit iterates on.
TEST(WindowIteration, TheSecondRoundStartsAfterSecondRoundAfterPasses) {
  ImplicitSettings s = settings(30, 4);
  s.unconverged_limit = 1e-2;
  s.second_round_after = 3;
  ConstantRelaxation constant(0.5);
  WindowIteration far(s, constant, v(0.0, 0.0));
  EXPECT_FALSE(far.answered(v(1.0, 0.0), v(2.0, 0.0), 0.5, 1).second_round);
  EXPECT_FALSE(far.answered(v(1.5, 0.0), v(1.6, 0.0), 0.05, 2).second_round);
  const auto third = far.answered(v(1.55, 0.0), v(2.55, 0.0), 0.4, 3);
  EXPECT_TRUE(third.second_round);
  ASSERT_TRUE(third.next);
  EXPECT_TRUE(third.next->isApprox(v(1.55, 0.0)));  // 1.5 + 0.5 (1.6 - 1.5): from the best pass
  EXPECT_EQ(far.pass_limit(), 33);

  WindowIteration near(s, constant, v(0.0, 0.0));
  near.answered(v(1.0, 0.0), v(2.0, 0.0), 0.5, 1);
  near.answered(v(1.5, 0.0), v(1.51, 0.0), 5e-3, 2);
  EXPECT_FALSE(near.answered(v(1.505, 0.0), v(1.52, 0.0), 8e-3, 3).second_round);
  EXPECT_EQ(near.pass_limit(), 30);
}
